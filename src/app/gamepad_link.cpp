// The gamepad in the console: SDL's pads, through the keymap's [gamepad] mapping, into the loop.
#include "gamepad_link.hpp"

#include <cstdint>

namespace snake::app {
namespace {

/// Commands the console must carry out itself: they need its cursors, overlays or selection.
bool for_the_console(const Command& c) {
  if (is_ui_action(c.action)) return true;
  return action_info(c.action).args == ActionArgs::ServoId && c.servo_id < 0;
}

struct Rgb {
  std::uint8_t r, g, b;
};

/// The pad's LED by state, where the pad has one: what the hands can see without the screen.
Rgb colour_of(MotionState state) {
  switch (state) {
    case MotionState::Disarmed:
      return {0, 0, 64};
    case MotionState::Armed:
      return {0, 96, 0};
    case MotionState::Running:
    case MotionState::Stopping:
      return {0, 255, 0};
    case MotionState::Fault:
    case MotionState::EStop:
      return {255, 0, 0};
  }
  return {0, 0, 0};
}

}  // namespace

GamepadLink::GamepadLink(ControlLoop& loop, const GamepadMapping& mapping)
    : loop_(loop), mapper_(mapping) {}

std::unique_ptr<GamepadLink> GamepadLink::start(ControlLoop& loop, const GamepadMapping& mapping,
                                                const GamepadOptions& options,
                                                std::vector<std::string>& warnings,
                                                std::string& error) {
  GamepadOpenResult opened = GamepadService::open(options);
  for (const Diagnostic& d : opened.diagnostics) warnings.push_back(format_diagnostic(d));
  if (!opened.service) {
    error = opened.error;
    return nullptr;
  }
  auto link = std::make_unique<GamepadLink>(loop, mapping);
  link->service_ = std::move(opened.service);
  GamepadLink* self = link.get();
  link->service_->start(
      [self](std::span<const PadState> pads, double now_s) { self->on_sample(pads, now_s); });
  return link;
}

GamepadLink::~GamepadLink() {
  if (service_) service_->stop();
}

void GamepadLink::on_sample(std::span<const PadState> pads, double now_s) {
  const MotionState state = loop_.published_state();
  mapper_.observe_motion(state);
  commands_.clear();
  mapper_.update(pads, now_s, commands_);
  for (const Command& c : commands_) {
    if (c.action == ActionId::MotionEstop) {
      loop_.request_estop();  // a flag, never queued: a full queue cannot lose it
    } else if (for_the_console(c)) {
      external_.post(c);
    } else {
      loop_.submit(CommandSource::Gamepad, c);
    }
  }
  GamepadStatus status = mapper_.status();
  status.enabled = true;
  external_.set_status(status);
  if (state != last_state_ && service_) {
    if (state == MotionState::Fault || state == MotionState::EStop) service_->request_rumble();
    const Rgb c = colour_of(state);
    service_->request_led(c.r, c.g, c.b);
  }
  last_state_ = state;
}

}  // namespace snake::app
