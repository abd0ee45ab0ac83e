#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace snake {

/// Every operator action, the one vocabulary of keymaps, joystick mappings, scripts, the help
/// screen and --list-actions.
enum class ActionId : std::uint8_t {
  MotionArm,
  MotionDisarm,
  MotionStart,
  MotionStop,
  MotionEstop,
  MotionClearFault,
  MotionHome,
  GaitSelect,
  GaitNext,
  GaitPrev,
  GaitSet,
  GaitIncrease,
  GaitDecrease,
  GaitReverse,
  GaitFaster,
  GaitSlower,
  SteerLeft,
  SteerRight,
  SteerCenter,
  BodySwapAxes,
  SequenceNext,
  SequenceBack,
  SequencePause,
  SequenceAbort,
  ServoReboot,
  ServoPing,
  ServoLed,
  ServoTorque,
  ServoInspect,
  ServoJogUp,
  ServoJogDown,
  RecordMark,
  AppQuit,
  // The console's own actions: the console handles them on its own thread (file I/O, what the
  // screen shows); the control loop ignores them and scripts cannot use them.
  GaitSave,
  UiHelp,
  UiGaitPicker,
  UiParamNext,
  UiParamPrev,
  UiParamIncrease,
  UiParamDecrease,
  UiScrollUp,
  UiScrollDown,
  UiServoPrev,
  UiServoNext,
  UiServoDetail,
  UiLog,
  UiMark,
  UiInputTester,
  UiTeach,
  UiWorld,
  UiPlot,
  UiPlotSignal,
  UiPlotScale,
  UiPlotSpan,
  // Replay (--replay): move through the recording. Outside a replay they only say so.
  ReplayPlayPause,
  ReplayStepBack,
  ReplayStepForward,
  ReplaySlower,
  ReplayFaster,
  ReplayRewind,
  ReplaySkip,
  ReplayPrevEvent,
  ReplayNextEvent,
  ReplaySeek,
};

/// True for the actions only the console handles (ui.*, replay.*, gait.save): never the control
/// loop's.
constexpr bool is_ui_action(ActionId id) {
  return id >= ActionId::GaitSave;
}

/// True for replay.*: the replay console's moves through its recording.
constexpr bool is_replay_action(ActionId id) {
  return id >= ActionId::ReplayPlayPause && id <= ActionId::ReplaySeek;
}

/// What arguments an action takes.
enum class ActionArgs : std::uint8_t {
  None,
  GaitName,    ///< gait.select NAME
  ParamValue,  ///< gait.set AXIS.KEY VALUE
  Param,       ///< gait.increase AXIS.KEY
  ServoId,     ///< servo.reboot [ID]: without ID (a keymap), the servo under the console's cursor
  Text,        ///< record.mark TEXT
  AbortTo,     ///< sequence.abort [hold|home]: text "hold" (the default) or "home"
};

struct ActionInfo {
  ActionId id;
  std::string_view name;  ///< "motion.arm"
  ActionArgs args;
  std::string_view usage;        ///< "gait.set AXIS.KEY VALUE"
  std::string_view description;  ///< one line, for --list-actions and the help overlay
};

/// The table, in a stable order (the enum's).
std::span<const ActionInfo> action_table();
const ActionInfo& action_info(ActionId id);
std::optional<ActionId> find_action(std::string_view name);

/// One operator action with its arguments, fixed-size so that it crosses the command queue and
/// enters the control tick without allocating.
struct Command {
  static constexpr std::size_t kTextCapacity = 96;

  ActionId action = ActionId::MotionStop;
  /// Gait name, parameter path or mark text, NUL-terminated, truncated to fit.
  std::array<char, kTextCapacity> text{};
  double value = 0.0;  ///< gait.set's value
  /// servo.*'s id; -1 = none given (a keymap binding: the console fills in the selected servo,
  /// and the control loop refuses a servo command that still has none).
  int servo_id = -1;
  /// Sent by a held ("momentary") binding: renews the operator-input lease, and a held
  /// motion.start makes motion depend on the lease.
  bool held = false;
  /// The held key was let go (terminals that report key release, such as the kitty keyboard
  /// protocol): the lease ends at once instead of timing out.
  bool released = false;

  std::string_view text_view() const;
  void set_text(std::string_view s);
};

/// Builds a command from an action name and its arguments as written in a script or keymap;
/// nothing, with `error` set, when the name is unknown or the arguments do not fit.
std::optional<Command> make_command(std::string_view action, std::span<const std::string> args,
                                    std::string& error);

/// "gait.set lateral.amplitude_deg 35" for logs and recordings.
std::string describe_command(const Command& command);

}  // namespace snake
