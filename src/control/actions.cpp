// The action vocabulary: one table of names, arguments and descriptions; commands built from text.
#include "snake/control/actions.hpp"

#include "snake/core/did_you_mean.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <string>
#include <system_error>
#include <vector>

namespace snake {
namespace {

using enum ActionArgs;

constexpr std::array kActions = {
    ActionInfo{ActionId::MotionArm, "motion.arm", None, "motion.arm",
               "torque on, holding the present pose (nothing moves)"},
    ActionInfo{ActionId::MotionDisarm, "motion.disarm", None, "motion.disarm",
               "torque off: the robot goes limp"},
    ActionInfo{ActionId::MotionStart, "motion.start", None, "motion.start",
               "start (or resume) the selected gait, blending from the present pose"},
    ActionInfo{ActionId::MotionStop, "motion.stop", None, "motion.stop",
               "ramp the gait to rest, then hold"},
    ActionInfo{ActionId::MotionEstop, "motion.estop", None, "motion.estop",
               "stop now per the robot's stop policy (hold or limp); latched until "
               "motion.clear_fault"},
    ActionInfo{ActionId::MotionClearFault, "motion.clear_fault", None, "motion.clear_fault",
               "clear a latched stop or fault once its cause is gone (nothing moves)"},
    ActionInfo{ActionId::MotionHome, "motion.home", None, "motion.home",
               "move to the straight pose and hold"},
    ActionInfo{ActionId::GaitSelect, "gait.select", GaitName, "gait.select NAME",
               "choose the gait by name (a running gait blends into it)"},
    ActionInfo{ActionId::GaitNext, "gait.next", None, "gait.next",
               "choose the next gait of the library"},
    ActionInfo{ActionId::GaitPrev, "gait.prev", None, "gait.prev",
               "choose the previous gait of the library"},
    ActionInfo{ActionId::GaitSet, "gait.set", ParamValue, "gait.set AXIS.KEY VALUE",
               "set a gait parameter (clamped to its range, ramped)"},
    ActionInfo{ActionId::GaitIncrease, "gait.increase", Param, "gait.increase AXIS.KEY",
               "raise a gait parameter by its step"},
    ActionInfo{ActionId::GaitDecrease, "gait.decrease", Param, "gait.decrease AXIS.KEY",
               "lower a gait parameter by its step"},
    ActionInfo{ActionId::GaitReverse, "gait.reverse", None, "gait.reverse",
               "reverse the direction of travel"},
    ActionInfo{ActionId::GaitFaster, "gait.faster", None, "gait.faster",
               "speed the gait up by a step"},
    ActionInfo{ActionId::GaitSlower, "gait.slower", None, "gait.slower",
               "slow the gait down by a step"},
    ActionInfo{ActionId::SteerLeft, "steer.left", None, "steer.left",
               "steer left by a step (the lateral offset bends the body into an arc)"},
    ActionInfo{ActionId::SteerRight, "steer.right", None, "steer.right",
               "steer right by a step (the lateral offset bends the body into an arc)"},
    ActionInfo{ActionId::SteerCenter, "steer.center", None, "steer.center",
               "go straight again (the lateral offset back to the gait file's value)"},
    ActionInfo{ActionId::BodySwapAxes, "body.swap_axes", None, "body.swap_axes",
               "the robot has rolled onto its side: swap vertical and lateral modules"},
    ActionInfo{ActionId::SequenceNext, "sequence.next", None, "sequence.next",
               "a sequence waiting at a gate goes on (or an operator-ended gait phase ends)"},
    ActionInfo{ActionId::SequenceBack, "sequence.back", None, "sequence.back",
               "a sequence returns to its previous keyframe along the same path, and waits"},
    ActionInfo{ActionId::SequencePause, "sequence.pause", None, "sequence.pause",
               "pause the running sequence where it is; again to resume"},
    ActionInfo{ActionId::SequenceAbort, "sequence.abort", AbortTo, "sequence.abort [hold|home]",
               "abandon the sequence: ramp to rest and hold (default), or move home"},
    ActionInfo{ActionId::ServoReboot, "servo.reboot", ServoId, "servo.reboot [ID]",
               "reboot one servo (clears its hardware error; re-arm afterwards)"},
    ActionInfo{ActionId::ServoPing, "servo.ping", ServoId, "servo.ping [ID]",
               "ping one servo: is it there, which model and firmware"},
    ActionInfo{ActionId::ServoLed, "servo.led", ServoId, "servo.led [ID]",
               "switch one servo's LED on or off (find it on the robot)"},
    ActionInfo{ActionId::ServoTorque, "servo.torque", ServoId, "servo.torque [ID]",
               "switch one servo's torque on or off (only while nothing runs)"},
    ActionInfo{ActionId::ServoInspect, "servo.inspect", ServoId, "servo.inspect [ID]",
               "read one servo's control table (limits, modes, state) for the detail view"},
    ActionInfo{ActionId::ServoJogUp, "servo.jog_up", ServoId, "servo.jog_up [ID]",
               "turn one joint up by the jog step (shape a pose to teach; armed, holding)"},
    ActionInfo{ActionId::ServoJogDown, "servo.jog_down", ServoId, "servo.jog_down [ID]",
               "turn one joint down by the jog step (shape a pose to teach; armed, holding)"},
    ActionInfo{ActionId::RecordMark, "record.mark", Text, "record.mark TEXT",
               "drop an annotation into the recording"},
    ActionInfo{ActionId::AppQuit, "app.quit", None, "app.quit",
               "stop the robot and leave the console"},
    ActionInfo{
        ActionId::GaitSave, "gait.save", None, "gait.save",
        "save the gait in effect as NAME-tuned.toml in its folder (press twice to overwrite)"},
    ActionInfo{ActionId::UiHelp, "ui.help", None, "ui.help", "show or hide the keymap help"},
    ActionInfo{
        ActionId::UiGaitPicker, "ui.gait_picker", None, "ui.gait_picker",
        "open the gait picker (move with the parameter keys; enter or start picks, never starts)"},
    ActionInfo{ActionId::UiParamNext, "ui.param_next", None, "ui.param_next",
               "move the parameter cursor down"},
    ActionInfo{ActionId::UiParamPrev, "ui.param_prev", None, "ui.param_prev",
               "move the parameter cursor up"},
    ActionInfo{ActionId::UiParamIncrease, "ui.param_increase", None, "ui.param_increase",
               "raise the parameter under the cursor by its step"},
    ActionInfo{ActionId::UiParamDecrease, "ui.param_decrease", None, "ui.param_decrease",
               "lower the parameter under the cursor by its step"},
    ActionInfo{ActionId::UiScrollUp, "ui.scroll_up", None, "ui.scroll_up",
               "scroll the servo table up"},
    ActionInfo{ActionId::UiScrollDown, "ui.scroll_down", None, "ui.scroll_down",
               "scroll the servo table down"},
    ActionInfo{ActionId::UiServoPrev, "ui.servo_prev", None, "ui.servo_prev",
               "move the servo cursor up the table"},
    ActionInfo{ActionId::UiServoNext, "ui.servo_next", None, "ui.servo_next",
               "move the servo cursor down the table"},
    ActionInfo{ActionId::UiServoDetail, "ui.servo_detail", None, "ui.servo_detail",
               "open or close the detail view of the servo under the cursor"},
    ActionInfo{ActionId::UiLog, "ui.log", None, "ui.log",
               "open or close the full-screen log (scrollback of the whole run, filters)"},
    ActionInfo{ActionId::UiMark, "ui.mark", None, "ui.mark",
               "type a mark for the recording and the log (enter drops it, esc cancels)"},
    ActionInfo{ActionId::UiInputTester, "ui.input_tester", None, "ui.input_tester",
               "show the gamepad tester: live axes and buttons, and what each does now"},
    ActionInfo{ActionId::UiTeach, "ui.teach", None, "ui.teach",
               "enter or leave teach-in: capture poses as keyframes, time them, play, save"},
    ActionInfo{ActionId::UiWorld, "ui.world", None, "ui.world",
               "dry run: show the world view (where the body goes, its trail) or the shape again"},
    ActionInfo{ActionId::UiPlot, "ui.plot", None, "ui.plot",
               "show the strip charts of the servo under the cursor in the shape's pane, or hide"},
    ActionInfo{ActionId::UiPlotSignal, "ui.plot_signal", None, "ui.plot_signal",
               "strip charts: the next set of signals (angles, tracking error, current, "
               "temperature, parameter, lateness)"},
    ActionInfo{ActionId::UiPlotScale, "ui.plot_scale", None, "ui.plot_scale",
               "strip charts: autoscale or the signal's fixed range"},
    ActionInfo{ActionId::UiPlotSpan, "ui.plot_span", None, "ui.plot_span",
               "strip charts: show the last 10, 30 or 60 seconds"},
    ActionInfo{ActionId::ReplayPlayPause, "replay.play_pause", None, "replay.play_pause",
               "replay: play or pause"},
    ActionInfo{ActionId::ReplayStepBack, "replay.step_back", None, "replay.step_back",
               "replay: pause and go back one tick"},
    ActionInfo{ActionId::ReplayStepForward, "replay.step_forward", None, "replay.step_forward",
               "replay: pause and go forward one tick"},
    ActionInfo{ActionId::ReplaySlower, "replay.slower", None, "replay.slower",
               "replay: play slower (down to 0.1x)"},
    ActionInfo{ActionId::ReplayFaster, "replay.faster", None, "replay.faster",
               "replay: play faster (up to 10x)"},
    ActionInfo{ActionId::ReplayRewind, "replay.rewind", None, "replay.rewind",
               "replay: back 5 seconds"},
    ActionInfo{ActionId::ReplaySkip, "replay.skip", None, "replay.skip",
               "replay: forward 5 seconds"},
    ActionInfo{ActionId::ReplayPrevEvent, "replay.prev_event", None, "replay.prev_event",
               "replay: jump back to the previous event, mark or fault"},
    ActionInfo{ActionId::ReplayNextEvent, "replay.next_event", None, "replay.next_event",
               "replay: jump to the next event, mark or fault"},
    ActionInfo{ActionId::ReplaySeek, "replay.seek", None, "replay.seek",
               "replay: type a time to go to (seconds, m:ss, or +/- seconds from here)"},
};

// Lookups index the table by id, so a row out of place would silently run the wrong action.
constexpr bool rows_in_enum_order() {
  for (std::size_t i = 0; i < kActions.size(); ++i) {
    if (static_cast<std::size_t>(kActions[i].id) != i) return false;
  }
  return kActions.back().id == ActionId::ReplaySeek;
}
static_assert(rows_in_enum_order(), "action_table() rows must follow ActionId's order");

/// Servo ids 253..255 are reserved or broadcast in Dynamixel Protocol 2.0.
constexpr int kMaxServoId = 252;
constexpr std::size_t kMaxText = Command::kTextCapacity - 1;

std::optional<std::string> closest_action(std::string_view word) {
  std::vector<std::string> names;
  for (const ActionInfo& a : kActions) names.emplace_back(a.name);
  return did_you_mean(word, names);
}

/// "'gait.set' " as messages about an action start.
std::string quoted(std::string_view name) {
  std::string out(1, '\'');
  out.append(name).append("' ");
  return out;
}

/// The usage without the action's name: "AXIS.KEY VALUE".
std::string_view arguments_of(const ActionInfo& info) {
  std::string_view usage = info.usage;
  usage.remove_prefix(std::min(usage.size(), info.name.size()));
  if (!usage.empty() && usage.front() == ' ') usage.remove_prefix(1);
  return usage;
}

std::size_t argument_count(ActionArgs args) {
  switch (args) {
    case None:
      return 0;
    case GaitName:
    case Param:
    case ServoId:
    case Text:
    case AbortTo:
      return 1;
    case ParamValue:
      return 2;
  }
  return 0;
}

/// Checks that `s` fits a command's text; `what` names the argument in the message.
bool fits(const ActionInfo& info, std::string_view what, const std::string& s, std::string& error) {
  if (s.size() <= kMaxText) return true;
  error = quoted(info.name) + std::string(what) + " is too long (max " + std::to_string(kMaxText) +
          " characters)";
  return false;
}

bool read_name(const ActionInfo& info, const std::string& s, std::string& error) {
  if (s.empty()) {
    error = quoted(info.name) + "NAME must not be empty";
    return false;
  }
  return fits(info, "NAME", s, error);
}

/// Parameter paths are checked against the gait when the command runs; here only their shape:
/// dot-separated words ("lateral.amplitude_deg", "rear.lateral.phase_deg"), or one word for a
/// sequence's own parameter ("stair_height_mm").
bool read_param(const ActionInfo& info, const std::string& s, std::string& error) {
  bool ok = !s.empty();
  std::size_t word = 0;  // characters in the current word
  for (const char c : s) {
    const bool word_char = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                           (c >= '0' && c <= '9') || c == '_' || c == '-';
    if (c == '.') {
      ok = ok && word > 0;
      word = 0;
    } else if (word_char) {
      ++word;
    } else {
      ok = false;
    }
  }
  if (!ok || word == 0) {
    error = quoted(info.name) + "AXIS.KEY must be a parameter path such as " +
            "'lateral.amplitude_deg' (or a sequence's parameter such as 'stair_height_mm'), not '" +
            s + "'";
    return false;
  }
  return fits(info, "AXIS.KEY", s, error);
}

std::optional<double> read_value(const ActionInfo& info, const std::string& s, std::string& error) {
  double v = 0.0;
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, v);
  // from_chars also reads "nan" and "inf", which no parameter can take.
  if (ec != std::errc{} || ptr != end || !std::isfinite(v)) {
    error = quoted(info.name) + "VALUE must be a number, not '" + s + "'";
    return std::nullopt;
  }
  return v;
}

std::optional<int> read_servo_id(const ActionInfo& info, const std::string& s, std::string& error) {
  int id = -1;
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, id);
  if (ec != std::errc{} || ptr != end || id < 0 || id > kMaxServoId) {
    error = quoted(info.name) + "ID must be a servo id from 0 to " + std::to_string(kMaxServoId) +
            ", not '" + s + "'";
    return std::nullopt;
  }
  return id;
}

}  // namespace

