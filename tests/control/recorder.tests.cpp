#include "snake/control/recorder.hpp"

#include <catch2/catch.hpp>

#include <sys/resource.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <new>
#include <string>
#include <thread>
#include <vector>

#include "recorder_fixtures.hpp"
#include "snake/control/tick_record.hpp"

using namespace snake;
using Catch::Matchers::WithinAbs;
using namespace snake::test;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// RFC 4180 fields of one line (the recorder never puts a line break inside a field).
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

/// Data rows as column name -> field.
std::vector<std::map<std::string, std::string>> read_rows(const std::string& path,
                                                          std::size_t header_line = 0) {
  const std::vector<std::string> lines = read_lines(path);
  REQUIRE(lines.size() > header_line);
  const std::vector<std::string> header = split_csv(lines[header_line]);
  std::vector<std::map<std::string, std::string>> rows;
  for (std::size_t l = header_line + 1; l < lines.size(); ++l) {
    const std::vector<std::string> fields = split_csv(lines[l]);
    REQUIRE(fields.size() == header.size());
    std::map<std::string, std::string> row;
    for (std::size_t f = 0; f < fields.size(); ++f) row[header[f]] = fields[f];
    rows.push_back(std::move(row));
  }
  return rows;
}

template <class Predicate>
bool wait_for(Predicate done, std::chrono::milliseconds limit = std::chrono::seconds(5)) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

/// While alive, no file of this process may grow beyond `bytes`: a write past it fails with
/// EFBIG, as a full disk fails with ENOSPC, on the real write path. SIGXFSZ, which would kill the
/// process instead, is ignored meanwhile.
struct FileSizeLimit {
  rlimit old{};
  void (*old_handler)(int) = nullptr;
  explicit FileSizeLimit(rlim_t bytes) {
    REQUIRE(getrlimit(RLIMIT_FSIZE, &old) == 0);
    old_handler = std::signal(SIGXFSZ, SIG_IGN);
    rlimit limit = old;
    limit.rlim_cur = bytes;
    REQUIRE(setrlimit(RLIMIT_FSIZE, &limit) == 0);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &old);
    std::signal(SIGXFSZ, old_handler);
  }
};

}  // namespace

TEST_CASE("The header names every column in order for two modules", "[control]") {
  TempDir dir;
  const std::string path = dir.file("run.csv");
  auto recorder = open_or_fail(config_for(path, 2));
  recorder->record(tick_record(2, 0));
  recorder->close();
  const std::vector<std::string> lines = read_lines(path);
  REQUIRE(lines.size() == 2);
  CHECK(lines[0] ==
        "t_s,tick,state,gait,source_kind,gait_time_s,phase_deg,speed,direction,on_side,late_ms,"
        "overruns,lateral.amplitude_deg,vertical.offset_deg,head.lateral.phase_deg,"
        "desired_deg_0,desired_deg_1,goal_deg_0,goal_deg_1,present_deg_0,present_deg_1,"
        "current_ma_0,current_ma_1,voltage_v_0,voltage_v_1,temperature_c_0,temperature_c_1,"
        "error_0,error_1,stale_0,stale_1,clamp_0,clamp_1,events");
  CHECK(lines[1].rfind("0.000000,0,running,lateral_undulation,", 0) == 0);
}

TEST_CASE("A recording of the dry run has the body's place and each module's ground contact",
          "[control]") {
  TempDir dir;
  const std::string path = dir.file("run.csv");
  RecorderConfig config = config_for(path, 2);
  config.world = true;
  auto recorder = open_or_fail(config);
  TickRecord r = tick_record(2, 7);
  r.x_m = 0.12345;
  r.y_m = -1.5;
  r.heading_deg = 219.25;
  r.contact = {1, 0};
  REQUIRE(recorder->record(r));
  TickRecord unknown = tick_record(2, 8);  // no model sample yet: empty fields, not zeros
  unknown.x_m = unknown.y_m = unknown.heading_deg = std::nan("");
  REQUIRE(recorder->record(unknown));
  recorder->close();

  const std::vector<std::string> lines = read_lines(path);
  REQUIRE(lines.size() == 3);
  CHECK(lines[0].find(",overruns,x_m,y_m,heading_deg,lateral.amplitude_deg,") != std::string::npos);
  CHECK(lines[0].find(",clamp_0,clamp_1,contact_0,contact_1,events") != std::string::npos);
  const auto rows = read_rows(path);
  REQUIRE(rows.size() == 2);
  CHECK(rows[0].at("x_m") == "0.1235");
  CHECK(rows[0].at("y_m") == "-1.5000");
  CHECK(rows[0].at("heading_deg") == "219.25");
  CHECK(rows[0].at("contact_0") == "1");
  CHECK(rows[0].at("contact_1") == "0");
  CHECK(rows[1].at("x_m").empty());
  CHECK(rows[1].at("heading_deg").empty());

  // Real servos: no such columns at all.
  const std::string plain = dir.file("real.csv");
  auto real = open_or_fail(config_for(plain, 2));
  REQUIRE(real->record(tick_record(2, 0)));
  real->close();
  CHECK(read_lines(plain)[0].find("x_m") == std::string::npos);
  CHECK(read_lines(plain)[0].find("contact_") == std::string::npos);
}

