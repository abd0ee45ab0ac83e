#pragma once

#include <cmath>
#include <string>

namespace snake {

/// The control loop's settings and the supervisor's limits. Defaults follow
/// shared/reference/safety.md; every value is checked finite and in range where it enters (the
/// command line, the robot profile) before it reaches here.
struct LoopConfig {
  double rate_hz = 100.0;
  /// A servo whose last good reading is older than this, while torque is on, is a fault.
  double stale_timeout_s = 0.1;
  /// No successful goal write for this long, while torque is on, is a fault.
  double write_timeout_s = 0.1;
  /// Motion started by a held binding continues only while held input keeps arriving: each
  /// repeat renews the lease for this long.
  double input_lease_s = 0.3;
  /// The lease of the press that starts held motion (and of the first held press after a lease
  /// lapsed): long enough to cover a keyboard's delay before auto-repeat (250-660 ms), so that
  /// holding a key never stutters running -> stopping -> running. At least input_lease_s.
  double input_first_lease_s = 0.7;
  /// How long motion.stop (and a lapsed lease, a thermal stop) takes to bring the gait to rest.
  double stop_ramp_s = 0.2;
  /// Blend time when a gait file does not say (starting, switching, homing, swapping axes).
  double default_transition_s = 1.0;
  /// Share of the robot's joint speed that a live parameter edit may add to a joint's motion
  /// at the least (when the gait itself already uses the rest).
  double min_edit_share = 0.1;
  /// Speed multiplier steps and bounds for gait.faster / gait.slower.
  double speed_step = 1.25;
  double min_speed = 0.1;
  double max_speed = 3.0;
  /// Time constant of the current filter the current protection looks at (current is peaky).
  double current_filter_s = 0.5;
  /// The servos' own Bus Watchdog while armed: a console that dies or stalls this long stops
  /// them in firmware. 0 leaves it off.
  double bus_watchdog_s = 0.26;
  /// How far servo.jog_up / servo.jog_down turn a joint, degrees (teach-in shapes a pose so).
  double jog_step_deg = 2.0;
};

/// Bounds of the input leases, seconds.
inline constexpr double kMinInputLeaseS = 0.05;
inline constexpr double kMaxInputLeaseS = 5.0;

/// What is wrong with `config` for the loop ("" when nothing): the values whose range the loop
/// relies on (the leases, the rate). ControlLoop refuses a config with a problem.
inline std::string loop_config_problem(const LoopConfig& config) {
  const auto lease_problem = [](const char* name, double s) -> std::string {
    if (std::isfinite(s) && s >= kMinInputLeaseS && s <= kMaxInputLeaseS) return {};
    return std::string(name) + " must be a number of seconds from 0.05 to 5, not " +
           std::to_string(s);
  };
  if (!(std::isfinite(config.rate_hz) && config.rate_hz > 0.0)) {
    return "rate_hz must be a positive number, not " + std::to_string(config.rate_hz);
  }
  if (!(std::isfinite(config.jog_step_deg) && config.jog_step_deg > 0.0 &&
        config.jog_step_deg <= 30.0)) {
    return "jog_step_deg must be a number of degrees above 0 and at most 30, not " +
           std::to_string(config.jog_step_deg);
  }
  std::string problem = lease_problem("input_lease_s", config.input_lease_s);
  if (problem.empty()) problem = lease_problem("input_first_lease_s", config.input_first_lease_s);
  return problem;
}

}  // namespace snake
