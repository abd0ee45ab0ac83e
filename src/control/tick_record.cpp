// The tick record's and control event's small helpers: names, sizing, bounded text.

#include "snake/control/tick_record.hpp"

#include <algorithm>
#include <cstring>

namespace snake {

const char* motion_state_name(MotionState state) {
  switch (state) {
    case MotionState::Disarmed:
      return "disarmed";
    case MotionState::Armed:
      return "armed";
    case MotionState::Running:
      return "running";
    case MotionState::Stopping:
      return "stopping";
    case MotionState::Fault:
      return "fault";
    case MotionState::EStop:
      return "stop";  // the word the screen shows (STOP), so files and screen agree
  }
  return "unknown";
}

const char* event_kind_name(EventKind kind) {
  switch (kind) {
    case EventKind::Info:
      return "info";
    case EventKind::Action:
      return "action";
    case EventKind::Warning:
      return "warning";
    case EventKind::Fault:
      return "fault";
    case EventKind::Mark:
      return "mark";
  }
  return "unknown";
}

void TickRecord::resize(std::size_t modules, std::size_t param_slots) {
  for (auto* v : {&desired_deg, &goal_deg, &present_deg, &current_ma, &voltage_v, &temperature_c}) {
    v->assign(modules, 0.0);
  }
  for (auto* v : {&error_bits, &stale, &clamp_bits, &contact}) v->assign(modules, 0);
  params.assign(param_slots, 0.0);
  param_count = 0;
}

std::string_view ControlEvent::text_view() const {
  const auto end = std::find(text.begin(), text.end(), '\0');
  return {text.data(), static_cast<std::size_t>(end - text.begin())};
}

void ControlEvent::set_text(std::string_view s) {
  std::size_t n = std::min(s.size(), kTextCapacity - 1);
  // Cutting inside a UTF-8 sequence would leave an invalid byte at the end of the log line.
  if (n < s.size()) {
    while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;
  }
  std::memcpy(text.data(), s.data(), n);
  std::fill(text.begin() + static_cast<std::ptrdiff_t>(n), text.end(), '\0');
}

}  // namespace snake