TEST_CASE("Every accepted record becomes exactly one row", "[control]") {
  TempDir dir;
  const std::string path = dir.file("run.csv");
  auto recorder = open_or_fail(config_for(path, 4));
  constexpr std::uint64_t kTicks = 3000;
  std::uint64_t accepted = 0;
  for (std::uint64_t t = 0; t < kTicks; ++t) {
    if (recorder->record(tick_record(4, t))) ++accepted;
    if (t % 100 == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  CHECK(accepted == kTicks);
  CHECK(recorder->close() == kTicks);
  CHECK(recorder->ticks_written() == kTicks);
  CHECK(recorder->dropped() == 0);
  CHECK(recorder->error().empty());
  CHECK_FALSE(recorder->failed());
  const auto rows = read_rows(path);
  REQUIRE(rows.size() == kTicks);
  for (std::uint64_t t = 0; t < kTicks; ++t) {
    if (rows[t].at("tick") != std::to_string(t))
      FAIL("row " << t << " is tick " << rows[t].at("tick"));
  }
}

TEST_CASE("Values and stale flags read back from the CSV", "[control]") {
  TempDir dir;
  const std::string path = dir.file("run.csv");
  RecorderConfig config;
  config.path = path;
  config.modules = 3;
  config.gait_names = {"linear", "side, winding"};
  config.param_names = {{"lateral.amplitude_deg"},
                        {"vertical.amplitude_deg", "lateral.amplitude_deg", "lateral.phase_deg",
                         "rear.lateral.phase_deg", "corner_bend.angle_deg"}};
  auto recorder = open_or_fail(config);

  TickRecord r;
  r.resize(3, 5);
  r.t_s = 1.2345671;
  r.tick = 123;
  r.state = MotionState::Stopping;
  r.gait = 1;
  r.gait_time_s = 0.5;
  r.speed = 0.75;
  r.direction = -1;
  r.on_side = true;
  r.late_s = 0.0015;
  r.overruns = 3;
  r.param_count = 5;
  r.params = {12.5, 30.25, -90.0, 45.125, 7.0};
  for (std::size_t n = 0; n < 3; ++n) {
    const double k = static_cast<double>(n + 1);
    r.desired_deg[n] = 10.12345 * k;
    r.goal_deg[n] = -20.5432 * k;
    r.present_deg[n] = 33.3333 * k;
    r.current_ma[n] = 101.25 * k;
    r.voltage_v[n] = 11.9 + 0.1 * k;
    r.temperature_c[n] = 40.0 + k;
  }
  r.stale[1] = 1;
  r.error_bits[2] = 36;
  r.clamp_bits[0] = 3;
  REQUIRE(recorder->record(r));

  TickRecord unnamed = tick_record(3, 124, 5);
  unnamed.gait = 0;
  unnamed.param_count = 2;
  unnamed.params[0] = 1.0;
  unnamed.params[1] = 2.0;
  REQUIRE(recorder->record(unnamed));
  recorder->close();

  const auto rows = read_rows(path);
  REQUIRE(rows.size() == 2);
  const auto& row = rows[0];
  CHECK(row.at("t_s") == "1.234567");
  CHECK(row.at("tick") == "123");
  CHECK(row.at("state") == "stopping");
  CHECK(row.at("gait") == "side, winding");
  CHECK(row.at("gait_time_s") == "0.500000");
  CHECK(std::stod(row.at("speed")) == 0.75);
  CHECK(row.at("direction") == "-1");
  CHECK(row.at("on_side") == "1");
  CHECK_THAT(std::stod(row.at("late_ms")), WithinAbs(1.5, 1e-9));
  CHECK(row.at("overruns") == "3");
  CHECK(row.count("vertical.offset_deg") == 0);
  CHECK(row.at("vertical.amplitude_deg") == "12.5000");
  CHECK(row.at("lateral.amplitude_deg") == "30.2500");
  CHECK(row.at("lateral.phase_deg") == "-90.0000");
  CHECK(row.count("lateral.offset_deg") == 0);  // no gait has it: no column
  CHECK(row.at("rear.lateral.phase_deg") == "45.1250");
  CHECK(row.at("corner_bend.angle_deg") == "7.0000");
  CHECK(row.count("extra_params") == 0);
  for (std::size_t n = 0; n < 3; ++n) {
    const std::string i = std::to_string(n);
    const double k = static_cast<double>(n + 1);
    CHECK_THAT(std::stod(row.at("desired_deg_" + i)), WithinAbs(10.12345 * k, 5.1e-5));
    CHECK_THAT(std::stod(row.at("goal_deg_" + i)), WithinAbs(-20.5432 * k, 5.1e-5));
    // A stale reading keeps its last value: never a zero that looks like a real angle.
    CHECK_THAT(std::stod(row.at("present_deg_" + i)), WithinAbs(33.3333 * k, 5.1e-5));
    CHECK_THAT(std::stod(row.at("current_ma_" + i)), WithinAbs(101.25 * k, 0.051));
    CHECK_THAT(std::stod(row.at("voltage_v_" + i)), WithinAbs(11.9 + 0.1 * k, 0.051));
    CHECK_THAT(std::stod(row.at("temperature_c_" + i)), WithinAbs(40.0 + k, 0.051));
  }
  CHECK(row.at("stale_0") == "0");
  CHECK(row.at("stale_1") == "1");
  CHECK(row.at("stale_2") == "0");
  CHECK(row.at("error_2") == "36");
  CHECK(row.at("clamp_0") == "3");
  CHECK(row.at("events").empty());

  // Another gait's row: its own parameter's column, the other gait's columns empty (a value
  // beyond the gait's named ones has no column).
  CHECK(rows[1].at("gait") == "linear");
  CHECK(rows[1].at("lateral.amplitude_deg") == "1.0000");
  CHECK(rows[1].at("vertical.amplitude_deg").empty());
  CHECK(rows[1].at("rear.lateral.phase_deg").empty());
  CHECK(rows[1].at("corner_bend.angle_deg").empty());
}

TEST_CASE("Events land on the row of their tick with quotes escaped", "[control]") {
  TempDir dir;
  const std::string path = dir.file("run.csv");
  auto recorder = open_or_fail(config_for(path, 2));
  for (std::uint64_t t = 0; t < 3; ++t) REQUIRE(recorder->record(tick_record(2, t)));
  REQUIRE(wait_for([&] { return recorder->ticks_written() == 3; }));
  // Tick 1 is already written: this one goes on the next row written.
  REQUIRE(recorder->record_event(event_at(1, EventKind::Warning, "late one")));
  REQUIRE(recorder->record_event(event_at(3, EventKind::Mark, "started to \"slip\"")));
  REQUIRE(recorder->record_event(event_at(3, EventKind::Action, "lateral.amplitude_deg 30")));
  REQUIRE(recorder->record(tick_record(2, 3)));
  REQUIRE(recorder->record(tick_record(2, 4)));
  REQUIRE(recorder->record_event(event_at(5, EventKind::Fault, "servo 6: overheating")));
  REQUIRE(recorder->record(tick_record(2, 5)));
  recorder->close();

  const std::vector<std::string> lines = read_lines(path);
  REQUIRE(lines.size() == 7);
  CHECK(lines[4].ends_with(
      ",\"warning: late one | mark: started to \"\"slip\"\" | action: lateral.amplitude_deg 30\""));
  CHECK(lines[6].ends_with(",\"fault: servo 6: overheating\""));
  const auto rows = read_rows(path);
  CHECK(rows[0].at("events").empty());
  CHECK(rows[3].at("events") ==
        "warning: late one | mark: started to \"slip\" | action: lateral.amplitude_deg 30");
  CHECK(rows[4].at("events").empty());
  CHECK(rows[5].at("events") == "fault: servo 6: overheating");
  CHECK(recorder->events_dropped() == 0);
}

TEST_CASE("A flight dump holds the last 200 ticks and the reason", "[control]") {
  TempDir dir;
  RecorderConfig config = config_for("", 2);
  config.flight_dir = dir.path.string();
  auto recorder = open_or_fail(config);
  for (std::uint64_t t = 0; t < 500; ++t) {
    if (t == 450) REQUIRE(recorder->record_event(event_at(t, EventKind::Fault, "overload")));
    REQUIRE(recorder->record(tick_record(2, t)));
  }
  recorder->request_flight_dump("servo 6 \"overheating\"");
  REQUIRE(wait_for([&] { return recorder->flight_dumps() == 1; }));
  const std::string path = recorder->last_flight_path();
  const std::string name = fs::path(path).filename().string();
  CHECK(fs::path(path).parent_path() == dir.path);
  CHECK(name.starts_with("flight-"));
  CHECK(name.ends_with("-tick499.csv"));
  CHECK(name.find_first_not_of("0123456789", 7) ==
        name.size() - std::string("-tick499.csv").size());

  // No comment line: the header comes first, as csv.DictReader and pandas expect; the reason is
  // in the sidecar.
  const std::vector<std::string> lines = read_lines(path);
  REQUIRE(lines.size() == 201);
  CHECK(lines[0] == Recorder::csv_header(config));
  const std::string sidecar = read_text(path + ".json");
  CHECK(sidecar.find("\"kind\": \"flight\"") != std::string::npos);
  CHECK(sidecar.find("\"reason\": \"servo 6 \\\"overheating\\\"\"") != std::string::npos);
  CHECK(sidecar.find("\"file\": \"" + name + "\"") != std::string::npos);
  CHECK(sidecar.find("\"first_tick\": 300,") != std::string::npos);
  CHECK(sidecar.find("\"last_tick\": 499") != std::string::npos);
  const auto rows = read_rows(path);
  REQUIRE(rows.size() == 200);
  CHECK(rows.front().at("tick") == "300");
  CHECK(rows.back().at("tick") == "499");
  CHECK(rows[150].at("tick") == "450");
  CHECK(rows[150].at("events") == "fault: overload");
  CHECK(recorder->close() == 500);
  CHECK(recorder->error().empty());
}

TEST_CASE("Flight files go beside the CSV and never overwrite each other", "[control]") {
  TempDir dir;
  const std::string csv = dir.file("run.csv");
  auto recorder = open_or_fail(config_for(csv, 1));
  for (std::uint64_t t = 0; t < 10; ++t) REQUIRE(recorder->record(tick_record(1, t)));
  recorder->request_flight_dump("first");
  recorder->request_flight_dump("second");
  recorder->close();
  CHECK(recorder->flight_dumps() == 2);
  std::vector<std::string> flights;
  for (const auto& entry : fs::directory_iterator(dir.path)) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with("flight-") && name.ends_with(".csv")) {
      flights.push_back(entry.path().string());
    }
  }
  REQUIRE(flights.size() == 2);
  for (const std::string& f : flights) {
    CHECK(read_lines(f).size() == 11);
    CHECK(fs::exists(f + ".json"));
  }
  CHECK(read_lines(csv).size() == 11);
  CHECK(fs::exists(csv + ".json"));
}

