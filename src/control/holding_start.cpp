// ControlCore's start on servos found holding with torque on (a previous run ended with --end
// hold), and its watch over servos that hold while the console is disarmed.
#include <algorithm>
#include <cstdio>

#include "snake/control/control_core.hpp"

namespace snake {

bool ControlCore::adopt_holding(std::span<const std::uint8_t> holding,
                                std::span<const double> goal_deg,
                                std::span<const ServoFeedback> feedback, const ScanReport& scan,
                                double now_s) {
  events_.stamp(now_s - start_s_, tick_);
  const std::size_t modules = torque_expected_.size();
  std::size_t count = 0;
  std::array<char, ControlEvent::kTextCapacity> ids{};
  std::size_t used = 0;
  for (std::size_t m = 0; m < modules; ++m) {
    torque_expected_[m] = m < holding.size() && holding[m] != 0 ? 1 : 0;
    if (torque_expected_[m] == 0) continue;
    ++count;
    const int n = std::snprintf(ids.data() + used, ids.size() - used, "%s%d", used ? ", " : "",
                                robot_.modules[m].servo_id);
    if (n > 0) used = std::min(ids.size() - 1, used + static_cast<std::size_t>(n));
  }
  if (count == 0) return false;
  // Arming's own checks, on what the scan and the first read found.
  TickInput in;
  in.now_s = now_s;
  in.feedback = feedback;
  in.scan = &scan;
  update_arm_block(in);
  const bool every = count == modules && goal_deg.size() >= modules;
  if (every && arm_block_[0] == '\0') {
    std::copy_n(goal_deg.begin(), modules, present_.begin());
    limiter_.reset(present_);  // clamps to the joint limits...
    const std::span<const double> held = limiter_.goal_deg();
    // ...which would move a joint held beyond them: that one is the operator's to arm.
    if (std::equal(held.begin(), held.end(), present_.begin())) {
      setpoints_.hold(held);
      motion_scale_ = 0.0;
      supervisor_.forget_hardware_errors();
      limp_ = false;
      last_write_ok_s_ = now_s;
      state_ = MotionState::Armed;
      watchdog_pending_ = true;
      events_.add(EventKind::Info,
                  "found holding with torque on (a previous run ended with --end hold): holding "
                  "the present pose; motion.disarm lets go");
      return true;
    }
    std::snprintf(arm_block_.data(), arm_block_.size(), "a servo holds beyond its joint limits");
  }
  if (every) {
    events_.add(EventKind::Warning,
                "every servo found holding with torque on (a previous run ended with --end "
                "hold): disarmed, they keep holding (cannot arm: %s); motion.disarm lets go",
                arm_block_.data());
  } else {
    events_.add(EventKind::Warning,
                "servo id%s %s found holding with torque on (a previous run ended with --end "
                "hold): disarmed, %s holding; motion.arm holds every servo's present pose, "
                "motion.disarm lets go of all",
                count == 1 ? "" : "s", ids.data(), count == 1 ? "it keeps" : "they keep");
  }
  return false;
}

void ControlCore::warn_silent_holders(const TickInput& in) {
  // Disarmed, nothing moves and nothing latches, but a servo may still hold with torque on
  // (found so at the start, or servo.torque): the operator hears once when one falls silent.
  for (std::size_t n = 0; n < in.feedback.size() && n < torque_expected_.size(); ++n) {
    const ServoFeedback& f = in.feedback[n];
    const double age = in.now_s - f.last_ok_s;
    const bool silent = torque_expected_[n] != 0 && f.stale && age > config_.stale_timeout_s;
    if (silent && silent_warned_[n] == 0) {
      ServoName w{};
      events_.add(EventKind::Warning,
                  "%s holds with torque on but has not answered for %.0f ms: its pose and "
                  "temperature are unknown (motion.disarm lets go)",
                  who(n, w), age * 1e3);
    }
    silent_warned_[n] = silent ? 1 : 0;
  }
}

}  // namespace snake
