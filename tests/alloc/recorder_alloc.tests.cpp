// The recorder's hand-off from the control thread allocates nothing: record(), record_event(),
// a flight-dump request, and copying a record into one of the same size.

#include <catch2/catch.hpp>

#include <cstdint>

#include "../control/loop_rig.hpp"
#include "../control/recorder_fixtures.hpp"
#include "counting_allocator.hpp"

using namespace snake;
using namespace snake::test;

TEST_CASE("record does not allocate after open", "[alloc][recorder]") {
  TempDir dir;
  RecorderConfig config = config_for(dir.file("run.csv"), 16);
  auto recorder = open_or_fail(config);
  TickRecord r = tick_record(16, 0);
  const ControlEvent e = event_at(0, EventKind::Mark, "a mark");

  std::uint64_t accepted = 0;
  std::uint64_t allocations = 0;
  {
    testing::CountAllocations counting;
    for (std::uint64_t t = 0; t < 1000; ++t) {
      r.tick = t;
      r.goal_deg[t % 16] = static_cast<double>(t);
      if (t % 100 == 0) recorder->record_event(e);
      if (recorder->record(r)) ++accepted;
    }
    recorder->request_flight_dump("allocation check");
    allocations = counting.count();
  }
  CHECK(allocations == 0);
  CHECK(accepted == 1000);
  CHECK(recorder->close() == 1000);
  CHECK(recorder->flight_dumps() == 1);
}

TEST_CASE("Copying a TickRecord into one of the same size does not allocate", "[alloc][recorder]") {
  TickRecord from = tick_record(16, 7, 58);
  TickRecord to;
  to.resize(16, 58);
  std::uint64_t allocations = 0;
  {
    testing::CountAllocations counting;
    to = from;
    allocations = counting.count();
  }
  CHECK(allocations == 0);
  CHECK(to.params.size() == 58);
  CHECK(to.params[2] == 45.0);
  CHECK(to.tick == 7);
}

namespace {

/// Allocations in the ticks up to and including the one a fault latches in (a servo overheats),
/// on simulated servos, with or without a recorder attached.
std::uint64_t fault_tick_allocations(bool with_recorder, std::uint64_t& dumps) {
  TempDir dir;
  LoopRig rig(small_robot(8), {sine_gait("sidewinding", 25.0)});
  RecorderConfig config = config_for("", 8);
  config.flight_dir = dir.path.string();
  config.gait_names = {"sidewinding"};
  config.param_names = {rig.loop.param_paths(0)};
  auto recorder = open_or_fail(config);
  if (with_recorder) rig.loop.set_recorder(recorder.get());
  rig.arm_and_start();
  rig.tick(50);
  rig.bus.chain().servo(6)->set_temperature_c(85.0);  // over the firmware's limit
  std::uint64_t allocations = 0;
  for (int i = 0; i < 5 && rig.loop.state() != MotionState::Fault; ++i) {
    rig.t += LoopRig::kPeriod;
    testing::CountAllocations counting;
    rig.loop.tick(rig.t, LoopRig::kPeriod);
    allocations += counting.count();
  }
  REQUIRE(rig.loop.state() == MotionState::Fault);
  recorder->close();
  dumps = recorder->flight_dumps();
  return allocations;
}

}  // namespace

TEST_CASE("The flight-dump request and its log line add no allocation to the fault's tick",
          "[alloc][recorder]") {
  // SimBus's simulated servos allocate as they like (they stand in for hardware), so the tick is
  // compared with the same tick of the same run without a recorder.
  std::uint64_t dumps_with = 0;
  std::uint64_t dumps_without = 0;
  const std::uint64_t with = fault_tick_allocations(true, dumps_with);
  const std::uint64_t without = fault_tick_allocations(false, dumps_without);
  CHECK(dumps_with == 1);
  CHECK(dumps_without == 0);
  CHECK(with == without);
}
