// The replay console without a terminal: a recorded dry run replayed shows the same views at the
// same ticks as the live console did; the replay keys move it, motion keys are refused, the stop
// key pauses; the sources come from the recording.
#include <catch2/catch.hpp>

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "../control/loop_rig.hpp"
#include "../temp_dir.hpp"
#include "../view/view_fixtures.hpp"
#include "key_fixtures.hpp"
#include "snake/control/recorder.hpp"
#include "snake/tui/key_handler.hpp"
#include "snake/tui/replay_session.hpp"

using namespace snake;
using namespace snake::test;
using snake::testing::check_golden;

namespace {

constexpr int kW = 100;

/// What a recording replays: the pieces of the screen drawn from what the loop published (the
/// gait panel, the servo table with its sparklines, the log pane), at one size.
std::string recorded_views(const ConsoleInfo& info, const LoopSnapshot& s,
                           const ServoHistory& history, const LogBook& log) {
  UiState ui;
  TextCanvas c(kW, 30);
  draw_gait_panel(c, 0, 0, kW, 8, info, s, ui);
  draw_servo_table(c, 0, 8, kW, 10, info, s, history, ui);
  draw_log(c, 0, 18, kW, 12, log);
  return c.to_text();
}

/// The replay's log without the lines it starts with (what is replayed): the run's own lines.
LogBook run_lines(const LogBook& log) {
  LogBook out;
  for (std::size_t i = 0; i < log.size(); ++i) {
    const LogEntry& e = log.at(i);
    if (i == 0 && e.text.starts_with("replaying ")) continue;
    ControlEvent c;
    c.t_s = e.t_s;
    c.tick = e.tick;
    c.kind = e.kind;
    c.set_text(e.text);
    out.add(c);
  }
  return out;
}

ConsoleInfo console_for(const RobotModel& robot, const ControlLoop& loop) {
  ConsoleInfo info;
  info.robot = &robot;
  for (std::size_t g = 0; g < loop.gaits().size(); ++g) {
    info.sources.push_back(gait_source(loop.gaits()[g], loop.param_paths(g)));
  }
  return info;
}

/// A dry run driven by a script of ticks, recorded, with the live views captured at `at`.
struct RecordedRun {
  TempDir dir{"snake-replay"};
  LoopRig rig{small_robot(8), {sine_gait("sidewinding", 25.0), sine_gait("rolling", 15.0)}};
  std::unique_ptr<Recorder> recorder;
  std::map<std::uint64_t, std::string> live;  ///< tick -> the views then
  std::string path = dir.file("run.csv");

  explicit RecordedRun(const std::vector<std::uint64_t>& at) {
    rig.loop.enable_event_queue();
    RecorderConfig rc;
    rc.path = path;
    rc.modules = 8;
    rc.start_writer = false;
    rc.world = rig.bus.world() != nullptr;
    for (std::size_t g = 0; g < rig.loop.gaits().size(); ++g) {
      rc.gait_names.push_back(rig.loop.gaits()[g].name);
      rc.source_kinds.push_back("gait");
      rc.param_names.push_back(rig.loop.param_paths(g));
    }
    std::string error;
    recorder = Recorder::open(rc, error);
    REQUIRE(recorder != nullptr);
    rig.loop.set_recorder(recorder.get());

    const ConsoleInfo info = console_for(rig.model, rig.loop);
    ServoHistory history(8);
    LogBook log;
    double last_sample = -1.0e300;
    for (std::uint64_t n = 1; n <= 300; ++n) {
      if (n == 2) rig.send(command(ActionId::MotionArm));
      if (n == 5) rig.send(command(ActionId::MotionStart));
      if (n == 100) rig.send(command(ActionId::GaitSet, "lateral.amplitude_deg", 30.0));
      if (n == 150) rig.send(command(ActionId::RecordMark, "half way"));
      if (n == 250) rig.loop.request_estop();
      rig.tick();
      const LoopSnapshot& s = rig.loop.last_snapshot();
      // As the console samples its history: at most every ReplaySession::kHistorySpacingS.
      if (s.t_s - last_sample >= ReplaySession::kHistorySpacingS) {
        last_sample = s.t_s;
        history.add(s);
      }
      while (const std::optional<ControlEvent> e = rig.loop.pop_event()) log.add(*e);
      if (std::find(at.begin(), at.end(), s.tick) != at.end()) {
        // The recording keeps values, not ramp targets: compare where no edit is under way.
        for (std::size_t p = 0; p < s.param_count; ++p) {
          REQUIRE(s.param_value[p] == Approx(s.param_target[p]));
        }
        live[s.tick] = recorded_views(info, s, history, log);
      }
    }
    recorder->close();
  }
};

}  // namespace

