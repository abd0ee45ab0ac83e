// The flight recorder seen from the control loop: a fault latching leaves one flight record; the
// operator's stop and a quit leave none, and nothing is ever written to the current folder.

#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "loop_rig.hpp"
#include "recorder_fixtures.hpp"
#include "snake/control/recorder.hpp"

using namespace snake;
using namespace snake::test;

namespace {

/// The loop's recorder, as a run opens it: every gait with its parameter paths, flight files in
/// `flight_dir`, no CSV.
std::unique_ptr<Recorder> attach(ControlLoop& loop, std::size_t modules,
                                 const std::string& flight_dir) {
  RecorderConfig rc;
  rc.modules = modules;
  rc.flight_dir = flight_dir;
  for (std::size_t g = 0; g < loop.gaits().size(); ++g) {
    rc.gait_names.push_back(loop.gaits()[g].name);
    rc.param_names.push_back(loop.param_paths(g));
  }
  std::unique_ptr<Recorder> recorder = open_or_fail(rc);
  loop.set_recorder(recorder.get());
  return recorder;
}

/// While alive, the process's current folder is a fresh temporary one.
struct InTempCwd {
  TempDir dir{"snake-cwd"};
  fs::path old = fs::current_path();
  InTempCwd() { fs::current_path(dir.path); }
  ~InTempCwd() { fs::current_path(old); }
  std::vector<std::string> files() const {
    std::vector<std::string> names;
    for (const auto& e : fs::recursive_directory_iterator(dir.path))
      names.push_back(e.path().string());
    return names;
  }
};

std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().string());
  return names;
}

struct Rig : LoopRig {
  Rig() : LoopRig(small_robot(8), {sine_gait("sidewinding", 25.0), sine_gait("rolling", 15.0)}) {
    loop.enable_event_queue();
  }
  /// The texts of the log lines so far that say where a flight record goes.
  std::vector<std::string> flight_notes() {
    std::vector<std::string> notes;
    while (const std::optional<ControlEvent> e = loop.pop_event()) {
      if (e->text_view().starts_with("flight record")) notes.emplace_back(e->text_view());
    }
    return notes;
  }
};

}  // namespace

TEST_CASE("The operator's stop and a quit while armed write no flight record anywhere",
          "[control][flight]") {
  InTempCwd cwd;
  TempDir state;
  Rig rig;
  auto recorder = attach(rig.loop, 8, state.path.string());

  SECTION("the stop key while running") {
    rig.arm_and_start();
    rig.tick(30);
    rig.send(command(ActionId::MotionEstop));
    rig.tick(20);
    REQUIRE(rig.loop.state() == MotionState::EStop);
  }
  SECTION("a stop requested by a signal or the stop key's fast path") {
    rig.arm_and_start();
    rig.tick(30);
    rig.loop.request_estop();
    rig.tick(20);
    REQUIRE(rig.loop.state() == MotionState::EStop);
  }
  SECTION("a quit while armed") {
    rig.send(command(ActionId::MotionArm));
    rig.tick(10);
    REQUIRE(rig.loop.state() == MotionState::Armed);
    rig.send(command(ActionId::AppQuit));
    rig.tick(20);
    REQUIRE(rig.loop.quit_requested());
  }
  recorder->close();
  CHECK(rig.flight_notes().empty());
  CHECK(recorder->flight_dumps() == 0);
  CHECK(files_in(state.path).empty());
  CHECK(cwd.files().empty());
}

TEST_CASE("A fault latching writes one flight record whose first line is the CSV header",
          "[control][flight]") {
  // No call site asked for a flight dump: a fault on a real robot left no record of its last
  // ticks.
  InTempCwd cwd;
  TempDir state;
  Rig rig;
  auto recorder = attach(rig.loop, 8, state.path.string());
  rig.arm_and_start();
  rig.tick(250);                                      // more than the 200 ticks a flight file holds
  rig.bus.chain().servo(6)->set_temperature_c(85.0);  // over the firmware's limit of 80 C
  for (int i = 0; i < 5 && rig.loop.state() != MotionState::Fault; ++i) rig.tick();
  REQUIRE(rig.loop.state() == MotionState::Fault);
  const std::uint64_t fault_tick = rig.loop.ticks() - 1;
  rig.tick(100);  // still latched: no second record
  recorder->close();

  REQUIRE(recorder->flight_dumps() == 1);
  const fs::path flight = recorder->last_flight_path();
  // The log says where to look: the folder and the file's tick.
  const std::vector<std::string> notes = rig.flight_notes();
  REQUIRE(notes.size() == 1);
  CHECK(notes[0] == "flight record of this fault: " + state.path.string() + "/flight-*-tick" +
                        std::to_string(fault_tick) + ".csv");
  CHECK(flight.filename().string().ends_with("-tick" + std::to_string(fault_tick) + ".csv"));
  CHECK(flight.parent_path() == state.path);
  std::ifstream in(flight);
  std::string first;
  std::getline(in, first);
  RecorderConfig columns;
  columns.modules = 8;
  columns.gait_names = {"sidewinding", "rolling"};
  columns.param_names = {rig.loop.param_paths(0), rig.loop.param_paths(1)};
  CHECK(first == Recorder::csv_header(columns));
  std::size_t rows = 0;
  std::string last;
  for (std::string line; std::getline(in, line); ++rows) last = line;
  // The 200 ticks up to the one that latched the fault, however late the writer got to it.
  CHECK(rows == 200);
  CHECK(last.find("," + std::to_string(fault_tick) + ",fault,") != std::string::npos);
  std::ifstream json(flight.string() + ".json");
  const std::string sidecar{std::istreambuf_iterator<char>(json), std::istreambuf_iterator<char>()};
  CHECK(sidecar.find("\"reason\": \"servo id 6 (module 5) hardware error") != std::string::npos);
  CHECK(sidecar.find("\"last_tick\": " + std::to_string(fault_tick) + "\n") != std::string::npos);
  CHECK(cwd.files().empty());
}

TEST_CASE("A fault cleared and latched again is a second flight record", "[control][flight]") {
  TempDir state;
  Rig rig;
  auto recorder = attach(rig.loop, 8, state.path.string());
  rig.arm_and_start();
  rig.tick(20);
  rig.bus.set_plugged_in(false);
  rig.tick(5);
  REQUIRE(rig.loop.state() == MotionState::Fault);
  rig.bus.set_plugged_in(true);
  rig.tick(150);
  rig.send(command(ActionId::MotionClearFault));
  rig.tick();
  REQUIRE(rig.loop.state() == MotionState::Disarmed);
  rig.send(command(ActionId::MotionArm));
  rig.tick(5);
  rig.bus.set_plugged_in(false);
  rig.tick(5);
  REQUIRE(rig.loop.state() == MotionState::Fault);
  recorder->close();
  CHECK(recorder->flight_dumps() == 2);
}
