#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "snake/bus/servo_bus.hpp"
#include "snake/control/tick_record.hpp"
#include "snake/gait/sequence_player.hpp"

namespace snake {

/// What the UI sees of the loop's state after a tick (LoopSnapshot adds the newest events).
struct LoopState {
  double t_s = 0.0;
  std::uint64_t tick = 0;
  double late_s = 0.0;  ///< how late this tick started
  MotionState state = MotionState::Disarmed;
  std::array<char, ControlEvent::kTextCapacity> reason{};     ///< why Fault/EStop/the last stop
  std::array<char, ControlEvent::kTextCapacity> arm_block{};  ///< why arming is refused now
  // The motion source, described generically.
  std::size_t gait = 0;                ///< index of the selected source (the gait list's order)
  std::array<char, 16> source_kind{};  ///< "gait", ...
  double gait_time_s = 0.0;            ///< the source's own time
  double gait_phase_deg = 0.0;         ///< where the source is in its cycle, 0..360
  double speed = 1.0;
  int direction = 1;
  bool on_side = false;
  bool blending = false;
  SequenceStatus sequence;  ///< the selected source's, when it is a sequence (else inactive)
  /// Where the body is on the ground (the dry run's locomotion model); invalid for a real robot.
  WorldSample world;

  std::vector<double> param_value;   ///< the selected source's parameters in effect
  std::vector<double> param_target;  ///< where each is ramping to
  std::size_t param_count = 0;

  std::vector<double> desired_deg, goal_deg;
  std::vector<ServoFeedback> feedback;
  std::vector<std::uint8_t> clamp_bits;
  std::vector<std::uint8_t> torque_expected;  ///< per module, as the console commanded it
  int rebooting_module = -1;                  ///< module being rebooted, -1 for none
  /// The module whose hardware error latched the Fault (the banner names the keys that reboot
  /// it and clear the fault), -1 for none.
  int fault_module = -1;
  ServoDetails details;  ///< the newest servo.inspect read (module -1 before the first)

  // Safety lamps.
  bool lease_required = false;
  double lease_left_s = 0.0;
  bool feedback_ok = true;
  bool torque_on = false;
  std::size_t clamp_count = 0;
  double derate = 1.0;  ///< amplitude factor from thermal / current protection (1 = none)
  bool thermal_warning = false;
  bool current_warning = false;
  bool recording_failed = false;
  std::uint64_t commands_refused = 0;  ///< commands lost to a full queue, all producers

  // Timing and bus.
  double measured_rate_hz = 0.0;
  double jitter_p50_s = 0.0, jitter_p99_s = 0.0, jitter_max_s = 0.0;
  std::uint64_t overruns = 0;
  BusHealth bus;
  double bus_replies_per_s = 0.0;  ///< over the last second
  double bus_errors_per_s = 0.0;   ///< timeouts, CRC errors and faults over the last second
};

/// What the UI sees of the loop: the newest complete tick and the newest events. Sized once;
/// copying allocates nothing. The events are most of its size and change rarely: copy_into()
/// copies them only when there are new ones.
struct LoopSnapshot : LoopState {
  static constexpr std::size_t kEvents = 24;

  /// The newest events, oldest first; event_count counts all since start.
  std::array<ControlEvent, kEvents> events{};
  std::uint64_t event_count = 0;

  /// `to` = this, skipping the events when `to` already has the same ones.
  void copy_into(LoopSnapshot& to) const {
    static_cast<LoopState&>(to) = *this;
    if (to.event_count != event_count) {
      to.events = events;
      to.event_count = event_count;
    }
  }
};

}  // namespace snake
