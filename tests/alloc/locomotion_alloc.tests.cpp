// The locomotion model's step allocates nothing after construction: on a shipped gait (contacts
// coming and going, the relaxation's active set changing), with bad input mixed in, for 16 and 64
// modules, and its reset reuses the storage.

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "../gait/test_robot.hpp"
#include "counting_allocator.hpp"
#include "snake/config/gait_loader.hpp"
#include "snake/gait/gait_sampler.hpp"
#include "snake/gait/wave_phase.hpp"
#include "snake/kinematics/locomotion.hpp"

using namespace snake;

TEST_CASE("A locomotion step allocates nothing", "[locomotion][alloc]") {
  const std::size_t modules = GENERATE(16u, 64u);
  INFO(modules << " modules");
  const RobotModel robot = testing::test_robot(modules);
  Loaded<GaitSpec> loaded =
      load_gait_file(std::string(SNAKE_SOURCE_DIR) + "/gaits/sidewinding.toml");
  REQUIRE(loaded.ok());
  const GaitSpec& gait = *loaded.value;
  const GaitSampler sampler(robot);
  GaitFrame frame(modules);
  WavePhase phase;
  phase.reset(gait, 0.0);
  sampler.sample(gait, phase, Orientation::Upright, frame);
  LocomotionModel model(robot, locomotion_options(robot), frame.desired_deg);
  WorldSample copy;
  copy.resize(modules);
  std::vector<double> bad(modules, std::numeric_limits<double>::quiet_NaN());
  double checksum = 0.0;

  std::uint64_t allocations = 0;
  {
    testing::CountAllocations counting;
    for (int k = 0; k < 500; ++k) {
      phase.advance(gait, 0.02);
      sampler.sample(gait, phase, Orientation::Upright, frame);
      model.step(
          k % 97 == 5 ? std::span<const double>(bad) : std::span<const double>(frame.desired_deg),
          k % 89 == 3 ? std::numeric_limits<double>::infinity() : 0.02);
      copy = model.sample();  // what the bus hands on: same size, no allocation
      checksum += copy.x_m + copy.joint_torque_nm[1] + copy.normal_share[0];
    }
    model.reset(frame.desired_deg);
    allocations = counting.count();
  }

  CHECK(std::isfinite(checksum));
  CHECK(allocations == 0);
}
