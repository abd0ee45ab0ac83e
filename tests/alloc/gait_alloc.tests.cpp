// The gait engine's tick work allocates nothing: advancing the phases, sampling, the edit-rate
// bounds, with live edits, on a gait that uses every feature of the engine.

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "../gait/test_robot.hpp"
#include "counting_allocator.hpp"
#include "snake/gait/edit_rate.hpp"
#include "snake/gait/gait_params.hpp"
#include "snake/gait/gait_sampler.hpp"
#include "snake/gait/wave_phase.hpp"

using namespace snake;

namespace {

/// Everything the engine offers: two components, two segments (one with its own frequency), a bend.
GaitSpec everything() {
  GaitSpec g = testing::two_axis_gait({29, 45, 180, 0}, {29, 45, 180, 45});
  g.axis(Axis::Lateral).amplitude_scale_head = 0.4;
  g.axis(Axis::Vertical).extra.push_back({5, 135, 540, 0});
  Segment front;
  front.name = "front";
  front.to_fraction = 0.3;
  front.axes[1].value[static_cast<std::size_t>(WaveKey::Offset)] = 10.0;
  front.axes[0].value[static_cast<std::size_t>(WaveKey::TemporalFreq)] = 90.0;
  Segment rear;
  rear.name = "rear";
  rear.from_fraction = 0.5;
  rear.axes[1].negate[static_cast<std::size_t>(WaveKey::Phase)] = true;
  g.segments = {front, rear};
  g.corner_bend = CornerBend{60.0, 1.0, 1.25, true};
  return g;
}

}  // namespace

TEST_CASE("Sampling and advancing the phase allocate nothing", "[gait][alloc]") {
  const RobotModel robot = testing::test_robot(64);
  GaitSpec gait = everything();
  const GaitSampler sampler(robot);
  GaitFrame frame(64);
  WavePhase phase;
  phase.reset(gait, 12.5);  // sizing allocates: outside the counted stretch
  std::vector<std::string> paths;
  for (const ParamRef& p : gait_params(gait)) paths.push_back(p.path);
  double checksum = 0.0;

  std::uint64_t allocations = 0;
  {
    testing::CountAllocations counting;
    for (int tick = 0; tick < 1000; ++tick) {
      gait.axis(Axis::Lateral).base.temporal_freq_deg_s = 180.0 + 0.02 * tick;  // a live edit
      phase.advance(gait, tick < 500 ? 0.01 : -0.01);
      sampler.sample(gait, phase, tick % 2 ? Orientation::OnSide : Orientation::Upright, frame,
                     0.9);
      checksum += frame.desired_deg[63] + sampler.raw_angle(gait, 5, phase, Orientation::Upright);
      for (const std::string& p : paths) checksum += max_edit_rate(gait, p, robot, 240.0);
      checksum += peak_joint_speed_deg_s(gait, robot) + phase.head_phase_deg();
      checksum += clamp_to_range(checksum, ParamRange{-1e9, 1e9, 1.0});
    }
    phase.reset(gait, 3.0);  // a reset for a gait of the same shape reuses the storage
    allocations = counting.count();
  }

  CHECK(std::isfinite(checksum));
  CHECK(allocations == 0);
}
