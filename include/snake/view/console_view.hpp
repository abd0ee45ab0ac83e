#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "snake/control/control_loop.hpp"
#include "snake/gait/gait_spec.hpp"
#include "snake/gait/sequence_spec.hpp"
#include "snake/input/gamepad.hpp"
#include "snake/model/robot_model.hpp"
#include "snake/view/log_book.hpp"
#include "snake/view/text_canvas.hpp"

namespace snake {

/// One line of the help overlay and the footer, generated from the active keymap.
struct KeyHelp {
  std::string chord;        ///< "space", "a", "ctrl+c", "up"
  std::string action;       ///< "motion.estop" (with its arguments when bound with some)
  std::string description;  ///< from the action table
  bool hold = false;        ///< a momentary binding (renews the input lease)
};

/// One motion source the loop can select (a differentiable gait or a keyframe sequence), as the
/// console shows it: in the picker, the gait panel, the status bar.
struct SourceInfo {
  std::string name;
  std::string kind;  ///< "gait" or "sequence"
  std::string description;
  std::string path;  ///< the file it was loaded from ("" when none)
  /// Which folder it came from: "shipped", "source", "user", "here", "given" ("" when none).
  /// The picker shows it when the sources come from more than one folder.
  std::string origin;
  std::vector<std::string> param_paths;  ///< its live parameters, in the snapshot's order
  std::vector<ParamRange> param_ranges;  ///< same order
  /// A sequence's phases: the gait each gait phase runs, "" for a keyframe phase.
  std::vector<std::string> phase_gaits;

  bool is_sequence() const { return kind == "sequence"; }
};

/// A gait as a motion source; `param_paths` in the loop's order (ControlLoop::param_paths), the
/// ranges looked up in the gait by path.
SourceInfo gait_source(const GaitSpec& gait, std::vector<std::string> param_paths);
/// A keyframe sequence as a motion source: its file's named parameters, in file order.
SourceInfo sequence_source(const SequenceSpec& sequence);

/// What does not change while the console runs: built once at start-up.
struct ConsoleInfo {
  const RobotModel* robot = nullptr;
  /// The loop's motion sources in its order (LoopState::gait indexes them): gaits, then sequences.
  std::vector<SourceInfo> sources;
  std::string bus;  ///< "DRY RUN: 16 simulated servos" or "/dev/ttyUSB0 at 1000000 baud"
  /// The serial port asked for (--port), empty for the dry run: the header names it once the
  /// link is up even when `bus` was built before it was ("no bus"). Whether the bus is up
  /// comes from each snapshot, never from `bus`.
  std::string port;
  bool dry_run = true;
  /// The recording a `--replay` console plays, empty for a live console: the status bar says
  /// REPLAY and names it in place of DRY RUN or the port.
  std::string replay_file;
  std::string recording;  ///< the --record path, empty when not recording
  double target_rate_hz = 100.0;
  std::vector<KeyHelp> keys;  ///< the keymap, in file order
  std::string footer;         ///< "? help  space STOP  a arm ..." from the keymap
  bool ascii = false;  ///< draw with ASCII only (TERM=vt100, NO_COLOR terminals that lack UTF-8)
  /// The keymap's `[gamepad]` part (present = false without one): what each pad input does, for
  /// the input tester.
  GamepadMapping gamepad;
};

/// One point of the body's trail on the ground: where its centre of mass was at model time t_s.
struct TrailPoint {
  double t_s = 0.0;
  double x_m = 0.0;
  double y_m = 0.0;
};

/// A series the strip charts (ui.plot) draw from ServoHistory.
enum class PlotSeries : std::uint8_t {
  Desired,      ///< desired_deg of a module
  Goal,         ///< goal_deg of a module (after the limiter)
  Present,      ///< the module's present position (a stale reading is a gap)
  Current,      ///< the module's current, mA (a gap when stale or without a current sensor)
  Temperature,  ///< the module's temperature, deg C (a gap when stale)
  Parameter,    ///< one parameter of the selected motion source (index in its order)
  Lateness,     ///< how late the loop's ticks started, seconds (the worst since the last sample)
};

/// One point of a strip chart: a value at model time t_s; NaN is a gap (never drawn).
struct PlotSample {
  double t_s = 0.0;
  double value = 0.0;
};

/// Short history per module for the sparklines, the strip charts' last minute of every plotted
/// signal, and the dry run's trail on the ground for the world view, kept by the UI thread from
/// snapshots.
class ServoHistory {
 public:
  static constexpr std::size_t kSamples = 64;
  /// The strip charts keep the last kPlotSpanS seconds, one sample per kPlotSpacingS at most
  /// (snapshots the UI sees faster, as a replay's seek does, are thinned): a fixed ring of
  /// kPlotCapacity samples per series, sized at the first add.
  static constexpr double kPlotSpanS = 60.0;
  static constexpr double kPlotSpacingS = 0.025;
  static constexpr std::size_t kPlotCapacity = 2408;
  /// The trail keeps the last kTrailSpanS seconds, one point per kTrailSpacingS at most (the UI
  /// sees every snapshot, far more often): a fixed ring of kTrailCapacity points.
  static constexpr double kTrailSpanS = 30.0;
  static constexpr double kTrailSpacingS = 0.05;
  static constexpr std::size_t kTrailCapacity = 600;

