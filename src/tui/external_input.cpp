// The hand-over from another input device's thread (the gamepad) to the console's UI thread.
#include "snake/tui/console_app.hpp"

namespace snake {

void ExternalInput::post(const Command& command) {
  const std::lock_guard lock(mutex_);
  pending_.push_back(command);
}

void ExternalInput::set_status(const GamepadStatus& status) {
  const std::lock_guard lock(mutex_);
  status_ = status;
  status_fresh_ = true;
}

bool ExternalInput::take(std::vector<Command>& commands, GamepadStatus& status) {
  const std::lock_guard lock(mutex_);
  const bool any = !pending_.empty() || status_fresh_;
  commands.insert(commands.end(), pending_.begin(), pending_.end());
  pending_.clear();
  if (status_fresh_) status = status_;
  status_fresh_ = false;
  return any;
}

}  // namespace snake