TEST_CASE("A replayed dry run shows the same views at the same ticks", "[tui][replay]") {
  const std::vector<std::uint64_t> ticks = {60, 200, 280};
  RecordedRun run(ticks);
  std::string error;
  const std::optional<Recording> rec = read_recording(run.path, error);
  REQUIRE(rec.has_value());
  const ConsoleInfo info = console_for(run.rig.model, run.rig.loop);
  ReplaySession session(*rec);
  ServoHistory history(8);
  LogBook log;
  for (const std::uint64_t tick : ticks) {
    const auto row =
        static_cast<std::size_t>(std::find_if(rec->rows.begin(), rec->rows.end(),
                                              [&](const TickRecord& r) { return r.tick == tick; }) -
                                 rec->rows.begin());
    REQUIRE(row < rec->rows.size());
    Command seek;
    seek.action = ActionId::ReplaySeek;
    seek.value = rec->rows[row].t_s;
    session.command(seek);
    REQUIRE(session.update(0.0, history, log));
    REQUIRE(session.snapshot().tick == tick);
    INFO("tick " << tick);
    CHECK(log.at(0).text.starts_with("replaying run.csv: 300 ticks"));
    CHECK(recorded_views(info, session.snapshot(), history, run_lines(log)) == run.live.at(tick));
  }
  // And played through from a step before, the same again.
  Command back;
  back.action = ActionId::ReplayPrevEvent;
  session.command(back);
  session.update(0.0, history, log);
  Command play;
  play.action = ActionId::ReplayPlayPause;
  session.command(play);
  while (session.snapshot().tick < 280 && session.player().playing()) {
    session.update(0.01, history, log);
  }
  REQUIRE(session.snapshot().tick == 280);
  CHECK(recorded_views(info, session.snapshot(), history, run_lines(log)) == run.live.at(280));
}

TEST_CASE("The replay screen at 80x24 and 120x40", "[tui][replay]") {
  RecordedRun run({});
  // Without its sidecar: the start time in the log's first line would change the screen.
  std::filesystem::remove(run.path + ".json");
  std::string error;
  const std::optional<Recording> rec = read_recording(run.path, error);
  REQUIRE(rec.has_value());
  ConsoleInfo info = console_for(run.rig.model, run.rig.loop);
  info.replay_file = "run.csv";
  info.dry_run = rec->world;
  info.footer = " ? help  z play/pause  ,/. step";
  ReplaySession session(*rec);
  ServoHistory history(8);
  LogBook log;
  Command c;
  c.action = ActionId::ReplayNextEvent;
  session.command(c);
  session.command(c);
  session.command(c);
  session.update(0.0, history, log);
  UiState ui;
  session.describe(ui.replay);
  check_golden("replay_80x24",
               render_console(info, session.snapshot(), history, log, ui, 80, 24).to_text());
  check_golden("replay_120x40",
               render_console(info, session.snapshot(), history, log, ui, 120, 40).to_text());
  // The status bar says REPLAY where the live console names its bus.
  const std::string screen =
      render_console(info, session.snapshot(), history, log, ui, 80, 24).to_text();
  CHECK(screen.find("REPLAY") != std::string::npos);
  CHECK(screen.find("DRY RUN") == std::string::npos);
}

namespace {

/// A replay console without a terminal: the key handler wired to a session, as the replay
/// console wires them.
struct ReplayKeys {
  Recording recording;
  ReplaySession session;
  ConsoleInfo info;
  Keymap keymap;
  UiState ui;
  LogBook log;
  ServoHistory history{2};
  KeyHandler keys;
  double now = 100.0;

  static Recording two_rows() {
    std::string error;
    const std::string text =
        "t_s,tick,state,gait,goal_deg_0,desired_deg_0,present_deg_0,current_ma_0,"
        "temperature_c_0,error_0,stale_0,clamp_0,events\n"
        "0.00,0,running,crawl,1,1,1,1,30,0,0,0,\n"
        "0.01,1,running,crawl,2,2,2,1,30,0,0,0,\"mark: here\"\n"
        "0.02,2,running,crawl,3,3,3,1,30,0,0,0,\n"
        "7.00,700,fault,crawl,3,3,3,1,30,4,0,0,\"fault: hot\"\n";
    std::optional<Recording> r = parse_recording(text, "r.csv", error);
    REQUIRE(r.has_value());
    return std::move(*r);
  }

  ReplayKeys()
      : recording(two_rows()),
        session(recording),
        keys(
            KeyOutput{[this](const Command& c) { session.command(c); }, [this] { session.stop(); }},
            info, keymap, ui, log) {
    info.replay_file = "r.csv";
    keymap.bindings = {bind("space", "motion.estop"),    bind("a", "motion.arm"),
                       bind("s", "motion.start"),        bind("m", "ui.mark"),
                       bind("z", "replay.play_pause"),   bind(",", "replay.step_back"),
                       bind(".", "replay.step_forward"), bind("e", "replay.next_event"),
                       bind("E", "replay.prev_event"),   bind("/", "replay.seek"),
                       bind(")", "replay.faster"),       bind("q", "app.quit")};
    session.update(0.0, history, log);
    session.describe(ui.replay);
  }
  void press(const std::string& chord) {
    KeyEvent e;
    e.chord = chord;
    keys.handle(e, session.snapshot(), now);
    session.update(0.0, history, log);
    session.describe(ui.replay);
  }
  void type(const std::string& text) {
    for (const char c : text) press(std::string(1, c));
  }
};

}  // namespace

