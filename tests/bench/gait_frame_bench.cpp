// Cost of computing one gait frame (every module's joint angle at one instant) for robots of 16,
// 64 and 256 modules: the tick's gait work, advancing the wave phases by one 10 ms step and
// sampling. Prints one line per case: nanoseconds per frame (best of several runs, the
// least disturbed by other load) and per module. scripts/bench also counts instructions with
// callgrind, which are repeatable on a noisy machine where seconds are not.
//
// Usage: gait_frame_bench [FRAMES] [all|sidewinding|everything] [MODULES...]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "snake/gait/gait_sampler.hpp"

using namespace snake;

namespace {

RobotModel robot_of(std::size_t modules) {
  RobotModel robot;
  robot.name = "bench";
  for (std::size_t n = 0; n < modules; ++n) {
    robot.modules.push_back(ModuleSpec{static_cast<int>(n % 253), 0.0, 1, -90.0, 90.0});
  }
  return robot;
}

/// The paper's sidewinding: one sine per axis.
GaitSpec sidewinding() {
  GaitSpec g;
  g.name = "sidewinding";
  g.axis(Axis::Vertical).base = {29, 45, 180, 0};
  g.axis(Axis::Lateral).base = {29, 45, 180, 45};
  return g;
}

/// Everything the engine offers at once: profiles, a second component, two segments, a bend.
GaitSpec everything() {
  GaitSpec g = sidewinding();
  g.name = "everything";
  g.axis(Axis::Lateral).amplitude_scale_head = 0.4;
  g.axis(Axis::Vertical).extra.push_back({5, 135, 540, 0});
  Segment front;
  front.name = "front";
  front.to_fraction = 0.3;
  front.axes[1].value[static_cast<std::size_t>(WaveKey::Offset)] = 10.0;
  front.axes[0].value[static_cast<std::size_t>(WaveKey::TemporalFreq)] = 90.0;  // its own phase
  Segment rear;
  rear.name = "rear";
  rear.from_fraction = 0.5;
  rear.axes[1].negate[static_cast<std::size_t>(WaveKey::Phase)] = true;
  g.segments = {front, rear};
  g.corner_bend = CornerBend{60.0, 1.0, 1.25, true};
  return g;
}

double checksum = 0.0;  // keeps the compiler from dropping the work

double ns_per_frame(const GaitSpec& gait, const RobotModel& robot, long frames) {
  const GaitSampler sampler(robot);
  GaitFrame frame(robot.module_count());
  WavePhase phase;
  phase.reset(gait);
  double best = 1e300;
  for (int run = 0; run < 5; ++run) {
    const auto start = std::chrono::steady_clock::now();
    for (long i = 0; i < frames; ++i) {
      phase.advance(gait, 0.01);
      sampler.sample(gait, phase, Orientation::Upright, frame);
      checksum += frame.desired_deg[0];
    }
    const auto end = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double, std::nano>(end - start).count() /
                              static_cast<double>(frames));
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const long frames = argc > 1 ? std::atol(argv[1]) : 20000;
  const std::string which = argc > 2 ? argv[2] : "all";
  std::vector<std::size_t> sizes;
  for (int i = 3; i < argc; ++i) sizes.push_back(static_cast<std::size_t>(std::atol(argv[i])));
  if (sizes.empty()) sizes = {16, 64, 256};

  std::printf("%-12s %8s %14s %16s %12s\n", "gait", "modules", "ns/frame", "ns/module", "x 16");
  for (const GaitSpec& gait : {sidewinding(), everything()}) {
    if (which != "all" && which != gait.name) continue;
    double base = 0.0;
    for (std::size_t modules : sizes) {
      const double ns = ns_per_frame(gait, robot_of(modules), frames);
      if (base == 0.0) base = ns;
      std::printf("%-12s %8zu %14.1f %16.2f %12.2f\n", gait.name.c_str(), modules, ns,
                  ns / static_cast<double>(modules), ns / base);
    }
  }
  std::fprintf(stderr, "(checksum %g)\n", checksum);
  return 0;
}
