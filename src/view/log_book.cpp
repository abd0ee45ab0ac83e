// The console's copy of the run's log: every event, bounded, oldest dropped first.
#include "snake/view/log_book.hpp"

namespace snake {

void LogBook::add(const ControlEvent& event) {
  entries_.push_back({event.t_s, event.tick, event.kind, std::string(event.text_view())});
  if (entries_.size() > kMaxEntries) {
    entries_.pop_front();
    ++dropped_;
  }
}

}  // namespace snake
