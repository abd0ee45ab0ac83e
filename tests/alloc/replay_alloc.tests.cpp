// A recorded run replayed as a motion source allocates nothing in the tick: stepping forward,
// backwards, held by a blend, past its end, and its restart.

#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "../gait/test_robot.hpp"
#include "counting_allocator.hpp"
#include "snake/replay/replay_motion.hpp"

using namespace snake;

TEST_CASE("Stepping a replayed recording allocates nothing", "[replay][alloc]") {
  const RobotModel robot = testing::test_robot(16);
  Recording recording;
  recording.path = "run.csv";
  recording.modules = 16;
  for (int i = 0; i < 2000; ++i) {
    TickRecord row;
    row.resize(16, 0);
    row.t_s = 0.01 * i;
    row.state = i < 10 ? MotionState::Armed : MotionState::Running;
    for (std::size_t m = 0; m < 16; ++m) {
      row.goal_deg[m] =
          i % 97 == 0 ? std::nan("") : 30.0 * std::sin(0.01 * i + 0.3 * static_cast<double>(m));
    }
    recording.rows.push_back(std::move(row));
  }
  std::string error;
  const std::unique_ptr<RecordingMotion> replay = make_recording_motion(recording, robot, error);
  INFO(error);
  REQUIRE(replay != nullptr);
  std::vector<double> out(16);
  double checksum = 0.0;

  std::uint64_t allocations = 0;
  {
    testing::CountAllocations counting;
    for (int tick = 0; tick < 30000; ++tick) {
      MotionStep step;
      step.wall_dt_s = 0.002;
      step.source_dt_s = tick % 5000 < 4000 ? 0.002 : -0.003;  // gait.reverse now and then
      step.blending_in = tick % 3000 < 100;
      replay->step(step, out);
      checksum +=
          out[7] + replay->phase_deg() + replay->time_s() + replay->peak_joint_speed_deg_s();
      if (replay->finished() && tick % 7 == 0) replay->restart();
      replay->sample(0.001 * tick, out);
      checksum += out[3];
    }
    allocations = counting.count();
  }

  CHECK(std::isfinite(checksum));
  CHECK(allocations == 0);
}
