// The recording reader: what the recorder writes comes back the same (every column, NaN as
// NaN, events split), older layouts load, and every malformed field is named file:line:col.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <string>

#include "../temp_dir.hpp"
#include "snake/control/recorder.hpp"
#include "snake/replay/recording.hpp"

using snake::test::TempDir;
using namespace snake;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A recording of `ticks` ticks of 3 modules written by the real recorder: a gait with two
/// parameters, then a sequence with one; a fault event at tick 7 and a mark with a comma.
std::string record_run(const TempDir& dir, std::size_t ticks, bool world) {
  RecorderConfig config;
  config.path = dir.file("run.csv");
  config.modules = 3;
  config.gait_names = {"lateral_undulation", "stairs"};
  config.source_kinds = {"gait", "sequence"};
  config.param_names = {{"lateral.amplitude_deg", "lateral.phase_deg"}, {"height_deg"}};
  config.world = world;
  config.start_writer = false;
  config.metadata.robot_name = "snake3";
  config.metadata.version = "9.9.9";
  std::string error;
  auto recorder = Recorder::open(config, error);
  REQUIRE(recorder != nullptr);
  TickRecord r;
  r.resize(3, config.max_params());
  for (std::size_t i = 0; i < ticks; ++i) {
    r.t_s = 0.01 * static_cast<double>(i);
    r.tick = i;
    r.state = i < 2 ? MotionState::Armed : (i < 7 ? MotionState::Running : MotionState::Fault);
    r.gait = i < 5 ? 0 : 1;
    r.param_count = i < 5 ? 2 : 1;
    r.params[0] = 30.0 + static_cast<double>(i);
    r.params[1] = -12.5;
    r.phase_deg = 36.0 * static_cast<double>(i % 10);
    r.late_s = 0.0005;
    for (std::size_t m = 0; m < 3; ++m) {
      r.desired_deg[m] = 10.0 * static_cast<double>(m) + static_cast<double>(i);
      r.goal_deg[m] = r.desired_deg[m] - 0.5;
      r.present_deg[m] = r.goal_deg[m] - 1.25;
      r.current_ma[m] = 100.0 * static_cast<double>(m + 1);
      r.voltage_v[m] = 12.1;
      r.temperature_c[m] = 40.0 + static_cast<double>(m);
      r.error_bits[m] = i >= 7 && m == 1 ? 0x20 : 0;
      r.stale[m] = i == 3 && m == 2 ? 1 : 0;
      r.clamp_bits[m] = i == 4 ? 1 : 0;
    }
    r.current_ma[0] = i == 6 ? kNaN : r.current_ma[0];
    r.x_m = 0.001 * static_cast<double>(i);
    r.y_m = 0.0;
    r.heading_deg = 5.0;
    r.contact = {1, 0, 1};
    if (i == 7) {
      ControlEvent e;
      e.t_s = r.t_s;
      e.tick = i;
      e.kind = EventKind::Fault;
      e.set_text("module 1: overheating | shut down");
      recorder->record_event(e);
      e.kind = EventKind::Mark;
      e.set_text("hot, \"really\"");
      recorder->record_event(e);
    }
    REQUIRE(recorder->record(r));
  }
  recorder->close();
  return config.path;
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string error_of(const std::string& text) {
  std::string error;
  const std::optional<Recording> rec = parse_recording(text, "bad.csv", error);
  CHECK_FALSE(rec.has_value());
  return error;
}

}  // namespace

