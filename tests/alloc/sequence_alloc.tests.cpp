// A sequence's tick work allocates nothing: stepping through keyframe and gait phases, the gates,
// status, and parameter changes with their re-plans (at a boundary and at once).

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <vector>

#include "../gait/sequence_fixtures.hpp"
#include "counting_allocator.hpp"
#include "snake/gait/sequence_player.hpp"

using namespace snake;
using namespace snake::testing;

TEST_CASE("Playing a sequence, its gates and re-plans allocate nothing", "[sequence][alloc]") {
  const RobotModel robot = test_robot(16);
  const std::vector<std::string> names{"h"};
  SequenceParam h{"h", 20.0, {10.0, 40.0, 1.0}};
  const SequenceSpec spec = sequence(
      {keyframe_phase("lift",
                      {key(all(0, 16), 1),
                       key_expr(std::vector<std::string>(16, "h + asin(h / 50)"), names, 0.2),
                       key(all(-30, 16), 0.5, 0.3)},
                      Interpolation::Smooth, true),
       gait_phase("crawl", slow_wave(), GaitPhaseEnd::Time, 1.0),
       keyframe_phase(
           "reach",
           {key_expr(std::vector<std::string>(16, "2 * h"), names, 0.1), key(all(10, 16), 0.5)},
           Interpolation::Linear),
       gait_phase("cross", slow_wave(), GaitPhaseEnd::Operator, 0.0)},
      true, {h}, 16);
  SequencePlayer player(robot, spec);
  std::vector<double> pose(16);
  double checksum = 0.0;
  std::array<int, 6> seen{};  // per SequenceMode: the run went through every kind of stage
  int gait_ticks = 0;

  std::uint64_t allocations = 0;
  {
    CountAllocations counting;
    for (int tick = 0; tick < 20000; ++tick) {
      player.step(0.002, tick % 3 ? Orientation::Upright : Orientation::OnSide, 0.9, pose);
      const SequenceStatus s = player.status();
      ++seen[static_cast<std::size_t>(s.mode)];
      if (s.gait_phase) ++gait_ticks;
      if (tick == 100) player.set_param(0, 25.0);        // mid-phase: waits for the boundary
      if (tick == 150) player.gate(SequenceGate::Back);  // back along the move
      if (s.mode == SequenceMode::Waiting) {
        if (tick % 7 == 0) player.set_param(0, 15.0 + static_cast<double>(tick % 20));  // at once
        player.gate(SequenceGate::Next);
      }
      if (s.gait_phase && s.phase_left_s < 0.0 && tick % 500 == 0) player.gate(SequenceGate::Next);
      if (tick % 1000 == 10) player.gate(SequenceGate::Pause);
      if (tick % 1000 == 20) {
        player.set_param(0, 40.0);  // while paused: applied at once, re-planned in the tick
        player.gate(SequenceGate::Pause);
      }
      checksum += pose[3] + s.progress + player.time_s();
    }
    player.restart();
    allocations = counting.count();
  }

  CHECK(std::isfinite(checksum));
  for (SequenceMode m : {SequenceMode::Moving, SequenceMode::Holding, SequenceMode::Waiting,
                         SequenceMode::Paused, SequenceMode::Backing}) {
    CHECK(seen[static_cast<std::size_t>(m)] > 0);
  }
  CHECK(gait_ticks > 0);
  CHECK(allocations == 0);
  CHECK(player.time_s() == 0.0);
}
