// The interactive run: wires the loop, the recorder and the console UI together.
#include "console_run.hpp"

#include <filesystem>

#include <fmt/core.h>

#include <cmath>
#include <optional>
#include <span>

#include "gamepad_link.hpp"
#include "session.hpp"
#include "snake/config/gait_writer.hpp"
#include "snake/core/process_clock.hpp"
#include "snake/tui/console_app.hpp"

namespace snake::app {
namespace {

/// One entry of the footer: an action (and its opposite, sharing the entry: "up/down param").
struct FooterEntry {
  ActionId action;
  std::optional<ActionId> pair;
  const char* label;
};

// Most needed first: the footer is cut at the terminal's width.
constexpr FooterEntry kLiveFooter[] = {
    {ActionId::UiHelp, {}, "help"},
    {ActionId::MotionEstop, {}, "STOP"},
    {ActionId::MotionArm, {}, "arm"},
    {ActionId::MotionStart, {}, "start"},
    {ActionId::MotionStop, {}, "stop"},
    {ActionId::UiLog, {}, "log"},
    // Before arming with a pad, the operator checks it here: it must be findable.
    {ActionId::UiInputTester, {}, "pad test"},
    {ActionId::UiGaitPicker, {}, "gait"},
    {ActionId::UiParamPrev, ActionId::UiParamNext, "param"},
    {ActionId::UiParamIncrease, ActionId::UiParamDecrease, "adjust"},
    {ActionId::UiServoPrev, ActionId::UiServoNext, "servo"},
    {ActionId::UiServoDetail, {}, "detail"},
    {ActionId::MotionClearFault, {}, "clear"},
    {ActionId::UiMark, {}, "mark"},
    {ActionId::GaitReverse, {}, "reverse"},
    {ActionId::SteerLeft, ActionId::SteerRight, "steer"},
    // A sequence's gates: the gait panel lists them all while one runs.
    {ActionId::SequenceNext, {}, "next"},
    {ActionId::ServoJogDown, ActionId::ServoJogUp, "jog"},
    {ActionId::UiTeach, {}, "teach"},
    {ActionId::AppQuit, {}, "quit"},
};

// A replay moves nothing: its footer is the player's keys.
constexpr FooterEntry kReplayFooter[] = {
    {ActionId::UiHelp, {}, "help"},
    {ActionId::ReplayPlayPause, {}, "play/pause"},
    {ActionId::ReplayStepBack, ActionId::ReplayStepForward, "step"},
    {ActionId::ReplaySlower, ActionId::ReplayFaster, "speed"},
    {ActionId::ReplayRewind, ActionId::ReplaySkip, "-/+5s"},
    {ActionId::ReplayPrevEvent, ActionId::ReplayNextEvent, "event"},
    {ActionId::ReplaySeek, {}, "go to"},
    {ActionId::UiPlot, {}, "plot"},
    {ActionId::UiServoPrev, ActionId::UiServoNext, "servo"},
    {ActionId::UiLog, {}, "log"},
    {ActionId::AppQuit, {}, "quit"},
};

/// The footer: the keys an operator needs first, as the active keymap binds them.
std::string footer(const Keymap& keymap, std::span<const FooterEntry> entries) {
  std::string out;
  for (const FooterEntry& e : entries) {
    std::string chord = keymap.chord_for(e.action);
    // A keymap without the typed mark may still drop a fixed one.
    if (chord.empty() && e.action == ActionId::UiMark)
      chord = keymap.chord_for(ActionId::RecordMark);
    if (chord.empty()) continue;
    if (e.pair) {
      const std::string other = keymap.chord_for(*e.pair);
      if (!other.empty()) chord += "/" + other;
    }
    out += fmt::format("{}{} {}", out.empty() ? " " : "  ", chord, e.label);
  }
  return out;
}

}  // namespace

void describe_keys(ConsoleInfo& info, const Keymap& keymap) {
  for (const Binding& b : keymap.bindings) {
    info.keys.push_back({b.chord, b.action_text,
                         std::string(action_info(b.command.action).description),
                         b.mode == BindingMode::Hold});
  }
  info.footer =
      info.replay_file.empty() ? footer(keymap, kLiveFooter) : footer(keymap, kReplayFooter);
  info.gamepad = keymap.gamepad;  // the input tester shows what each pad input does
}

namespace {

ConsoleInfo console_info(const RobotModel& robot, const ControlLoop& loop, const ServoBus& bus,
                         const Keymap& keymap, const ConsoleRunConfig& config) {
  ConsoleInfo info;
  info.robot = &robot;
  // The loop's motion sources in its order: its gaits, its sequences, the teach-in slot.
  for (std::size_t g = 0; g < loop.gaits().size(); ++g) {
    info.sources.push_back(gait_source(loop.gaits()[g], loop.param_paths(g)));
  }
  for (const SequenceSpec& q : loop.sequences()) info.sources.push_back(sequence_source(q));
  if (loop.teach_slot() < loop.source_count()) {
    SourceInfo teach;
    teach.name = loop.source_name(loop.teach_slot());
    teach.kind = "sequence";
    teach.description = loop.source_description(loop.teach_slot());
    info.sources.push_back(std::move(teach));
  }
  // --- replay to the robot (issue 14): the sources after the teach-in slot. ---
  for (std::size_t i = info.sources.size(), k = 0; i < loop.source_count(); ++i, ++k) {
    SourceInfo more;
    more.name = loop.source_name(i);
    more.kind = loop.source_kind(i);
    if (k < config.more_sources.descriptions.size()) {
      more.description = config.more_sources.descriptions[k];
    }
    info.sources.push_back(std::move(more));
  }
  info.bus = bus.describe();
  info.dry_run = bus.simulated();
  info.port = config.port;
  info.recording = config.record.value_or("");
  info.target_rate_hz = config.loop.rate_hz;
  describe_keys(info, keymap);
  return info;
}

/// gait.save for the console: the loop's gait `gait` (its file, with the values in effect in the
/// loop's parameter order) saved as NAME-tuned.toml in `folder` (ConsoleRunConfig::gaits_dir). Runs
/// on the UI thread; reads only what the loop never changes after construction.
GaitSaveResult save_gait(const ControlLoop& loop, std::size_t gait, std::span<const double> values,
                         bool overwrite, const std::string& folder) {
  GaitSaveResult out;
  if (gait >= loop.gaits().size()) {
    out.message = "not saved: no gait " + std::to_string(gait);
    return out;
  }
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);  // the user's gaits folder, at its first save
  SaveGaitOutcome saved =
      save_tuned_gait(loop.gaits()[gait], loop.param_paths(gait), values, overwrite, folder);
  switch (saved.status) {
    case SaveGaitOutcome::Status::Saved:
      out.status = GaitSaveResult::Status::Saved;
      break;
    case SaveGaitOutcome::Status::Exists:
      out.status = GaitSaveResult::Status::Exists;
      break;
    case SaveGaitOutcome::Status::Failed:
      out.status = GaitSaveResult::Status::Failed;
      break;
  }
  out.path = std::move(saved.path);
  out.message = std::move(saved.message);
  out.changes = std::move(saved.changes);
  return out;
}

/// Teach-in's playback: the taught poses at `speed` (their times stretched by 1 / speed) into
/// the loop's teach-in slot, selected and started. The loop refuses the start, saying why, when
/// the robot is not armed.
std::string play_taught(ControlLoop& loop, SequenceSpec spec, double speed) {
  if (!(std::isfinite(speed) && speed > 0.0 && speed <= 1.0)) {
    return "speed " + std::to_string(speed) + " is not from 0 to 1";
  }
  for (SequencePhase& phase : spec.phases) {
    for (Keyframe& k : phase.keyframes) {
      k.move_s /= speed;
      k.hold_s /= speed;
    }
  }
  std::string refused = loop.load_teach_sequence(std::move(spec));
  if (!refused.empty()) return refused;
  const std::string_view name = loop.source_name(loop.teach_slot());
  Command select = simple_command(ActionId::GaitSelect, name);
  if (!loop.submit(select) || !loop.submit(simple_command(ActionId::MotionStart))) {
    return "the loop's command queue is full";
  }
  return {};
}

/// Teach-in's save: the sequence as NAME.toml in the gait folder (config/gait_writer).
SequenceSaveResult save_taught(const SequenceSpec& spec, const std::string& gaits_dir,
                               bool overwrite) {
  std::error_code ec;
  std::filesystem::create_directories(gaits_dir, ec);  // the user's gaits folder, at its first save
  const SaveGaitOutcome saved = save_sequence_file(spec, gaits_dir, overwrite);
  SequenceSaveResult out;
  out.status = saved.status == SaveGaitOutcome::Status::Saved ? SequenceSaveResult::Status::Saved
               : saved.status == SaveGaitOutcome::Status::Exists
                   ? SequenceSaveResult::Status::Exists
                   : SequenceSaveResult::Status::Failed;
  out.path = saved.path;
  out.message = saved.message;
  return out;
}

}  // namespace