TEST_CASE("A recording reads back as the recorder wrote it", "[replay]") {
  TempDir dir;
  const std::string path = record_run(dir, 10, true);
  std::string error;
  const std::optional<Recording> rec = read_recording(path, error);
  REQUIRE(rec.has_value());
  CHECK(error.empty());
  CHECK(rec->notes.empty());
  CHECK(rec->modules == 3);
  CHECK(rec->world);
  REQUIRE(rec->rows.size() == 10);
  CHECK(rec->source_names == std::vector<std::string>{"lateral_undulation", "stairs"});
  CHECK(rec->source_kinds == std::vector<std::string>{"gait", "sequence"});
  CHECK(rec->param_columns ==
        std::vector<std::string>{"lateral.amplitude_deg", "lateral.phase_deg", "height_deg"});
  REQUIRE(rec->source_params.size() == 2);
  CHECK(rec->source_params[0] == std::vector<std::size_t>{0, 1});
  CHECK(rec->source_params[1] == std::vector<std::size_t>{2});
  const TickRecord& r4 = rec->rows[4];
  CHECK(r4.t_s == Approx(0.04));
  CHECK(r4.tick == 4);
  CHECK(r4.state == MotionState::Running);
  CHECK(r4.gait == 0);
  CHECK(r4.params[0] == Approx(34.0));
  CHECK(r4.params[1] == Approx(-12.5));
  CHECK(std::isnan(r4.params[2]));
  CHECK(r4.phase_deg == Approx(144.0));
  CHECK(r4.late_s == Approx(0.0005));
  CHECK(r4.desired_deg[2] == Approx(24.0));
  CHECK(r4.goal_deg[2] == Approx(23.5));
  CHECK(r4.present_deg[2] == Approx(22.25));
  CHECK(r4.current_ma[1] == Approx(200.0));
  CHECK(r4.voltage_v[0] == Approx(12.1));
  CHECK(r4.temperature_c[2] == Approx(42.0));
  CHECK(r4.clamp_bits[1] == 1);
  CHECK(rec->rows[3].stale[2] == 1);
  CHECK(std::isnan(rec->rows[6].current_ma[0]));
  CHECK(rec->rows[8].state == MotionState::Fault);
  CHECK(rec->rows[8].error_bits[1] == 0x20);
  CHECK(rec->rows[8].gait == 1);
  CHECK(rec->rows[8].params[2] == Approx(38.0));
  CHECK(r4.x_m == Approx(0.004));
  CHECK(r4.heading_deg == Approx(5.0));
  CHECK(r4.contact == std::vector<std::uint8_t>{1, 0, 1});
  REQUIRE(rec->travelled_m.size() == 10);
  CHECK(rec->travelled_m[9] == Approx(0.009));

  // Both events of tick 7, split where a kind begins, not at the " | " inside the text.
  REQUIRE(rec->events.size() == 2);
  CHECK(rec->events[0].kind == EventKind::Fault);
  CHECK(rec->events[0].text == "module 1: overheating | shut down");
  CHECK(rec->events[0].row == 7);
  CHECK(rec->events[0].tick == 7);
  CHECK(rec->events[1].kind == EventKind::Mark);
  CHECK(rec->events[1].text == "hot, \"really\"");

  // The sidecar's facts.
  CHECK(rec->robot_name == "snake3");
  CHECK(rec->version == "9.9.9");
  CHECK_FALSE(rec->started_utc.empty());
  CHECK(rec->flight_reason.empty());

  CHECK(rec->row_at(-1.0) == 0);
  CHECK(rec->row_at(0.045) == 4);
  CHECK(rec->row_at(0.05) == 5);
  CHECK(rec->row_at(99.0) == 9);
}

TEST_CASE("A recording without the world has no world", "[replay]") {
  TempDir dir;
  std::string error;
  const std::optional<Recording> rec = read_recording(record_run(dir, 3, false), error);
  REQUIRE(rec.has_value());
  CHECK_FALSE(rec->world);
  CHECK(rec->travelled_m.empty());
  CHECK(std::isnan(rec->rows[0].x_m));
}

