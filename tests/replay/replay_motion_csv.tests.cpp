// Replay to the robot through a real CSV: a run on simulated servos recorded by the real
// recorder, read back by read_recording(), played again in a second loop (virtual time).

#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "../control/control_fixtures.hpp"
#include "../temp_dir.hpp"
#include "snake/control/control_loop.hpp"
#include "snake/control/recorder.hpp"
#include "snake/replay/recording.hpp"
#include "snake/replay/replay_motion.hpp"
#include "snake/sim/sim_bus.hpp"

using namespace snake;
using snake::test::command;

namespace {

constexpr double kDt = 0.01;

void tick(ControlLoop& loop, double& t, int n) {
  for (int i = 0; i < n; ++i) {
    t += kDt;
    loop.tick(t, kDt);
  }
}

/// The loop's recorder, as a run opens it (the CSV at `path`, no writer thread: close() writes).
std::unique_ptr<Recorder> attach(ControlLoop& loop, const std::string& path,
                                 const std::string& folder) {
  RecorderConfig rc;
  rc.path = path;
  rc.modules = 8;
  rc.flight_dir = folder;
  rc.start_writer = false;
  for (std::size_t g = 0; g < loop.source_count(); ++g) {
    rc.gait_names.emplace_back(loop.source_name(g));
    rc.source_kinds.emplace_back(loop.source_kind(g));
    rc.param_names.push_back(loop.param_paths(g));
  }
  std::string error;
  std::unique_ptr<Recorder> recorder = Recorder::open(rc, error);
  INFO(error);
  REQUIRE(recorder != nullptr);
  loop.set_recorder(recorder.get());
  return recorder;
}

}  // namespace

TEST_CASE("A recorded run read back from its CSV plays again with the same goals",
          "[replay][loop][csv]") {
  const test::TempDir dir("snake-replay");
  const RobotModel robot = test::small_robot(8);
  const std::string path = dir.file("wave.csv");
  {
    SimBus bus(robot);
    ControlLoop loop(robot, {test::sine_gait("wave", 20.0)}, bus);
    const std::unique_ptr<Recorder> recorder = attach(loop, path, dir.path.string());
    double t = 0.0;
    loop.start(t);
    REQUIRE(loop.submit(command(ActionId::MotionArm)));
    tick(loop, t, 20);
    REQUIRE(loop.submit(command(ActionId::MotionStart)));
    tick(loop, t, 300);
    REQUIRE(loop.submit(command(ActionId::MotionStop)));
    tick(loop, t, 100);
    REQUIRE(loop.state() == MotionState::Armed);
    recorder->close();
    REQUIRE(recorder->dropped() == 0);
  }

  std::string error;
  const std::optional<Recording> recorded = read_recording(path, error);
  INFO(error);
  REQUIRE(recorded.has_value());
  std::vector<std::unique_ptr<MotionSource>> more;
  more.push_back(make_recording_motion(*recorded, robot, error));
  REQUIRE(more.back() != nullptr);
  const auto& replay = static_cast<const RecordingMotion&>(*more.back());
  CHECK(replay.name() == "replay:wave.csv");
  const std::size_t first = replay.first_row();
  REQUIRE(recorded->rows[first].state == MotionState::Running);
  REQUIRE(first > 0);
  CHECK(recorded->rows[first - 1].state == MotionState::Armed);

  SimBus bus(robot);
  ControlLoop loop(robot, {test::sine_gait("wave", 20.0)}, {}, bus, LoopConfig{}, false,
                   std::move(more));
  double t = 0.0;
  loop.start(t);
  REQUIRE(loop.submit(command(ActionId::GaitSelect, "replay:wave.csv")));
  REQUIRE(loop.submit(command(ActionId::MotionArm)));
  tick(loop, t, 1);
  REQUIRE(loop.submit(command(ActionId::MotionStart)));
  tick(loop, t, 1);
  REQUIRE(loop.state() == MotionState::Running);
  int blend = 0;
  while (loop.last_snapshot().blending && blend < 1000) {
    tick(loop, t, 1);
    ++blend;
  }
  double worst = 0.0;
  int compared = 0;
  while (loop.state() == MotionState::Running && compared < 2000) {
    const double source_t = loop.last_snapshot().gait_time_s;
    const auto row = first + static_cast<std::size_t>(std::lround(source_t / kDt));
    REQUIRE(row < recorded->rows.size());
    for (std::size_t n = 0; n < 8; ++n) {
      const double g = loop.goal_deg()[n];
      REQUIRE(std::isfinite(g));
      worst = std::max(worst, std::fabs(g - recorded->rows[row].goal_deg[n]));
    }
    ++compared;
    tick(loop, t, 1);
  }
  INFO("blend " << blend << " ticks, " << compared << " ticks compared, worst " << worst << " deg");
  // Every goal sent after the blend is the one recorded at that time of the run.
  CHECK(worst < 1e-6);
  CHECK(compared + 2 >= static_cast<int>(replay.rows()));
  tick(loop, t, 100);
  CHECK(loop.state() == MotionState::Armed);
}