TEST_CASE("A full ring refuses records and counts them", "[control]") {
  TempDir dir;
  const std::string path = dir.file("run.csv");
  RecorderConfig config = config_for(path, 2);
  config.capacity_ticks = 4;
  config.start_writer = false;
  auto recorder = open_or_fail(config);
  for (std::uint64_t t = 0; t < 4; ++t) CHECK(recorder->record(tick_record(2, t)));
  CHECK_FALSE(recorder->record(tick_record(2, 4)));
  CHECK_FALSE(recorder->record(tick_record(2, 5)));
  CHECK(recorder->dropped() == 2);
  // A record of the wrong size would have to allocate: refused and counted as well.
  CHECK_FALSE(recorder->record(tick_record(3, 6)));
  CHECK(recorder->dropped() == 3);

  for (std::size_t e = 0; e < Recorder::kEventCapacity; ++e) {
    CHECK(recorder->record_event(event_at(0, EventKind::Info, "x")));
  }
  CHECK_FALSE(recorder->record_event(event_at(0, EventKind::Info, "one too many")));
  CHECK(recorder->events_dropped() == 1);

  CHECK(recorder->close() == 4);
  const auto rows = read_rows(path);
  REQUIRE(rows.size() == 4);
  CHECK(rows[3].at("tick") == "3");
  // Every accepted event found its row.
  CHECK(recorder->events_dropped() == 1);
}