TEST_CASE("The layout before per-path parameter columns loads, with a note", "[replay]") {
  // As the recorder wrote it before one column per parameter path: base parameter columns,
  // extra_params as name=value pairs, no voltage.
  const std::string text =
      "t_s,tick,state,gait,source_kind,gait_time_s,phase_deg,speed,direction,on_side,late_ms,"
      "overruns,lateral.amplitude_deg,lateral.phase_deg,extra_params,desired_deg_0,desired_deg_1,"
      "goal_deg_0,goal_deg_1,present_deg_0,present_deg_1,current_ma_0,current_ma_1,"
      "temperature_c_0,temperature_c_1,error_0,error_1,stale_0,stale_1,clamp_0,clamp_1,events\n"
      "0.000000,0,armed,helix,gait,0.000000,0.0000,1.0000,1,0,0.100,0,30.0000,,\"pitch_deg=4.5;"
      "twist=1.0000\",1.0000,2.0000,1.0000,2.0000,0.5000,1.5000,10.0,20.0,30.0,31.0,0,0,0,0,0,0,\n"
      "0.010000,1,running,helix,gait,0.010000,3.6000,1.0000,1,0,0.200,0,31.0000,,\"pitch_deg=4.6\","
      "1.5000,2.5000,1.5000,2.5000,0.7000,1.7000,11.0,21.0,30.0,31.0,0,0,0,0,0,0,\"mark: here\"\n";
  std::string error;
  const std::optional<Recording> rec = parse_recording(text, "old.csv", error);
  REQUIRE(rec.has_value());
  CHECK(rec->modules == 2);
  CHECK(rec->param_columns == std::vector<std::string>{"lateral.amplitude_deg", "lateral.phase_deg",
                                                       "pitch_deg", "twist"});
  CHECK(rec->rows[0].params[2] == Approx(4.5));
  CHECK(rec->rows[0].params[3] == Approx(1.0));
  CHECK(rec->rows[1].params[2] == Approx(4.6));
  CHECK(std::isnan(rec->rows[1].params[3]));
  CHECK(std::isnan(rec->rows[0].voltage_v[0]));
  CHECK(rec->source_params[0] == std::vector<std::size_t>{0, 2, 3});
  REQUIRE(rec->events.size() == 1);
  CHECK(rec->events[0].kind == EventKind::Mark);
  CHECK(rec->notes.size() == 2);
}

TEST_CASE("The first layout (no source_kind, no phase) loads as gaits", "[replay]") {
  const std::string text =
      "t_s,tick,state,gait,gait_time_s,speed,direction,on_side,late_ms,overruns,extra_params,"
      "desired_deg_0,goal_deg_0,present_deg_0,current_ma_0,temperature_c_0,error_0,stale_0,"
      "clamp_0,events\n"
      "0.5,50,estop,crawl,0.5,1,1,0,0.1,0,\"\",1,1,1,1,30,0,0,0,\n";
  std::string error;
  const std::optional<Recording> rec = parse_recording(text, "first.csv", error);
  REQUIRE(rec.has_value());
  CHECK(rec->source_kinds == std::vector<std::string>{"gait"});
  CHECK(rec->rows[0].state == MotionState::EStop);
  CHECK(std::isnan(rec->rows[0].phase_deg));
  CHECK_FALSE(rec->notes.empty());
}

TEST_CASE("A row cut short at the end of the file is left out, anywhere else it is an error",
          "[replay]") {
  const std::string head =
      "t_s,tick,state,gait,goal_deg_0,desired_deg_0,present_deg_0,"
      "current_ma_0,temperature_c_0,error_0,stale_0,clamp_0,events\n";
  const std::string row = "0.0,0,armed,g,1,1,1,1,30,0,0,0,\n";
  std::string error;
  const std::optional<Recording> rec =
      parse_recording(head + row + "0.01,1,armed,g,1,1", "cut.csv", error);
  REQUIRE(rec.has_value());
  CHECK(rec->rows.size() == 1);
  // Besides the notes on the layout (no source_kind, no voltage), the one on the cut row.
  REQUIRE(rec->notes.size() == 3);
  CHECK(rec->notes.back() == "the last row (line 3) was cut short and is left out");
  CHECK(error_of(head + "0.01,1,armed,g,1,1\n" + row) ==
        "bad.csv:2:1: row has 6 fields, the header 13");
}

