#include "headless_run.hpp"

#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "snake/bus/protocol.hpp"
#include "snake/control/limiter.hpp"
#include "snake/gait/gait_clock.hpp"
#include "snake/gait/gait_sampler.hpp"

namespace snake::app {
namespace {

/// CSV writer: one row per tick; a column per module and quantity, grouped by quantity. Readings
/// of a servo that did not answer are left empty (NaN to pandas), never written as zeros.
class FrameRecorder {
 public:
  FrameRecorder(std::FILE* file, std::size_t modules) : file_(file) {
    std::string header = "t_s,tick,state,gait";
    for (const char* column :
         {"desired_deg", "goal_deg", "present_deg", "current_ma", "temperature_c", "error"}) {
      for (std::size_t n = 0; n < modules; ++n) header += fmt::format(",{}_{}", column, n);
    }
    std::fputs(header.c_str(), file_);
    std::fputc('\n', file_);
  }

  void write(double t_s, std::size_t tick, const char* state, const std::string& gait,
             const GaitFrame& frame, std::span<const double> goal,
             std::span<const ServoFeedback> feedback) {
    line_.clear();
    auto out = std::back_inserter(line_);
    fmt::format_to(out, "{:.6f},{},{},{}", t_s, tick, state, gait);
    for (double d : frame.desired_deg) fmt::format_to(out, ",{:.4f}", d);
    for (double g : goal) fmt::format_to(out, ",{:.4f}", g);
    auto reading = [&](auto field, const char* format) {
      for (const ServoFeedback& f : feedback) {
        if (f.stale) {
          line_ += ',';
        } else {
          line_ += ',';
          fmt::format_to(out, fmt::runtime(format), field(f));
        }
      }
    };
    reading([](const ServoFeedback& f) { return f.position_deg; }, "{:.4f}");
    reading([](const ServoFeedback& f) { return f.current_ma; }, "{:.1f}");
    reading([](const ServoFeedback& f) { return f.temperature_c; }, "{:.1f}");
    for (const ServoFeedback& f : feedback) fmt::format_to(out, ",{}", f.hardware_error);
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

void print_scan(const ScanReport& report) {
  for (const ScanReport::Finding& f : report.findings) {
    const char* level = f.level == ScanReport::Finding::Level::Error     ? "error"
                        : f.level == ScanReport::Finding::Level::Warning ? "warning"
                                                                         : "info";
    fmt::print(stderr, "bus: {}: {}\n", level, f.message);
  }
}

}  // namespace

int run_headless(const RobotModel& robot, const GaitSpec& gait, ServoBus& bus,
                 const HeadlessRunConfig& config) {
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
  auto finish = [&](int status) {
    if (file != nullptr && std::fclose(file) != 0 && status == 0) {
      fmt::print(stderr, "snake-console: error: writing recording '{}' failed\n", *config.record);
      return 1;
    }
    return status;
  };

  const ScanReport scan = bus.open();
  print_scan(scan);
  if (scan.servos_found == 0) {
    fmt::print(stderr, "snake-console: error: no servo answered on {}\n", bus.describe());
    return finish(1);
  }
  if (!scan.all_found()) {
    fmt::print(stderr, "snake-console: error: {} of {} servos missing; not moving\n",
               scan.servos_expected - scan.servos_found, scan.servos_expected);
    return finish(1);
  }
  if (BusResult r = bus.configure(); !r.ok()) {
    fmt::print(stderr, "snake-console: error: configuring the servos: {}\n", r.message);
    return finish(1);
  }

  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  // Simulated servos follow the ticks' own clock, so a dry run is the same whether it keeps real
  // time or not; real servos are stamped with real elapsed time.
  auto now_s = [&](std::size_t tick, double period_s) {
    return bus.simulated() ? static_cast<double>(tick) * period_s
                           : std::chrono::duration<double>(Clock::now() - start).count();
  };
  const double period_s = 1.0 / config.rate_hz;

  // Arm: torque on holding the present pose (the bus sets goal = present first).
  if (BusResult r = bus.set_torque(true); !r.ok()) {
    fmt::print(stderr, "snake-console: error: arming: {}\n", r.message);
    return finish(1);
  }
  std::vector<double> pose(robot.module_count());
  for (std::size_t n = 0; n < pose.size(); ++n) pose[n] = bus.feedback()[n].position_deg;
  Limiter limiter(robot);
  limiter.reset(pose);

  const auto ticks = static_cast<std::size_t>(std::llround(config.duration_s * config.rate_hz));
  const auto print_every =
      config.print_every_s
          ? std::max<std::size_t>(
                1, static_cast<std::size_t>(std::llround(*config.print_every_s * config.rate_hz)))
          : 0;
  GaitSampler sampler(robot);
  GaitFrame frame(robot.module_count());
  GaitClock clock;
  std::size_t clamp_ticks = 0, partial_reads = 0;
  int status = 0;
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s));
  for (std::size_t tick = 0; tick < ticks; ++tick) {
    if (!config.fast) std::this_thread::sleep_until(start + period * static_cast<long>(tick));
    const double t_s = static_cast<double>(tick) * period_s;
    const BusResult read = bus.read_feedback(now_s(tick, period_s));
    if (read.status == BusStatus::Fault) {
      fmt::print(stderr, "snake-console: error: bus fault at t = {:.3f} s: {}\n", t_s,
                 read.message);
      status = 1;
      break;
    }
    partial_reads += read.ok() ? 0 : 1;
    sampler.sample(gait, clock.time_s(), config.orientation, frame);
    limiter.step(frame.desired_deg, tick == 0 ? 0.0 : period_s);
    clamp_ticks += (frame.clamp_count > 0 || limiter.clamp_count() > 0) ? 1 : 0;
    if (BusResult w = bus.write_goals(limiter.goal_deg()); w.status == BusStatus::Fault) {
      fmt::print(stderr, "snake-console: error: bus fault at t = {:.3f} s: {}\n", t_s, w.message);
      status = 1;
      break;
    }
    if (recorder) {
      recorder->write(t_s, tick, "running", gait.name, frame, limiter.goal_deg(), bus.feedback());
    }
    if (print_every != 0 && tick % print_every == 0) {
      print_angles(t_s, robot, config.orientation, frame);
    }
    clock.advance(period_s);
  }
  // Disarm: the last goal is held until torque goes off.
  if (status == 0) bus.set_torque(false);
  bus.close();

  fmt::print(stderr, "{}: {} ticks at {:g} Hz on {}{}{}{}\n", gait.name, ticks, config.rate_hz,
             bus.describe(),
             clamp_ticks ? fmt::format(", limits clamped in {} ticks", clamp_ticks) : "",
             partial_reads ? fmt::format(", {} ticks with missing replies", partial_reads) : "",
             config.record ? fmt::format(", recorded to {}", *config.record) : "");
  return finish(status);
}

}  // namespace snake::app