TEST_CASE("Events whose tick never comes are counted at close", "[control]") {
  TempDir dir;
  RecorderConfig config = config_for(dir.file("run.csv"), 1);
  config.start_writer = false;
  auto recorder = open_or_fail(config);
  REQUIRE(recorder->record(tick_record(1, 0)));
  REQUIRE(recorder->record_event(event_at(1, EventKind::Info, "orphan")));
  recorder->close();
  CHECK(recorder->events_dropped() == 1);
}

TEST_CASE("close is idempotent and later records are refused", "[control]") {
  TempDir dir;
  const std::string path = dir.file("run.csv");
  auto recorder = open_or_fail(config_for(path, 2));
  for (std::uint64_t t = 0; t < 10; ++t) REQUIRE(recorder->record(tick_record(2, t)));
  CHECK(recorder->close() == 10);
  CHECK(recorder->close() == 10);
  CHECK_FALSE(recorder->record(tick_record(2, 10)));
  CHECK(recorder->dropped() == 1);
  recorder.reset();  // the destructor closes again
  CHECK(read_lines(path).size() == 11);
}

TEST_CASE("Rows reach the file while recording without waiting for close", "[control]") {
  TempDir dir;
  const std::string path = dir.file("run.csv");
  auto recorder = open_or_fail(config_for(path, 2));
  CHECK(read_lines(path).size() == 1);  // the header is there at once
  for (std::uint64_t t = 0; t < 5; ++t) REQUIRE(recorder->record(tick_record(2, t)));
  // The writer flushes at least every 100 ms; allow a loaded machine some slack.
  CHECK(wait_for([&] { return read_lines(path).size() == 6; }, std::chrono::milliseconds(1000)));
  recorder->close();
}