TEST_CASE("Malformed fields are named by file, line and column", "[replay]") {
  const std::string head =
      "t_s,tick,state,gait,goal_deg_0,desired_deg_0,present_deg_0,"
      "current_ma_0,temperature_c_0,error_0,stale_0,clamp_0,events\n";
  CHECK(error_of(head + "0.0,0,armed,g,abc,1,1,1,30,0,0,0,\n") ==
        "bad.csv:2:15: goal angle 'abc' is not a number");
  CHECK(error_of(head + "0.0,0,armed,g,nan,1,1,1,30,0,0,0,\n") ==
        "bad.csv:2:15: goal angle 'nan' is not finite");
  CHECK(error_of(head + "0.0,0,armed,g,inf,1,1,1,30,0,0,0,\n") ==
        "bad.csv:2:15: goal angle 'inf' is not finite");
  CHECK(error_of(head + "0.0,0,armed,g,1e9,1,1,1,30,0,0,0,\n") ==
        "bad.csv:2:15: goal angle 1e9 is out of range");
  CHECK(error_of(head + "0.0,0,flying,g,1,1,1,1,30,0,0,0,\n") ==
        "bad.csv:2:7: unknown state 'flying'");
  CHECK(error_of(head + "0.0,0,armed,g,1,1,1,1,30,256,0,0,\n") ==
        "bad.csv:2:26: hardware error '256' is not a whole number 0..255");
  CHECK(error_of(head + "0.0,0,armed,g,1,1,1,1,30,0,2,0,\n") ==
        "bad.csv:2:28: stale '2' is not a whole number 0..1");
  CHECK(error_of(head + ",0,armed,g,1,1,1,1,30,0,0,0,\n") == "bad.csv:2:1: t_s is empty");
  CHECK(error_of(head + "0.1,0,armed,g,1,1,1,1,30,0,0,0,\n0.0,1,armed,g,1,1,1,1,30,0,0,0,\n") ==
        "bad.csv:3:1: t_s goes back in time (rows must be in order)");
  CHECK(error_of(head + "0.0,0,armed,\"g,1,1,1,1,30,0,0,0,\n0.1,0,armed,g,1,1,1,1,30,0,0,0,\n") ==
        "bad.csv:2:13: unterminated quoted field");
}

TEST_CASE("A file that is not a recording says what it lacks", "[replay]") {
  CHECK(error_of("") == "bad.csv: empty file: not a recording");
  CHECK(error_of("a,b,c\n1,2,3\n").find("no column 't_s'") != std::string::npos);
  CHECK(error_of("t_s,tick,state,gait,x\n0,0,armed,g,1\n") ==
        "bad.csv: no column 'goal_deg_0': not a snake-console recording");
  CHECK(error_of("t_s,tick,state,gait,goal_deg_0,goal_deg_0\n") ==
        "bad.csv:1:32: column 'goal_deg_0' appears twice");
  CHECK(error_of("t_s,tick,state,gait,goal_deg_0,goal_deg_1,desired_deg_0,present_deg_0,"
                 "present_deg_1,current_ma_0,current_ma_1,temperature_c_0,temperature_c_1,"
                 "error_0,error_1,stale_0,stale_1,clamp_0,clamp_1,events\n")
            .find("desired_deg_N columns are not 2 modules") != std::string::npos);
  CHECK(error_of("t_s,tick,state,gait,goal_deg_0,desired_deg_0,present_deg_0,current_ma_0,"
                 "temperature_c_0,error_0,stale_0,clamp_0,events\n") ==
        "bad.csv: a header but no rows: nothing to replay");
  std::string error;
  CHECK_FALSE(read_recording("/nonexistent/run.csv", error).has_value());
  CHECK(error.find("/nonexistent/run.csv: cannot open") == 0);
}

TEST_CASE("A broken sidecar is a note, the recording still loads", "[replay]") {
  TempDir dir;
  const std::string path = record_run(dir, 3, false);
  write_file(path + ".json", "{\"robot\": {\"name\": \"x\"");
  std::string error;
  const std::optional<Recording> rec = read_recording(path, error);
  REQUIRE(rec.has_value());
  REQUIRE(rec->notes.size() == 1);
  CHECK(rec->notes[0].find("run.csv.json: not valid JSON") != std::string::npos);
  CHECK(rec->robot_name.empty());
  write_file(path + ".json",
             "{\"robot\": {\"name\": \"sn\\u00e9ke\"}, \"flight\": {\"reason\": \"overheat\"}, "
             "\"gaits\": [{\"name\": \"a\"}, 1, true, null]}");
  const std::optional<Recording> again = read_recording(path, error);
  REQUIRE(again.has_value());
  CHECK(again->robot_name == "sn\xc3\xa9ke");
  CHECK(again->flight_reason == "overheat");
}
