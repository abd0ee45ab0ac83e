// The replay's moves: play at a speed, pause at the end, step, seek, jump to events, typed times;
// and the snapshot a row gives the console.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "snake/replay/recording.hpp"
#include "snake/replay/replay_player.hpp"

using namespace snake;

namespace {

/// `rows` rows 0.01 s apart, 2 modules, events at rows 30 (info), 50 (mark) and 80 (fault).
Recording make_recording(std::size_t rows = 101) {
  Recording rec;
  rec.path = "test.csv";
  rec.modules = 2;
  rec.source_names = {"crawl"};
  rec.source_kinds = {"gait"};
  rec.param_columns = {"lateral.amplitude_deg"};
  rec.source_params = {{0}};
  for (std::size_t i = 0; i < rows; ++i) {
    TickRecord r;
    r.resize(2, 1);
    r.param_count = 1;
    r.t_s = 1.0 + 0.01 * static_cast<double>(i);
    r.tick = 100 + i;
    r.state = i < 80 ? MotionState::Running : MotionState::Fault;
    r.params[0] = 20.0 + static_cast<double>(i);
    r.late_s = 0.002;
    for (std::size_t m = 0; m < 2; ++m) {
      r.desired_deg[m] = std::sin(static_cast<double>(i) * 0.1) * 30.0;
      r.goal_deg[m] = r.desired_deg[m];
      r.present_deg[m] = r.goal_deg[m] - 1.0;
      r.current_ma[m] = 150.0;
      r.temperature_c[m] = 35.0;
      r.voltage_v[m] = 12.0;
    }
    r.error_bits[1] = i >= 80 ? 0x04 : 0;
    r.stale[0] = i == 40 ? 1 : 0;
    r.clamp_bits[0] = i == 60 ? 1 : 0;
    rec.rows.push_back(r);
  }
  auto event = [&](std::size_t row, EventKind kind, const char* text) {
    if (row >= rec.rows.size()) return;  // a shorter recording has fewer events
    rec.events.push_back({rec.rows[row].t_s, rec.rows[row].tick, row, kind, text});
  };
  event(30, EventKind::Info, "thirty");
  event(50, EventKind::Mark, "fifty");
  event(80, EventKind::Fault, "module 1 overheating");
  return rec;
}

}  // namespace

TEST_CASE("A replay plays at its speed and pauses at the end", "[replay]") {
  const Recording rec = make_recording();
  ReplayPlayer player(rec);
  CHECK_FALSE(player.playing());
  CHECK(player.row() == 0);
  CHECK(player.t_s() == Approx(1.0));
  player.advance(0.5);  // paused: nothing moves
  CHECK(player.row() == 0);

  player.play();
  player.advance(0.105);
  CHECK(player.row() == 10);
  player.faster();  // 2x
  CHECK(player.speed() == 2.0);
  player.advance(0.1);  // 0.2 s of recording
  CHECK(player.row() == 30);
  CHECK(player.jumps() == 0);  // playing forward is no jump
  player.advance(std::numeric_limits<double>::quiet_NaN());
  player.advance(-1.0);
  CHECK(player.row() == 30);
  player.advance(10.0);
  CHECK(player.row() == 100);
  CHECK_FALSE(player.playing());
  CHECK(player.t_s() == Approx(2.0));
  // Play at the end starts over.
  player.play();
  CHECK(player.row() == 0);
  CHECK(player.playing());
}

TEST_CASE("A replay's speed runs from 0.1x to 10x", "[replay]") {
  const Recording rec = make_recording();
  ReplayPlayer player(rec);
  for (int i = 0; i < 10; ++i) player.slower();
  CHECK(player.speed() == Approx(ReplayPlayer::kMinSpeed));
  player.faster();
  CHECK(player.speed() == Approx(0.25));
  for (int i = 0; i < 10; ++i) player.faster();
  CHECK(player.speed() == Approx(ReplayPlayer::kMaxSpeed));
  CHECK(player.set_speed(0.01));
  CHECK(player.speed() == Approx(0.1));
  CHECK_FALSE(player.set_speed(std::numeric_limits<double>::infinity()));
  CHECK(player.speed() == Approx(0.1));
}

TEST_CASE("A replay steps a tick at a time and seeks by time", "[replay]") {
  const Recording rec = make_recording();
  ReplayPlayer player(rec);
  player.play();
  player.step(+1);
  CHECK_FALSE(player.playing());  // a step pauses
  CHECK(player.row() == 1);
  player.step(-5);
  CHECK(player.row() == 0);
  CHECK(player.jumps() == 2);
  CHECK(player.seek(1.555));
  CHECK(player.row() == 55);
  CHECK(player.t_s() == Approx(1.55));
  CHECK(player.seek(-100.0));
  CHECK(player.row() == 0);
  CHECK(player.seek(100.0));
  CHECK(player.row() == 100);
  CHECK_FALSE(player.seek(std::numeric_limits<double>::quiet_NaN()));
  CHECK(player.row() == 100);
  player.step(+3);
  CHECK(player.row() == 100);
}