TEST_CASE("open reports a recording that cannot be created", "[control]") {
  TempDir dir;
  std::string error;
  const std::string missing = dir.file("no/such/folder/run.csv");
  CHECK(Recorder::open(config_for(missing, 2), error) == nullptr);
  CHECK(error.find(missing) != std::string::npos);

  RecorderConfig config = config_for(dir.file("run.csv"), 2);
  config.flight_dir = dir.file("missing");
  error.clear();
  CHECK(Recorder::open(config, error) == nullptr);
  CHECK(error.find("missing") != std::string::npos);

  config = config_for(dir.file("run.csv"), 2);
  config.gait_names.push_back("sidewinding");
  error.clear();
  CHECK(Recorder::open(config, error) == nullptr);
  CHECK(error == "recorder: 1 parameter name lists for 2 gaits");
}

TEST_CASE("Event text is truncated to fit without splitting a character", "[control]") {
  ControlEvent e;
  constexpr std::size_t kRoom = ControlEvent::kTextCapacity - 1;
  e.set_text(std::string(kRoom + 100, 'a'));
  CHECK(e.text_view().size() == kRoom);
  // All but one byte of the room in ASCII, then a two-byte character that does not fit whole.
  e.set_text(std::string(kRoom - 1, 'a') + "\xc3\xa9" + "tail");
  CHECK(e.text_view() == std::string(kRoom - 1, 'a'));
  e.set_text("short");
  CHECK(e.text_view() == "short");
  CHECK(std::string(motion_state_name(MotionState::EStop)) == "stop");
  CHECK(std::string(event_kind_name(EventKind::Mark)) == "mark");
}