TEST_CASE("In a replay the replay keys move it and motion keys are refused", "[tui][replay]") {
  ReplayKeys r;
  r.press(".");
  CHECK(r.session.snapshot().tick == 1);
  r.press(".");
  r.press(",");
  CHECK(r.session.snapshot().tick == 1);
  r.press("e");  // the fault at 7 s
  CHECK(r.session.snapshot().tick == 700);
  CHECK(r.session.snapshot().state == MotionState::Fault);
  r.press("E");  // back to the mark
  CHECK(r.session.snapshot().tick == 1);
  // The log holds what happened up to here, rebuilt after each jump.
  REQUIRE(r.log.size() == 4);  // what is replayed, how it was read (2 notes), then the mark
  CHECK(r.log.at(0).text == "replaying r.csv: 4 ticks; nothing is sent to any servo");
  CHECK(r.log.at(1).text.starts_with("read: "));
  CHECK(r.log.at(3).text == "here");

  r.press("a");
  CHECK(r.ui.notice == "REPLAY: nothing is sent to servos (motion.arm ignored)");
  r.press("s");
  CHECK(r.ui.notice == "REPLAY: nothing is sent to servos (motion.start ignored)");
  r.press("m");
  CHECK_FALSE(r.ui.prompt_active);
  CHECK(r.ui.notice == "REPLAY: ui.mark needs a live console");

  r.press("z");
  CHECK(r.session.player().playing());
  r.press("space");  // the stop key pauses
  CHECK_FALSE(r.session.player().playing());
  r.press(")");
  CHECK(r.session.player().speed() == 2.0);

  // Typed seek: seconds, then an offset back.
  r.press("/");
  REQUIRE(r.ui.prompt_active);
  CHECK(r.ui.prompt_for == PromptFor::Seek);
  r.type("6.5");
  r.press("enter");
  CHECK(r.session.snapshot().tick == 2);  // the last row at or before 6.5 s
  r.press("/");
  r.type("abc");
  r.press("enter");
  CHECK(r.ui.notice == "not a time: 'abc' (seconds, m:ss, +s or -s)");
  CHECK(r.session.snapshot().tick == 2);

  // Quit leaves at once: a replay has no robot to guard, whatever the recorded state.
  r.press("e");
  REQUIRE(r.session.snapshot().state == MotionState::Fault);
  r.press("q");
  CHECK(r.session.quit_requested());
}

TEST_CASE("Outside a replay the replay keys say where they work", "[tui][replay]") {
  ConsoleInfo info;
  Keymap keymap;
  keymap.bindings = {bind("z", "replay.play_pause"), bind("/", "replay.seek")};
  UiState ui;
  LogBook log;
  std::vector<Command> sent;
  KeyHandler keys(KeyOutput{[&](const Command& c) { sent.push_back(c); }, [] {}}, info, keymap, ui,
                  log);
  KeyEvent e;
  e.chord = "z";
  keys.handle(e, LoopSnapshot{}, 1.0);
  CHECK(sent.empty());
  CHECK(ui.notice == "replay.play_pause: only in a replay (snake-console --replay FILE.csv)");
  e.chord = "/";
  keys.handle(e, LoopSnapshot{}, 1.0);
  CHECK_FALSE(ui.prompt_active);
}

TEST_CASE("A replay's sources come from the recording, described by the gait folder",
          "[tui][replay]") {
  std::string error;
  const std::optional<Recording> rec = parse_recording(
      "t_s,tick,state,gait,source_kind,lateral.amplitude_deg,height_deg,goal_deg_0,"
      "desired_deg_0,present_deg_0,current_ma_0,temperature_c_0,error_0,stale_0,clamp_0,events\n"
      "0,0,running,sidewinding,gait,30,,1,1,1,1,30,0,0,0,\n"
      "0.01,1,running,stairs,sequence,,5,1,1,1,1,30,0,0,0,\n"
      "0.02,2,running,lost,gait,,,1,1,1,1,30,0,0,0,\n",
      "s.csv", error);
  REQUIRE(rec.has_value());
  GaitSpec gait = sine_gait("sidewinding", 25.0);
  SequenceSpec stairs;
  stairs.name = "stairs";
  stairs.description = "climb";
  stairs.params.push_back({"height_deg", 10.0, ParamRange{0.0, 20.0, 1.0}});
  const std::vector<SourceInfo> sources = replay_sources(*rec, {gait}, {stairs});
  REQUIRE(sources.size() == 3);
  CHECK(sources[0].name == "sidewinding");
  CHECK(sources[0].kind == "gait");
  CHECK(sources[0].param_paths == std::vector<std::string>{"lateral.amplitude_deg"});
  CHECK(sources[0].param_ranges[0].max > 0.0);
  CHECK(sources[1].kind == "sequence");
  CHECK(sources[1].description == "climb");
  CHECK(sources[1].param_paths == std::vector<std::string>{"height_deg"});
  CHECK(sources[1].param_ranges[0].max == 20.0);
  CHECK(sources[2].name == "lost");
  CHECK(sources[2].description == "(not in the gait folder: as recorded)");
  CHECK(sources[2].param_paths.empty());
}
