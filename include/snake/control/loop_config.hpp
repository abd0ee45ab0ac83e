#pragma once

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
  /// Motion started by a held binding continues only while held input keeps arriving.
  double input_lease_s = 0.3;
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
};

}  // namespace snake