TEST_CASE("A gait of 58 parameters records every one, beside a gait of 3", "[control]") {
  // Ten extra sine components make 58 parameters: the recorder used to refuse more than 48, and
  // so every run of every gait when such a gait was in the library.
  TempDir dir;
  const std::string path = dir.file("run.csv");
  RecorderConfig config = config_for(path, 2);
  std::vector<std::string> names;
  for (const char* axis : {"vertical", "lateral"}) {
    for (const char* key : {"offset_deg", "amplitude_deg", "spatial_freq_deg",
                            "temporal_freq_deg_s", "phase_deg", "amplitude_scale_head",
                            "amplitude_scale_tail", "offset_scale_head", "offset_scale_tail"}) {
      names.push_back(std::string(axis) + "." + key);
    }
  }
  for (int c = 1; c <= 10; ++c) {
    for (const char* key :
         {"amplitude_deg", "spatial_freq_deg", "temporal_freq_deg_s", "phase_deg"}) {
      names.push_back("lateral.component" + std::to_string(c) + "." + key);
    }
  }
  REQUIRE(names.size() == 58);
  config.gait_names.push_back("ten_components");
  config.param_names.push_back(names);
  auto recorder = open_or_fail(config);

  // Every record is sized for the largest gait; a smaller gait uses the first param_count.
  TickRecord small = tick_record(2, 0, 58);
  REQUIRE(recorder->record(small));
  TickRecord big = tick_record(2, 1, 58);
  big.gait = 1;
  big.param_count = 58;
  for (std::size_t i = 0; i < 58; ++i) big.params[i] = static_cast<double>(i) + 0.5;
  REQUIRE(recorder->record(big));
  // A record sized for fewer parameters than the recorder's would have to allocate: refused.
  CHECK_FALSE(recorder->record(tick_record(2, 2, 57)));
  CHECK(recorder->dropped() == 1);
  recorder->close();

  const auto rows = read_rows(path);
  REQUIRE(rows.size() == 2);
  CHECK(rows[0].at("lateral.amplitude_deg") == "30.0000");
  CHECK(rows[0].at("vertical.offset_deg") == "-5.0000");
  CHECK(rows[0].at("head.lateral.phase_deg") == "45.0000");
  CHECK(rows[0].at("lateral.component10.phase_deg").empty());
  // One column per parameter path: the first gait's three, then the big gait's others in order.
  for (std::size_t i = 0; i < 58; ++i) {
    char value[32];
    std::snprintf(value, sizeof value, "%.4f", static_cast<double>(i) + 0.5);
    CHECK(rows[1].at(names[i]) == value);
  }
  CHECK(rows[1].at("head.lateral.phase_deg").empty());
  const std::string header = read_lines(path).front();
  CHECK(header.find(",lateral.amplitude_deg,vertical.offset_deg,head.lateral.phase_deg,"
                    "vertical.amplitude_deg,vertical.spatial_freq_deg,") != std::string::npos);
  CHECK(header.find(",lateral.component10.phase_deg,desired_deg_0,") != std::string::npos);
  CHECK(header.find("extra_params") == std::string::npos);
}

TEST_CASE("A recording that cannot be written sets failed(), ends at a whole row, never blocks",
          "[control]") {
  // The disk filling during a run used to be reported nowhere: the run exited 0 with the file cut
  // mid-row.
  TempDir dir;
  const std::string path = dir.file("run.csv");
  auto recorder = open_or_fail(config_for(path, 2));
  CHECK_FALSE(recorder->failed());
  constexpr rlim_t kLimit = 6000;  // the header and some 20 rows of two modules
  std::uint64_t accepted = 0;
  {
    FileSizeLimit limit(kLimit);
    for (std::uint64_t t = 0; t < 300; ++t) {
      if (recorder->record(tick_record(2, t))) ++accepted;
    }
    CHECK(wait_for([&] { return recorder->failed(); }));
    // The control thread goes on recording without blocking; the writer still takes every tick
    // (the flight recorder keeps them) but writes no more rows.
    for (std::uint64_t t = 300; t < 400; ++t) {
      if (recorder->record(tick_record(2, t))) ++accepted;
    }
    recorder->close();
  }
  CHECK(accepted == 400);
  CHECK(recorder->dropped() == 0);
  REQUIRE(recorder->failed());
  const std::string error = recorder->error();
  CHECK(error.find("cannot write recording '" + path + "'") == 0);
  CHECK(error.find("File too large") != std::string::npos);
  // Every row in the file is whole, and ticks_written() counts exactly those.
  CHECK(fs::file_size(path) <= kLimit);
  const auto rows = read_rows(path);
  CHECK(rows.size() == recorder->ticks_written());
  CHECK(rows.size() > 0);
  CHECK(rows.size() < 300);
  for (std::size_t i = 0; i < rows.size(); ++i) CHECK(rows[i].at("tick") == std::to_string(i));
  std::ifstream in(path, std::ios::binary);
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  CHECK(text.back() == '\n');
}

TEST_CASE("A flight file that cannot be written sets failed() and names the file", "[control]") {
  TempDir dir;
  RecorderConfig config = config_for("", 2);
  config.flight_dir = dir.path.string();
  auto recorder = open_or_fail(config);
  for (std::uint64_t t = 0; t < 200; ++t) REQUIRE(recorder->record(tick_record(2, t)));
  {
    FileSizeLimit limit(1000);  // far less than 200 rows
    recorder->request_flight_dump("overload");
    CHECK(wait_for([&] { return recorder->failed(); }));
  }
  recorder->close();
  CHECK(recorder->flight_dumps() == 0);
  const std::string error = recorder->error();
  CHECK(error.find("cannot write flight recorder file '" + dir.path.string() + "/flight-") == 0);
  CHECK(error.find("File too large") != std::string::npos);
}

TEST_CASE("A recording on a device that is full fails at open, naming it", "[control]") {
  REQUIRE(fs::exists("/dev/full"));
  std::string error;
  CHECK(Recorder::open(config_for("/dev/full", 2), error) == nullptr);
  CHECK(error == "cannot write recording '/dev/full': No space left on device");
}

