#include "headless_run.hpp"

#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "snake/gait/gait_clock.hpp"
#include "snake/gait/gait_sampler.hpp"

namespace snake::app {
namespace {

/// CSV writer: the header names a column per module; every row is one tick.
class FrameRecorder {
 public:
  FrameRecorder(std::FILE* file, std::size_t modules) : file_(file) {
    std::string header = "t_s,tick,state,gait";
    for (std::size_t n = 0; n < modules; ++n) header += fmt::format(",desired_deg_{}", n);
    std::fputs(header.c_str(), file_);
    std::fputc('\n', file_);
  }

  void write(double t_s, std::size_t tick, const char* state, const std::string& gait,
             const GaitFrame& frame) {
    line_.clear();
    fmt::format_to(std::back_inserter(line_), "{:.6f},{},{},{}", t_s, tick, state, gait);
    for (double d : frame.desired_deg) fmt::format_to(std::back_inserter(line_), ",{:.4f}", d);
    line_ += '\n';
    std::fwrite(line_.data(), 1, line_.size(), file_);
  }

 private:
  std::FILE* file_;
  std::string line_;
};

void print_angles(double t_s, const RobotModel& robot, Orientation orientation,
                  const GaitFrame& frame) {
  std::string line = fmt::format("t={:5.2f} s ", t_s);
  for (std::size_t n = 0; n < frame.desired_deg.size(); ++n) {
    // Rounded first so that -0.3 prints as 0, not -0.
    const double shown = std::round(frame.desired_deg[n]) + 0.0;
    line += fmt::format(" {}{:+4.0f}", axis_letter(robot.axis_of(n, orientation)),
                        shown == 0.0 ? 0.0 : shown);
  }
  fmt::print("{}\n", line);
  std::fflush(stdout);
}

}  // namespace

int run_headless(const RobotModel& robot, const GaitSpec& gait, const HeadlessRunConfig& config) {
  std::FILE* file = nullptr;
  if (config.record) {
    file = std::fopen(config.record->c_str(), "w");
    if (file == nullptr) {
      fmt::print(stderr, "snake-console: error: cannot write recording '{}'\n", *config.record);
      return 1;
    }
  }
  std::optional<FrameRecorder> recorder;
  if (file != nullptr) recorder.emplace(file, robot.module_count());

  const double period_s = 1.0 / config.rate_hz;
  const auto ticks = static_cast<std::size_t>(std::llround(config.duration_s * config.rate_hz));
  const auto print_every =
      config.print_every_s
          ? std::max<std::size_t>(
                1, static_cast<std::size_t>(std::llround(*config.print_every_s * config.rate_hz)))
          : 0;

  GaitSampler sampler(robot);
  GaitFrame frame(robot.module_count());
  GaitClock clock;
  std::size_t clamp_ticks = 0;

  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s));
  for (std::size_t tick = 0; tick < ticks; ++tick) {
    if (!config.fast) std::this_thread::sleep_until(start + period * static_cast<long>(tick));
    const double t_s = static_cast<double>(tick) * period_s;
    sampler.sample(gait, clock.time_s(), config.orientation, frame);
    clamp_ticks += frame.clamp_count > 0 ? 1 : 0;
    if (recorder) recorder->write(t_s, tick, "running", gait.name, frame);
    if (print_every != 0 && tick % print_every == 0)
      print_angles(t_s, robot, config.orientation, frame);
    clock.advance(period_s);
  }

  if (file != nullptr && std::fclose(file) != 0) {
    fmt::print(stderr, "snake-console: error: writing recording '{}' failed\n", *config.record);
    return 1;
  }
  fmt::print(stderr, "{}: {} ticks at {:g} Hz, {:g} s of gait time{}{}\n", gait.name, ticks,
             config.rate_hz, static_cast<double>(ticks) * period_s,
             clamp_ticks ? fmt::format(", joint limits clamped in {} ticks", clamp_ticks) : "",
             config.record ? fmt::format(", recorded to {}", *config.record) : "");
  return 0;
}

}  // namespace snake::app