  explicit ServoHistory(std::size_t modules = 0);
  /// Forgets everything (a replay that jumps rebuilds its history from the recording).
  void clear();
  /// Adds one sample per module (tracking error |goal - present|, degrees); stale ones are
  /// skipped for that module.
  void add(const LoopSnapshot& snapshot);
  /// The newest `count` samples of a module, oldest first (fewer when not yet recorded).
  std::vector<double> recent(std::size_t module, std::size_t count) const;
  /// The trail of the centre of mass over the last kTrailSpanS seconds of model time, oldest
  /// first (empty for a real robot: its snapshots carry no valid world). A model clock that goes
  /// back (a new dry run) starts a new trail.
  std::vector<TrailPoint> trail() const;
  /// The samples of one series with from_s <= t_s <= to_s, oldest first, into `out` (cleared;
  /// its capacity is reused). `index` is the module, or the parameter for PlotSeries::Parameter
  /// (only samples since the selected source last changed: a parameter of another gait is not
  /// this one's past), unused for Lateness. Nothing for an index it does not keep.
  void plot_samples(PlotSeries series, std::size_t index, double from_s, double to_s,
                    std::vector<PlotSample>& out) const;
  /// The same, returned.
  std::vector<PlotSample> plot_samples(PlotSeries series, std::size_t index, double from_s,
                                       double to_s) const;
  /// Model time of the newest strip-chart sample (NaN before the first).
  double plot_newest_s() const;

 private:
  /// Where series `series` of the strip charts starts in plot_values_ (kPlotCapacity each).
  std::size_t plot_row(PlotSeries series, std::size_t index) const;
  void add_plot(const LoopSnapshot& snapshot);