TEST_CASE("Each parameter path is one column, the union of all gaits' in first-seen order",
          "[control]") {
  RecorderConfig config = config_for("", 1);
  config.gait_names = {"a", "b", "c"};
  config.param_names = {{"lateral.amplitude_deg", "lateral.phase_deg"},
                        {"vertical.offset_deg", "lateral.amplitude_deg"},
                        {"lateral.phase_deg", "corner_bend.angle_deg", "vertical.offset_deg"}};
  const std::string header = Recorder::csv_header(config);
  CHECK(header.find(",overruns,lateral.amplitude_deg,lateral.phase_deg,vertical.offset_deg,"
                    "corner_bend.angle_deg,desired_deg_0,") != std::string::npos);

  TempDir dir;
  config.path = dir.file("run.csv");
  auto recorder = open_or_fail(config);
  TickRecord r = tick_record(1, 0, 3);
  r.gait = 2;
  r.params = {1.0, 2.0, 3.0};
  REQUIRE(recorder->record(r));
  r.tick = 1;
  r.gait = 1;
  r.param_count = 2;
  r.params = {4.0, 5.0, 0.0};
  REQUIRE(recorder->record(r));
  recorder->close();
  const auto rows = read_rows(config.path);
  REQUIRE(rows.size() == 2);
  CHECK(rows[0].at("lateral.phase_deg") == "1.0000");
  CHECK(rows[0].at("corner_bend.angle_deg") == "2.0000");
  CHECK(rows[0].at("vertical.offset_deg") == "3.0000");
  CHECK(rows[0].at("lateral.amplitude_deg").empty());
  CHECK(rows[1].at("vertical.offset_deg") == "4.0000");
  CHECK(rows[1].at("lateral.amplitude_deg") == "5.0000");
  CHECK(rows[1].at("lateral.phase_deg").empty());
  CHECK(rows[1].at("corner_bend.angle_deg").empty());
}

TEST_CASE("JSON strings escape quotes, backslashes, control characters and invalid UTF-8",
          "[control]") {
  const auto quoted = [](std::string_view s) {
    std::string out;
    append_json_string(out, s);
    return out;
  };
  CHECK(quoted("plain") == "\"plain\"");
  CHECK(quoted("a \"b\" c\\d") == "\"a \\\"b\\\" c\\\\d\"");
  CHECK(quoted("line\nfeed\ttab\rcr\b\f") == "\"line\\nfeed\\ttab\\rcr\\b\\f\"");
  CHECK(quoted(std::string_view("\x01\x1f\x7f", 3)) == "\"\\u0001\\u001f\\u007f\"");
  CHECK(quoted(std::string_view("nul\0in", 6)) == "\"nul\\u0000in\"");
  // Valid UTF-8 passes as it is; a byte of another encoding becomes U+FFFD, never raw.
  CHECK(quoted("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x90\x8d") ==
        "\"caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x90\x8d\"");
  CHECK(quoted("bad\xff") == "\"bad\\ufffd\"");
  CHECK(quoted("latin1 caf\xe9!") == "\"latin1 caf\\ufffd!\"");
  CHECK(quoted("cut \xe2\x82") == "\"cut \\ufffd\\ufffd\"");
  CHECK(quoted("overlong \xc0\xaf") == "\"overlong \\ufffd\\ufffd\"");
  CHECK(quoted("surrogate \xed\xa0\x80") == "\"surrogate \\ufffd\\ufffd\\ufffd\"");
  CHECK(iso8601_utc(std::chrono::system_clock::time_point(
            std::chrono::milliseconds(1'700'000'000'123))) == "2023-11-14T22:13:20.123Z");
}

