// The fixed-size buffer of one tick's events.
#include "snake/control/event_buffer.hpp"

#include <cstdio>

namespace snake {

void EventBuffer::add(EventKind kind, const char* format, ...) {
  va_list args;
  va_start(args, format);
  vadd(kind, format, args);
  va_end(args);
}

void EventBuffer::vadd(EventKind kind, const char* format, va_list args) {
  if (count_ == kCapacity) {
    ++lost_;
    ControlEvent& last = events_[kCapacity - 1];
    last.kind = EventKind::Warning;
    std::snprintf(last.text.data(), last.text.size(), "%zu more events in this tick not shown",
                  lost_ + 1);
    return;
  }
  ControlEvent& e = events_[count_++];
  e.t_s = t_s_;
  e.tick = tick_;
  e.kind = kind;
  std::vsnprintf(e.text.data(), e.text.size(), format, args);
}

}  // namespace snake