  std::vector<std::array<double, kSamples>> samples_;
  std::vector<std::size_t> counts_;
  // The strip charts: one time ring, and for each series a ring of values at the same slots
  // (five per module, then the parameters, then the lateness), floats to halve the memory.
  std::vector<double> plot_t_;
  std::vector<float> plot_values_;
  std::size_t plot_modules_ = 0, plot_params_ = 0;
  std::size_t plot_count_ = 0;         ///< samples added since the charts (re)started
  std::size_t plot_source_since_ = 0;  ///< plot_count_ when the selected source last changed
  std::size_t plot_source_ = 0;        ///< the selected source of the newest sample
  double plot_late_max_s_ = 0.0;       ///< the worst lateness of snapshots thinned away
  bool plot_late_pending_ = false;
  std::array<TrailPoint, kTrailCapacity> trail_{};
  std::size_t trail_count_ = 0;  ///< points added since the trail (re)started
};

/// Which overlay covers the screen.
enum class Overlay : std::uint8_t { None, Help, GaitPicker, Log, ServoDetail, InputTester, Teach };

/// What the status line's text entry is for.
enum class PromptFor : std::uint8_t {
  Mark,       ///< a mark for the recording (record.mark)
  TeachMove,  ///< teach-in: seconds to reach the selected keyframe
  TeachHold,  ///< teach-in: seconds to hold it
  TeachName,  ///< teach-in: the name to save the sequence under
  Seek,       ///< replay: the time to go to (replay.seek)
};

/// Where a replay is, for its time bar (UiState::replay; inactive in a live console).
struct ReplayBar {
  bool active = false;
  double t_s = 0.0;  ///< the replay's position in recording time
  double start_s = 0.0, end_s = 0.0;
  double speed = 1.0;
  bool playing = false;
  std::uint64_t tick = 0;  ///< the row's tick
  /// The recording's events on the bar: time and kind (marks and faults stand out).
  std::vector<std::pair<double, EventKind>> events;
};

/// What the strip charts (ui.plot) show. The signals are those of the servo under the cursor.
enum class PlotSignals : std::uint8_t {
  Angles,         ///< desired, goal and actual angle (deg)
  TrackingError,  ///< goal - actual (deg)
  Current,        ///< mA
  Temperature,    ///< deg C
  Parameter,      ///< the gait parameter under the parameter cursor
  Lateness,       ///< the loop's lateness (ms)
};

struct PlotSettings {
  bool shown = false;  ///< the plot pane replaces the shape (and the world view)
  PlotSignals signals = PlotSignals::Angles;
  bool autoscale = true;  ///< false: the signal's fixed range (joint limits, 0..stall current...)
  double span_s = 10.0;   ///< the last 10, 30 or 60 seconds
};

/// One whole-body pose taught in the console (teach-in): joint angles, 0 = head.
struct TeachKeyframe {
  std::string name;  ///< optional label, "" for none
  std::vector<double> angles_deg;
  double move_s = 2.0;  ///< seconds from the keyframe before (unused for the first)
  double hold_s = 0.0;  ///< seconds held once reached
};

/// What the teach-in screen shows: the key handler's session as of its last change.
struct TeachScreen {
  std::vector<TeachKeyframe> keyframes;
  std::size_t cursor = 0;  ///< the selected keyframe
  std::string saved_as;    ///< the name it was last saved under ("" before)
};

/// Which lines the full-screen log shows. Warnings shows faults too (everything that went
/// wrong); Faults only faults; Actions the operator's and the script's commands; Marks marks.
enum class LogFilter : std::uint8_t { All, Faults, Warnings, Actions, Marks };

/// Whether the full-screen log shows a line of `kind` under `filter`.
bool log_filter_accepts(LogFilter filter, EventKind kind);
/// "all", "faults", "warnings+faults", "actions", "marks".
const char* log_filter_name(LogFilter filter);

/// What the operator's cursor keys move: the UI thread owns it.
struct UiState {
  std::size_t param_cursor = 0;
  std::size_t table_scroll = 0;  ///< first module row shown
  std::size_t picker_cursor = 0;
  std::size_t servo_cursor = 0;  ///< module index of the selected servo (the table's cursor)
  Overlay overlay = Overlay::None;
  /// ui.world: the shape pane shows the world view (the dry run's body on the ground, its trail)
  /// instead of the body's shape.
  bool world_view = false;
  /// ui.plot and its settings: the strip charts in the shape's pane.
  PlotSettings plot;
  /// A replay's position and its time bar (inactive in a live console).
  ReplayBar replay;
  bool color = true;
  // The full-screen log.
  std::size_t log_scroll = 0;  ///< lines up from the newest (0 = follow the newest)
  LogFilter log_filter = LogFilter::All;
  std::size_t help_scroll = 0;  ///< lines down from the top of the help (clamped by the view)
  /// The start-up findings (warnings and faults before the first tick) stay pinned above the
  /// log pane until the operator acknowledges them.
  bool findings_acknowledged = false;
  // The status line's text entry (a typed mark, a teach-in time or name): shown while
  // prompt_active.
  bool prompt_active = false;
  PromptFor prompt_for = PromptFor::Mark;
  std::string prompt_label;  ///< "mark: "
  std::string prompt_text;   ///< what has been typed so far
  /// A question or notice in the status line, e.g. "gait running: press A again within 1 s to
  /// disarm"; empty for none.
  std::string notice;
  /// Seconds since the control loop last finished a tick (the UI measures it): above
  /// kStalledAfterS the screen says the loop has stalled, whatever the last snapshot says.
  double loop_silent_s = 0.0;
  /// Teach-in (Overlay::Teach): the keyframes taught so far, kept while the overlay is closed.
  TeachScreen teach;
  /// The gamepads as the gamepad thread last published them (the UI copies the newest each
  /// frame): the status bar names the input that leads, the input tester shows every pad.
  GamepadStatus gamepad;
};

/// A control loop silent this long is shown as stalled (shared/reference/safety.md: 250 ms).
inline constexpr double kStalledAfterS = 0.25;

/// The smallest terminal the console draws in; below it a clear message instead.
inline constexpr int kMinWidth = 80;
inline constexpr int kMinHeight = 24;

/// The whole screen, a pure function of its inputs: status bar, lamps, gait panel, body-shape
/// view, servo table with sparklines, log pane and footer, with an overlay on top. Uses the space
/// of larger terminals; below kMinWidth x kMinHeight it says the terminal is too small.
TextCanvas render_console(const ConsoleInfo& info, const LoopSnapshot& snapshot,
                          const ServoHistory& history, const LogBook& log, const UiState& ui,
                          int width, int height);

// The pieces, for tests and for layouts that place them differently. Each draws into the given
// rectangle of `canvas` and nothing outside it.
/// Two lines. With `gamepad`, the second also says which input leads (the keyboard or a pad),
/// the pad's deadman and layer, its battery, and the gamepad warning first, prominently.
void draw_status_bar(TextCanvas& canvas, int x, int y, int w, const ConsoleInfo& info,
                     const LoopSnapshot& snapshot, const GamepadStatus& gamepad = GamepadStatus{});
void draw_gait_panel(TextCanvas& canvas, int x, int y, int w, int h, const ConsoleInfo& info,
                     const LoopSnapshot& snapshot, const UiState& ui);
void draw_servo_table(TextCanvas& canvas, int x, int y, int w, int h, const ConsoleInfo& info,
                      const LoopSnapshot& snapshot, const ServoHistory& history, const UiState& ui);
/// The body's shape from above and from the side. With a valid snapshot.world (the dry run) the
/// measured body is the model's, turned into its heading frame: level on the ground whatever it
/// rolls, the ground line under the side view, the modules in contact marked on it.
void draw_shape_view(TextCanvas& canvas, int x, int y, int w, int h, const ConsoleInfo& info,
                     const LoopSnapshot& snapshot);
/// The world view (ui.world): the dry run's body on the ground from above, centred on its centre
/// of mass, with its trail (history.trail()), a grid with its spacing written as a scale, the +x
/// and +y axes, and the position, heading and speed. Without a valid world, a short note.
void draw_world_view(TextCanvas& canvas, int x, int y, int w, int h, const ConsoleInfo& info,
                     const LoopSnapshot& snapshot, const ServoHistory& history);
/// The strip charts (ui.plot): the last ui.plot.span_s seconds of ui.plot.signals from
/// history.plot_samples() (the servo under ui.servo_cursor, or the parameter under
/// ui.param_cursor, or the loop's lateness), in braille dots (ASCII marks with info.ascii); the
/// scale with its unit at the top, middle and bottom rows, the time axis in the bottom border, a
/// legend and each line's letter at its newest value when several share the pane. Autoscaled or
/// the signal's fixed range (ui.plot.autoscale). Gaps (stale readings) are not drawn.
void draw_plot_view(TextCanvas& canvas, int x, int y, int w, int h, const ConsoleInfo& info,
                    const LoopSnapshot& snapshot, const ServoHistory& history, const UiState& ui);
void draw_log(TextCanvas& canvas, int x, int y, int w, int h, const LogBook& log);
/// A replay's time bar (ui.replay), one row: playing or paused, the speed, the time and the total,
/// the tick, and a bar with the position and the recording's events (faults `!`, marks `|`).
void draw_replay_bar(TextCanvas& canvas, int x, int y, int w, const ConsoleInfo& info,
                     const UiState& ui);
/// The full-screen log (Overlay::Log): ui.log_scroll lines up from the newest under
/// ui.log_filter, where it is ("lines 120-160 of 912"), and the keys that move it.
void draw_log_view(TextCanvas& canvas, int x, int y, int w, int h, const ConsoleInfo& info,
                   const LogBook& log, const UiState& ui);
/// The detail view of the servo under ui.servo_cursor (Overlay::ServoDetail).
void draw_servo_detail(TextCanvas& canvas, int x, int y, int w, int h, const ConsoleInfo& info,
                       const LoopSnapshot& snapshot, const ServoHistory& history,
                       const LogBook& log, const UiState& ui);
/// The keymap help, scrolled ui.help_scroll lines down when it does not fit.
void draw_help(TextCanvas& canvas, int x, int y, int w, int h, const ConsoleInfo& info,
               const UiState& ui);
void draw_gait_picker(TextCanvas& canvas, int x, int y, int w, int h, const ConsoleInfo& info,
                      const LoopSnapshot& snapshot, const UiState& ui);
/// The input tester (Overlay::InputTester) for ui.gamepad: each connected pad's name, id, GUID,
/// mapping and power; its axes as bars with the deadzone drawn, its buttons lit while pressed, and
/// what each does in the layer in effect (from info.gamepad), the deadman and the modifier marked
/// with their state. Fits 80 x 24 by listing unbound buttons compactly and showing one pad (the
/// one touched) in full when several do not fit; larger terminals show more side by side.
void draw_input_tester(TextCanvas& canvas, int x, int y, int w, int h, const ConsoleInfo& info,
                       const UiState& ui);

/// The teach-in screen (Overlay::Teach): what the robot does now and what capture would take,
/// the keyframes with their times and angles, and the keys.
void draw_teach(TextCanvas& canvas, int x, int y, int w, int h, const ConsoleInfo& info,
                const LoopSnapshot& snapshot, const UiState& ui);

/// The pose teach-in captures now, one joint angle per module: where a servo holds with torque,
/// the commanded pose (after jogging, exactly what was asked); where it is limp, what it reads
/// (shaped by hand). Each clamped to its joint's limits (`note` names the ones clamped). Nothing,
/// with `why`, while the robot moves or when a limp servo's reading is missing, stale or not
/// plausible.
std::optional<std::vector<double>> present_pose(const RobotModel& robot,
                                                const LoopSnapshot& snapshot, std::string& why,
                                                std::string* note = nullptr);

// For the console's keys: how far each scrolling view can go at a terminal size, so a scroll
// past the end is clamped where it is made (the views clamp too).

/// Lines (wrapped) the full-screen log holds under `filter` on a `screen_width`-wide terminal.
std::size_t log_view_lines(const LogBook& log, LogFilter filter, int screen_width);
/// Lines of text the full-screen log shows at once on a `screen_height`-high terminal (a page).
std::size_t log_view_page(int screen_height);
/// The largest useful UiState::log_scroll (the oldest line at the top of the page).
std::size_t log_view_max_scroll(const LogBook& log, LogFilter filter, int screen_width,
                                int screen_height);
/// The largest useful UiState::help_scroll (0 when the whole help fits).
std::size_t help_max_scroll(const ConsoleInfo& info, int screen_width, int screen_height);

/// The start-up findings: warnings and faults logged before the first tick (tick 0), which stay
/// pinned above the log pane until UiState::findings_acknowledged.
std::vector<std::size_t> startup_findings(const LogBook& log);

}  // namespace snake