TEST_CASE("The recording's sidecar JSON names the run", "[control]") {
  TempDir dir;
  RecorderConfig config = config_for(dir.file("run.csv"), 2);
  config.metadata.robot_name = "snake16";
  config.metadata.robot_file = "/robots/snake16.toml";
  config.metadata.gait_files = {"/gaits/lateral \"undulation\".toml"};
  config.metadata.selected_gait = "lateral_undulation";
  config.metadata.version = "0.9.1";
  config.metadata.command_line = {"snake-console", "--record", "run.csv"};
  auto recorder = open_or_fail(config);
  // There at once, before any row: a run that dies still has its metadata.
  const std::string json = read_text(config.path + ".json");
  recorder->close();
  CHECK(json.starts_with("{\n"));
  CHECK(json.ends_with("}\n"));
  CHECK(json.find("\"kind\": \"recording\",") != std::string::npos);
  CHECK(json.find("\"file\": \"run.csv\",") != std::string::npos);
  CHECK(json.find("\"version\": \"0.9.1\",") != std::string::npos);
  CHECK(json.find("\"command_line\": [\"snake-console\", \"--record\", \"run.csv\"],") !=
        std::string::npos);
  CHECK(json.find("\"robot\": {\"name\": \"snake16\", \"file\": \"/robots/snake16.toml\"},") !=
        std::string::npos);
  CHECK(json.find("\"modules\": 2,") != std::string::npos);
  CHECK(json.find("\"selected_gait\": \"lateral_undulation\",") != std::string::npos);
  CHECK(json.find("{\"name\": \"lateral_undulation\", \"file\": \"/gaits/lateral "
                  "\\\"undulation\\\".toml\"}") != std::string::npos);
  CHECK(json.find("\"flight\"") == std::string::npos);
  // Filled in by open() when the caller did not say when the run started.
  const std::size_t at = json.find("\"started_utc\": \"");
  REQUIRE(at != std::string::npos);
  const std::string started = json.substr(at + 16, 24);
  CHECK(started.size() == 24);
  CHECK(started[10] == 'T');
  CHECK(started.ends_with("Z"));
  // The CSV itself starts with its header.
  CHECK(read_lines(config.path).front().starts_with("t_s,tick,"));
}

TEST_CASE("open refuses a flight recorder without a folder, and a device gets no sidecar",
          "[control]") {
  std::string error;
  CHECK(Recorder::open(config_for("", 2), error) == nullptr);
  CHECK(error == "recorder: no folder for flight recorder files");
  auto recorder = open_or_fail(config_for("/dev/null", 2));
  recorder->close();
  CHECK_FALSE(fs::exists("/dev/null.json"));
}

TEST_CASE("A flight dump ends at the tick of its request, however late the writer serves it",
          "[control]") {
  TempDir dir;
  RecorderConfig config = config_for(dir.file("run.csv"), 1);
  config.start_writer = false;  // the writer only runs at close(), long after the request
  auto recorder = open_or_fail(config);
  for (std::uint64_t t = 0; t < 10; ++t) REQUIRE(recorder->record(tick_record(1, t)));
  recorder->request_flight_dump("fault at tick 9");
  for (std::uint64_t t = 10; t < 15; ++t) REQUIRE(recorder->record(tick_record(1, t)));
  recorder->close();
  REQUIRE(recorder->flight_dumps() == 1);
  const std::string flight = recorder->last_flight_path();
  CHECK(flight.ends_with("-tick9.csv"));
  const auto rows = read_rows(flight);
  REQUIRE(rows.size() == 10);
  CHECK(rows.front().at("tick") == "0");
  CHECK(rows.back().at("tick") == "9");
  CHECK(read_rows(config.path).size() == 15);
  CHECK(read_text(flight + ".json").find("\"ticks\": 10,") != std::string::npos);
}

TEST_CASE("A state folder is created (0700, with parents) at the first dump, never before",
          "[control]") {
  TempDir dir;
  RecorderConfig config = config_for("", 1);
  config.flight_dir = dir.file("state/snake-console");
  config.create_flight_dir = true;
  {
    auto recorder = open_or_fail(config);
    for (std::uint64_t t = 0; t < 5; ++t) REQUIRE(recorder->record(tick_record(1, t)));
    recorder->close();
    // A run that never faults leaves nothing behind.
    CHECK_FALSE(fs::exists(dir.file("state")));
  }
  auto recorder = open_or_fail(config);
  REQUIRE(recorder->record(tick_record(1, 0)));
  recorder->request_flight_dump("overload");
  recorder->close();
  CHECK(recorder->error().empty());
  REQUIRE(recorder->flight_dumps() == 1);
  CHECK(fs::path(recorder->last_flight_path()).parent_path() == config.flight_dir);
  for (const char* folder : {"state", "state/snake-console"}) {
    CHECK((fs::status(dir.file(folder)).permissions() & fs::perms::all) == fs::perms::owner_all);
  }

  // Under a file: it can never be made, and open() says so before anything runs.
  std::ofstream(dir.file("plain")) << "x";
  config.flight_dir = dir.file("plain/snake-console");
  std::string error;
  CHECK(Recorder::open(config, error) == nullptr);
  CHECK(error == "cannot create the flight recorder folder '" + config.flight_dir + "': '" +
                     dir.file("plain") + "' is not a folder");
}
