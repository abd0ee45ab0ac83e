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

/// "disarmed", "armed", "running", "stopping", "fault", "stop": the words the screen shows (in
/// upper case there), so that a recording and the screen name a state alike.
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

/// Everything one control tick did, for the recording and the flight recorder. Its vectors are
/// sized once (resize()); copying a record into another of the same sizes does not allocate.
struct TickRecord {
  double t_s = 0.0;  ///< control time since start
  std::uint64_t tick = 0;
  MotionState state = MotionState::Disarmed;
  std::uint16_t gait = 0;    ///< index into the gait list the recorder was given
  double gait_time_s = 0.0;  ///< the motion source's own time
  double phase_deg = 0.0;    ///< where the source is in its cycle, 0..360
  double speed = 1.0;
  std::int8_t direction = 1;
  bool on_side = false;
  double late_s = 0.0;  ///< how late the tick started after its deadline
  std::uint64_t overruns = 0;

  /// The gait parameters in effect (after ramps and derating), in gait_params() order: the first
  /// param_count entries are the gait's. Sized by resize() for the gait with the most
  /// parameters, so that no gait is too large to record.
  std::vector<double> params;
  std::size_t param_count = 0;

  std::vector<double> desired_deg;  ///< the gait (blended), before the limiter
  std::vector<double> goal_deg;     ///< what was sent, after the limiter
  std::vector<double> present_deg;  ///< last reading (see stale)
  std::vector<double> current_ma;
  std::vector<double> voltage_v;  ///< input voltage at the servo (ServoFeedback::voltage_v)
  std::vector<double> temperature_c;
  std::vector<std::uint8_t> error_bits;  ///< Hardware Error Status
  std::vector<std::uint8_t> stale;       ///< 1 when the reading is old
  std::vector<std::uint8_t> clamp_bits;  ///< clamp_bits from the limiter

  /// Where the body is on the ground (the dry run's locomotion model; RecorderConfig::world):
  /// x_m, y_m, heading_deg and per module contact_N. NaN / 0 without a model.
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_deg = 0.0;
  std::vector<std::uint8_t> contact;

  /// Sizes the per-module vectors to `modules` and params to `params` (the largest gait's
  /// parameter count; see RecorderConfig::max_params()), all zero, and param_count to 0.
  void resize(std::size_t modules, std::size_t params);
  std::size_t modules() const { return goal_deg.size(); }
};

}  // namespace snake