int run_interactive(const RobotModel& robot, std::vector<GaitSpec> gaits, ServoBus& bus,
                    const Keymap& keymap, const ConsoleRunConfig& config,
                    const std::atomic<bool>& keep_going) {
  // The console's loop has the teach-in slot: poses taught on screen play there.
  ControlLoop loop(robot, std::move(gaits), config.sequences, bus, config.loop, true,
                   config.more_sources.build());
  loop.enable_event_queue();  // the console's log keeps every line of the run
  const std::unique_ptr<Recorder> recorder = attach_recorder(
      loop, robot.module_count(), config.record, config.metadata, bus.world() != nullptr);
  if (!recorder) return 1;
  // The self-test's findings go to the log pane: the console opens even with servos missing,
  // observing only, so the operator sees which ones.
  for (const std::string& w : config.warnings) loop.note(EventKind::Warning, w);
  // The gamepad: its own poll thread, stopped (by the link's destructor) before the loop goes.
  std::unique_ptr<GamepadLink> pad;
  if (config.joystick) {
    std::vector<std::string> pad_warnings;
    std::string error;
    GamepadOptions options;
    options.controller_db = config.controller_db;
    pad = GamepadLink::start(loop, keymap.gamepad, options, pad_warnings, error);
    for (const std::string& w : pad_warnings) loop.note(EventKind::Warning, w);
    if (!pad) loop.note(EventKind::Warning, "no gamepad: " + error + " (keyboard only)");
  }
  loop.start(process_seconds());
  loop.set_script(opening_commands(config.gait, config.orientation, config.script));

  ConsoleHooks hooks;
  hooks.external = pad ? &pad->external() : nullptr;
  hooks.save_gait = [&loop, &config](std::size_t gait, std::span<const double> values,
                                     bool overwrite) {
    return save_gait(loop, gait, values, overwrite, config.gaits_dir);
  };
  hooks.play_sequence = [&loop](SequenceSpec spec, double speed) {
    return play_taught(loop, std::move(spec), speed);
  };
  hooks.save_sequence = [&config](const SequenceSpec& spec, bool overwrite) {
    return save_taught(spec, config.gaits_dir, overwrite);
  };
  const int status = run_console(loop, console_info(robot, loop, bus, keymap, config), keymap,
                                 keep_going, std::move(hooks));
  pad.reset();  // no more gamepad commands: the loop is about to go
  bus.close();
  const std::uint64_t written = recorder->close();
  fmt::print(
      stderr, "snake-console: {} ticks; ended {}{}\n", loop.ticks(),
      motion_state_name(loop.state()),
      config.record ? fmt::format("; {} ticks recorded to {}", written, *config.record) : "");
  if (recorder->dropped() != 0) {
    fmt::print(stderr, "snake-console: error: {} ticks were not recorded\n", recorder->dropped());
    return 1;
  }
  return status;
}

}  // namespace snake::app