TEST_CASE("A replay jumps to the next and previous event", "[replay]") {
  const Recording rec = make_recording();
  ReplayPlayer player(rec);
  CHECK(player.next_event());
  CHECK(player.row() == 30);
  CHECK(player.next_event());
  CHECK(player.row() == 50);
  CHECK(player.next_event());
  CHECK(player.row() == 80);
  CHECK_FALSE(player.next_event());
  CHECK(player.row() == 80);
  CHECK(player.prev_event());
  CHECK(player.row() == 50);
  player.seek(1.45);
  CHECK(player.prev_event());
  CHECK(player.row() == 30);
  CHECK_FALSE(player.prev_event());
}

TEST_CASE("Typed seek times: seconds, m:ss and offsets", "[replay]") {
  CHECK(parse_seek_time("12.5", 0.0) == Approx(12.5));
  CHECK(parse_seek_time(" 1:05.5 ", 0.0) == Approx(65.5));
  CHECK(parse_seek_time("+5", 10.0) == Approx(15.0));
  CHECK(parse_seek_time("-2.5", 10.0) == Approx(7.5));
  CHECK_FALSE(parse_seek_time("", 0.0));
  CHECK_FALSE(parse_seek_time("abc", 0.0));
  CHECK_FALSE(parse_seek_time("1:75", 0.0));
  CHECK_FALSE(parse_seek_time("1.5:10", 0.0));
  CHECK_FALSE(parse_seek_time("nan", 0.0));
  CHECK_FALSE(parse_seek_time("inf", 0.0));
  CHECK_FALSE(parse_seek_time("+1e400", 0.0));
}

TEST_CASE("A row's snapshot has what the recording kept", "[replay]") {
  const Recording rec = make_recording();
  LoopSnapshot s;
  replay_snapshot(rec, 40, s);
  CHECK(s.t_s == Approx(1.4));
  CHECK(s.tick == 140);
  CHECK(s.state == MotionState::Running);
  CHECK(std::string(s.source_kind.data()) == "gait");
  REQUIRE(s.param_count == 1);
  CHECK(s.param_value[0] == Approx(60.0));
  CHECK(s.param_target[0] == Approx(60.0));
  REQUIRE(s.feedback.size() == 2);
  CHECK(s.feedback[0].stale);
  CHECK_FALSE(s.feedback[1].stale);
  CHECK_FALSE(s.feedback_ok);
  CHECK(s.feedback[1].position_deg == Approx(rec.rows[40].present_deg[1]));
  CHECK(s.feedback[1].current_ma == Approx(150.0));
  CHECK(s.torque_on);
  CHECK(s.measured_rate_hz == Approx(100.0));
  CHECK(s.late_s == Approx(0.002));
  CHECK_FALSE(s.world.valid);  // the recording has no world
  // The events up to this row: only the first.
  CHECK(s.event_count == 1);
  CHECK(std::string(s.events[0].text_view()) == "thirty");

  replay_snapshot(rec, 60, s);
  CHECK(s.clamp_count == 1);
  CHECK(s.feedback_ok);
  CHECK(s.event_count == 2);

  replay_snapshot(rec, 90, s);
  CHECK(s.state == MotionState::Fault);
  CHECK_FALSE(s.torque_on);
  CHECK(s.fault_module == 1);
  CHECK(std::string(s.reason.data()) == "module 1 overheating");
  CHECK(s.event_count == 3);
  CHECK(s.events[2].kind == EventKind::Fault);
  // Past the end: the last row.
  replay_snapshot(rec, 1000, s);
  CHECK(s.tick == 200);
}

TEST_CASE("A snapshot of a dry run's recording has its world", "[replay]") {
  Recording rec = make_recording(3);
  rec.world = true;
  rec.travelled_m = {0.0, 0.01, 0.03};
  for (std::size_t i = 0; i < 3; ++i) {
    rec.rows[i].x_m = 0.01 * static_cast<double>(i);
    rec.rows[i].y_m = 0.5;
    rec.rows[i].heading_deg = 12.0;
    rec.rows[i].contact = {1, 0};
  }
  LoopSnapshot s;
  replay_snapshot(rec, 2, s);
  CHECK(s.world.valid);
  CHECK(s.world.x_m == Approx(0.02));
  CHECK(s.world.heading_deg == Approx(12.0));
  CHECK(s.world.contact == std::vector<std::uint8_t>{1, 0});
  CHECK(s.world.distance_m == Approx(0.03));
  CHECK(s.world.speed_m_s == Approx(0.03 / 0.02));
  CHECK(s.world.body.empty());  // not recorded: the views draw the measured shape
}
