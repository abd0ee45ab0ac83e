#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

namespace snake {

/// The supervisor's states. Disarmed observes only; Armed holds a pose with torque on; Running
/// plays a gait; Stopping ramps it to rest; Fault and EStop are latched until cleared.
enum class MotionState : std::uint8_t { Disarmed, Armed, Running, Stopping, Fault, EStop };

/// "disarmed", "armed", "running", "stopping", "fault", "estop".
const char* motion_state_name(MotionState state);

/// What kind of line a ControlEvent is.
enum class EventKind : std::uint8_t { Info, Action, Warning, Fault, Mark };

const char* event_kind_name(EventKind kind);

/// A line for the log pane and the recording: operator actions, faults, warnings, marks.
/// Fixed-size so the control tick can emit it without allocating.
struct ControlEvent {
  static constexpr std::size_t kTextCapacity =
      512;  ///< room for the longest message: none is ever cut

  double t_s = 0.0;
  std::uint64_t tick = 0;
  EventKind kind = EventKind::Info;
  std::array<char, kTextCapacity> text{};  ///< NUL-terminated, truncated to fit

  std::string_view text_view() const;
  void set_text(std::string_view s);
};

/// At most this many gait parameters are recorded per tick (every shipped gait has fewer).
inline constexpr std::size_t kMaxRecordedParams = 48;

/// Everything one control tick did, for the recording and the flight recorder. The per-module
/// vectors are sized once (resize()); copying a record into another of the same size does not
/// allocate.
struct TickRecord {
  double t_s = 0.0;  ///< control time since start
  std::uint64_t tick = 0;
  MotionState state = MotionState::Disarmed;
  std::uint16_t gait = 0;  ///< index into the gait list the recorder was given
  double gait_time_s = 0.0;
  double speed = 1.0;
  std::int8_t direction = 1;
  bool on_side = false;
  double late_s = 0.0;  ///< how late the tick started after its deadline
  std::uint64_t overruns = 0;

  /// The gait parameters in effect (after ramps and derating), in gait_params() order.
  std::array<double, kMaxRecordedParams> params{};
  std::uint16_t param_count = 0;

  std::vector<double> desired_deg;  ///< the gait (blended), before the limiter
  std::vector<double> goal_deg;     ///< what was sent, after the limiter
  std::vector<double> present_deg;  ///< last reading (see stale)
  std::vector<double> current_ma;
  std::vector<double> temperature_c;
  std::vector<std::uint8_t> error_bits;  ///< Hardware Error Status
  std::vector<std::uint8_t> stale;       ///< 1 when the reading is old
  std::vector<std::uint8_t> clamp_bits;  ///< clamp_bits from the limiter

  void resize(std::size_t modules) {
    for (auto* v : {&desired_deg, &goal_deg, &present_deg, &current_ma, &temperature_c}) {
      v->assign(modules, 0.0);
    }
    for (auto* v : {&error_bits, &stale, &clamp_bits}) v->assign(modules, 0);
  }
  std::size_t modules() const { return goal_deg.size(); }
};

}  // namespace snake
