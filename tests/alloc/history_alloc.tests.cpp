// The UI thread's ServoHistory::add allocates nothing once its rings are sized by the first add:
// the sparklines, the trail and the strip charts' rings, also across a restart and clear().

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>

#include "counting_allocator.hpp"
#include "snake/view/console_view.hpp"

using namespace snake;

namespace {

LoopSnapshot snapshot_of(std::size_t modules, std::size_t params) {
  LoopSnapshot s;
  s.param_value.assign(params, 1.0);
  s.param_target.assign(params, 1.0);
  s.param_count = params;
  s.desired_deg.assign(modules, 0.0);
  s.goal_deg.assign(modules, 0.0);
  s.feedback.assign(modules, ServoFeedback{});
  for (ServoFeedback& f : s.feedback) f.stale = false;
  s.world.resize(modules);
  s.world.valid = true;
  return s;
}

}  // namespace

TEST_CASE("ServoHistory::add does not allocate after the first add", "[alloc][view]") {
  ServoHistory h(16);
  LoopSnapshot s = snapshot_of(16, 20);
  h.add(s);  // sizes the plot rings
  std::uint64_t allocations = 0;
  {
    testing::CountAllocations counting;
    // Five minutes at 100 Hz: every ring wraps many times; a new run half-way (the clock goes
    // back), a replay's clear() after it.
    for (int k = 1; k < 30000; ++k) {
      const int run = k < 15000 ? k : k - 15000;
      s.t_s = run * 0.01;
      s.world.t_s = s.t_s;
      s.world.x_m = 0.001 * run;
      s.late_s = 0.0001 * (k % 7);
      s.gait = static_cast<std::size_t>(k / 5000 % 2);
      for (std::size_t n = 0; n < 16; ++n) {
        s.desired_deg[n] = 30.0 * std::sin(0.01 * k + static_cast<double>(n));
        s.goal_deg[n] = s.desired_deg[n];
        s.feedback[n].position_deg = s.desired_deg[n] - 0.5;
        s.feedback[n].stale = k % 97 == 0;
      }
      if (k == 20000) h.clear();
      h.add(s);
    }
    allocations = counting.count();
  }
  CHECK(allocations == 0);
  CHECK(h.plot_samples(PlotSeries::Present, 3, 0.0, 1000.0).size() > 1000);
}
