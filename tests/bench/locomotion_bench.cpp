// Cost of one step of the dry run's locomotion model (kinematics/locomotion.hpp).
//
// Robots of 16 and 64 modules (even modules vertical, the shipped profile's shape) run the shipped
// sidewinding gait, fed the sampler's ideal angles: one gait cycle (2 s at 50 Hz, 100 frames) is
// sampled before the clock starts and replayed, so only the model's step is timed. Prints the
// nanoseconds per step (best of 5 runs) and the real-time factor at 50 Hz stepping: simulated
// seconds per wall second (issue 12 asks for at least 500 for 16 modules). scripts/bench adds
// instructions per step from callgrind (--callgrind mode).
//
// Usage: locomotion_bench [STEPS [MODULES...]]   STEPS per run (default 5000)
//        locomotion_bench --callgrind MODULES STEPS
//          one run of STEPS steps after construction; scripts/bench takes the difference of two
//          step counts, so that start-up (loading the gait, sampling the cycle) cancels.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "snake/config/gait_loader.hpp"
#include "snake/gait/gait_sampler.hpp"
#include "snake/gait/wave_phase.hpp"
#include "snake/kinematics/locomotion.hpp"

using namespace snake;
using Clock = std::chrono::steady_clock;

namespace {

constexpr double kStepS = 0.02;  ///< 50 Hz
constexpr int kCycleFrames = 100;
constexpr int kRuns = 5;

RobotModel robot_of(std::size_t modules) {
  RobotModel robot;
  robot.name = "bench";
  for (std::size_t n = 0; n < modules; ++n) {
    robot.modules.push_back(ModuleSpec{static_cast<int>(n + 1), 0.0, 1, -90.0, 90.0});
  }
  return robot;
}

/// One cycle of the gait's ideal angles, frame after frame.
std::vector<std::vector<double>> cycle(const RobotModel& robot, const GaitSpec& gait) {
  const GaitSampler sampler(robot);
  GaitFrame frame(robot.module_count());
  WavePhase phase;
  phase.reset(gait, 0.0);
  std::vector<std::vector<double>> frames;
  for (int k = 0; k < kCycleFrames; ++k) {
    sampler.sample(gait, phase, Orientation::Upright, frame);
    frames.push_back(frame.desired_deg);
    phase.advance(gait, kStepS);
  }
  return frames;
}

/// Steps `model` `steps` times through `frames`; returns a checksum so nothing is optimised out.
double run(LocomotionModel& model, const std::vector<std::vector<double>>& frames, long steps) {
  double checksum = 0.0;
  for (long k = 0; k < steps; ++k) {
    model.step(frames[static_cast<std::size_t>(k % kCycleFrames)], kStepS);
    checksum += model.sample().joint_torque_nm[1];
  }
  return checksum;
}

bool load_sidewinding(GaitSpec& out) {
  Loaded<GaitSpec> g = load_gait_file(std::string(SNAKE_SOURCE_DIR) + "/gaits/sidewinding.toml");
  if (!g.ok()) {
    for (const Diagnostic& d : g.diagnostics)
      std::fprintf(stderr, "%s\n", format_diagnostic(d).c_str());
    return false;
  }
  out = *g.value;
  return true;
}

int callgrind_mode(int argc, char** argv, const GaitSpec& gait) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: locomotion_bench --callgrind MODULES STEPS\n");
    return 2;
  }
  const RobotModel robot = robot_of(static_cast<std::size_t>(std::atol(argv[2])));
  const long steps = std::atol(argv[3]);
  if (robot.module_count() == 0 || steps <= 0) return 2;
  const std::vector<std::vector<double>> frames = cycle(robot, gait);
  LocomotionModel model(robot, locomotion_options(robot), frames[0]);
  const double checksum = run(model, frames, steps);
  std::printf("checksum %g\n", checksum);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  GaitSpec gait;
  if (!load_sidewinding(gait)) return 1;
  if (argc > 1 && std::strcmp(argv[1], "--callgrind") == 0) return callgrind_mode(argc, argv, gait);

  const long steps = argc > 1 ? std::max(1L, std::atol(argv[1])) : 5000;
  std::vector<std::size_t> sizes;
  for (int i = 2; i < argc; ++i) sizes.push_back(static_cast<std::size_t>(std::atol(argv[i])));
  if (sizes.empty()) sizes = {16, 64};

  std::printf("sidewinding, ideal angles, %ld steps per run at %.0f Hz (best of %d runs)\n", steps,
              1.0 / kStepS, kRuns);
  std::printf("%8s %12s %22s %14s %14s\n", "modules", "ns/step", "real-time factor 50Hz",
              "dx m/cycle", "dy m/cycle");
  for (std::size_t modules : sizes) {
    if (modules == 0) continue;
    const RobotModel robot = robot_of(modules);
    const std::vector<std::vector<double>> frames = cycle(robot, gait);
    double best_ns = 1e300;
    double checksum = 0.0;
    double dx = 0.0;
    double dy = 0.0;
    for (int r = 0; r < kRuns; ++r) {
      LocomotionModel model(robot, locomotion_options(robot), frames[0]);
      const Clock::time_point start = Clock::now();
      checksum += run(model, frames, steps);
      const double ns = std::chrono::duration<double, std::nano>(Clock::now() - start).count() /
                        static_cast<double>(steps);
      best_ns = std::min(best_ns, ns);
      const double cycles = static_cast<double>(steps) / kCycleFrames;
      dx = model.sample().x_m / cycles;
      dy = model.sample().y_m / cycles;
    }
    // Simulated seconds per wall second when stepping at 50 Hz.
    const double factor = kStepS * 1e9 / best_ns;
    std::printf("%8zu %12.0f %22.0f %14.4f %14.4f\n", modules, best_ns, factor, dx, dy);
    if (!(checksum == checksum)) std::printf("(non-finite checksum)\n");
  }
  return 0;
}
