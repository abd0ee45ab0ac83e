// The recorder's hand-off from the control thread allocates nothing: record(), record_event(),
// a flight-dump request, and copying a record into one of the same size.

#include <catch2/catch.hpp>

#include <cstdint>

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