std::span<const ActionInfo> action_table() {
  return kActions;
}

const ActionInfo& action_info(ActionId id) {
  return kActions[static_cast<std::size_t>(id)];
}

std::optional<ActionId> find_action(std::string_view name) {
  for (const ActionInfo& a : kActions) {
    if (a.name == name) return a.id;
  }
  return std::nullopt;
}

std::string_view Command::text_view() const {
  const auto nul = std::find(text.begin(), text.end(), '\0');
  return {text.data(), static_cast<std::size_t>(nul - text.begin())};
}

void Command::set_text(std::string_view s) {
  std::size_t n = std::min(s.size(), kTextCapacity - 1);
  // Never cut a UTF-8 character in half: back up over its continuation bytes.
  if (n < s.size()) {
    while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;
  }
  std::copy_n(s.begin(), n, text.begin());
  std::fill(text.begin() + static_cast<std::ptrdiff_t>(n), text.end(), '\0');
}

std::optional<Command> make_command(std::string_view action, std::span<const std::string> args,
                                    std::string& error) {
  const std::optional<ActionId> id = find_action(action);
  if (!id) {
    error = "unknown action '" + std::string(action) + "'";
    if (auto suggestion = closest_action(action)) {
      error.append(" (did you mean '").append(*suggestion).append("'?)");
    }
    return std::nullopt;
  }
  const ActionInfo& info = action_info(*id);
  // A servo action's ID may be left out: a keymap binding acts on the servo under the cursor.
  const bool id_left_out = (info.args == ServoId || info.args == AbortTo) && args.empty();
  if (args.size() != argument_count(info.args) && !id_left_out) {
    error = quoted(info.name) + "takes " +
            (info.args == None ? std::string("no arguments") : std::string(arguments_of(info)));
    return std::nullopt;
  }
  Command command;
  command.action = *id;
  switch (info.args) {
    case None:
      break;
    case GaitName:
      if (!read_name(info, args[0], error)) return std::nullopt;
      command.set_text(args[0]);
      break;
    case ParamValue: {
      const bool path_ok = read_param(info, args[0], error);
      if (!path_ok) return std::nullopt;
      const auto value = read_value(info, args[1], error);
      if (!value) return std::nullopt;
      command.set_text(args[0]);
      command.value = *value;
      break;
    }
    case Param:
      if (!read_param(info, args[0], error)) return std::nullopt;
      command.set_text(args[0]);
      break;
    case ServoId: {
      if (id_left_out) break;
      const auto servo = read_servo_id(info, args[0], error);
      if (!servo) return std::nullopt;
      command.servo_id = *servo;
      break;
    }
    case Text:
      if (!fits(info, "TEXT", args[0], error)) return std::nullopt;
      command.set_text(args[0]);
      break;
    case AbortTo:
      if (id_left_out) {
        command.set_text("hold");
      } else if (args[0] == "hold" || args[0] == "home") {
        command.set_text(args[0]);
      } else {
        error = quoted(info.name) + "takes hold or home, not '" + args[0] + "'";
        return std::nullopt;
      }
      break;
  }
  return command;
}

std::string describe_command(const Command& command) {
  const ActionInfo& info = action_info(command.action);
  std::string out(info.name);
  switch (info.args) {
    case None:
      break;
    case GaitName:
    case Param:
    case Text:
    case AbortTo:
      if (!command.text_view().empty()) out.append(" ").append(command.text_view());
      break;
    case ParamValue: {
      // Shortest text that reads back as the same double: 35, 35.5, 0.1.
      std::array<char, 32> buf{};
      const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), command.value);
      out.append(" ").append(command.text_view()).append(" ");
      out.append(buf.data(), ec == std::errc{} ? end : buf.data());
      break;
    }
    case ServoId:
      if (command.servo_id >= 0) out.append(" ").append(std::to_string(command.servo_id));
      break;
  }
  return out;
}

}  // namespace snake
