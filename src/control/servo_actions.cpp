// ControlCore's one-servo actions: servo.ping, servo.led, servo.torque and servo.inspect (the
// requests to the bus and how they went); servo.reboot's own steps are in control_core.cpp.
#include <algorithm>
#include <cctype>
#include <cstdio>

#include "snake/control/control_core.hpp"
#include "snake/model/servo_model.hpp"

namespace snake {

const char* ControlCore::who(std::size_t module, ServoName& out) const {
  std::snprintf(out.data(), out.size(), "servo id %d (module %zu)", robot_.modules[module].servo_id,
                module);
  return out.data();
}

std::optional<std::size_t> ControlCore::servo_module(const Command& c) {
  const char* name = action_info(c.action).name.data();
  if (c.servo_id < 0) {
    // A keymap binding without an id reaches the loop only if the console did not fill in the
    // servo under its cursor: never guess one.
    events_.add(EventKind::Warning,
                "%s refused: no servo id given (%s ID; a console key acts on the selected servo)",
                name, name);
    return std::nullopt;
  }
  for (std::size_t m = 0; m < robot_.module_count(); ++m) {
    if (robot_.modules[m].servo_id == c.servo_id) return m;
  }
  events_.add(EventKind::Warning, "%s refused: no servo with id %d in this robot", name,
              c.servo_id);
  return std::nullopt;
}

bool ControlCore::ask_servo(ActionId action, std::size_t module, bool on) {
  if (requests_.servo_count == requests_.servo.size()) {
    ServoName w{};
    events_.add(EventKind::Warning, "%s %s refused: %zu servo actions in one tick already",
                action_info(action).name.data(), who(module, w), requests_.servo.size());
    return false;
  }
  requests_.servo[requests_.servo_count++] = {action, module, on};
  return true;
}

void ControlCore::handle_servo(const Command& c, const TickInput& in) {
  const std::optional<std::size_t> m = servo_module(c);
  if (!m) return;
  switch (c.action) {
    case ActionId::ServoPing:
    case ActionId::ServoInspect:
      // Observe only: at any time, whatever the robot does.
      ask_servo(c.action, *m, false);
      break;
    case ActionId::ServoLed: {
      const bool lit = *m < in.feedback.size() && in.feedback[*m].led_on;
      ask_servo(c.action, *m, !lit);
      break;
    }
    case ActionId::ServoTorque:
      handle_servo_torque(*m, in);
      break;
    default:
      break;
  }
}

void ControlCore::handle_servo_torque(std::size_t m, const TickInput& in) {
  const char* why = nullptr;
  if (latched()) {
    why = "clear the fault first (motion.clear_fault)";
  } else if (moving()) {
    why = "a gait is running: stop it first (only while nothing runs)";
  } else if (setpoints_.blending()) {
    why = "the robot is moving home: wait until it holds";
  } else if (in.rebooting && *in.rebooting == m) {
    why = "it is rebooting";
  }
  if (why != nullptr) {
    events_.add(EventKind::Warning, "servo.torque %d refused: %s", robot_.modules[m].servo_id, why);
    return;
  }
  const bool on = torque_expected_[m] == 0;
  if (on && state_ == MotionState::Armed && m < in.feedback.size()) {
    // The others hold exactly where they are; this one takes torque where it is now (it may
    // have been moved by hand while limp), so nothing jumps.
    const std::span<const double> goal = limiter_.goal_deg();
    std::copy(goal.begin(), goal.end(), present_.begin());
    present_[m] = in.feedback[m].position_deg;
    limiter_.reset(present_);
    setpoints_.hold(limiter_.goal_deg());
  }
  ask_servo(ActionId::ServoTorque, m, on);
}

void ControlCore::ping_result(std::size_t m, const BusResult& result, const PingReply& reply,
                              double now_s) {
  events_.stamp(now_s - start_s_, tick_);
  ServoName w{};
  if (!result.ok()) {
    events_.add(EventKind::Warning, "%s: ping failed: %s", who(m, w), result.message.c_str());
    return;
  }
  // The model's name as a datasheet writes it ("XM430-W350").
  std::array<char, 32> model{};
  if (const ServoModelInfo* info = servo_model_numbered(reply.model_number)) {
    const std::size_t n = std::min(info->name.size(), model.size() - 1);
    for (std::size_t i = 0; i < n; ++i) {
      model[i] = static_cast<char>(std::toupper(static_cast<unsigned char>(info->name[i])));
    }
  } else {
    std::snprintf(model.data(), model.size(), "model %u", unsigned{reply.model_number});
  }
  events_.add(EventKind::Info, "%s: ping ok, %s firmware %u, %.1f ms", who(m, w), model.data(),
              unsigned{reply.firmware}, reply.round_trip_s * 1e3);
}

void ControlCore::led_result(std::size_t m, bool on, const BusResult& result, double now_s) {
  events_.stamp(now_s - start_s_, tick_);
  ServoName w{};
  if (result.ok()) {
    events_.add(EventKind::Action, "%s: LED %s", who(m, w), on ? "on" : "off");
  } else {
    events_.add(EventKind::Warning, "%s: LED %s failed: %s", who(m, w), on ? "on" : "off",
                result.message.c_str());
  }
}

void ControlCore::servo_torque_result(std::size_t m, bool on, const BusResult& result,
                                      bool torque_now, double now_s) {
  events_.stamp(now_s - start_s_, tick_);
  // What the servo confirmed, whatever was asked: the console never claims torque it has not.
  torque_expected_[m] = torque_now ? 1 : 0;
  ServoName w{};
  if (result.ok()) {
    events_.add(EventKind::Action, "%s: torque %s", who(m, w),
                on ? "on, holding its present pose" : "off");
  } else {
    events_.add(EventKind::Warning, "%s: torque %s failed: %s (torque is %s)", who(m, w),
                on ? "on" : "off", result.message.c_str(), torque_now ? "on" : "off");
  }
}

void ControlCore::inspect_started(std::size_t m, bool ok, std::string_view why, double now_s) {
  if (ok) return;  // the read's result says how it went
  events_.stamp(now_s - start_s_, tick_);
  ServoName w{};
  events_.add(EventKind::Warning, "servo.inspect %s refused: %.*s", who(m, w),
              static_cast<int>(why.size()), why.data());
}

void ControlCore::on_inspect_done(const TickInput& in) {
  if (in.inspected == nullptr) return;
  details_ = *in.inspected;
  details_.read_at_s = in.now_s - start_s_;
  const std::size_t m = static_cast<std::size_t>(std::max(0, details_.module));
  if (m >= robot_.module_count()) return;
  ServoName w{};
  if (in.inspect_done->ok() && details_.ok) {
    events_.add(EventKind::Info, "%s: control table read, %zu values (servo.inspect)", who(m, w),
                details_.count);
  } else {
    events_.add(EventKind::Warning, "%s: control table read failed: %s", who(m, w),
                details_.error.data());
  }
}

}  // namespace snake
