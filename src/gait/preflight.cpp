// The pre-flight check: one full cycle of a gait sampled on a robot, before it runs.
#include "snake/gait/preflight.hpp"

#include <algorithm>
#include <cmath>

#include "snake/gait/gait_sampler.hpp"

namespace snake {
namespace {

void collect_periods(const GaitSpec& gait, std::vector<double>& periods) {
  auto add = [&](double temporal_deg_s) {
    if (std::abs(temporal_deg_s) > 1e-9) periods.push_back(360.0 / std::abs(temporal_deg_s));
  };
  for (const AxisWave& wave : gait.axes) {
    add(wave.base.temporal_freq_deg_s);
    for (const SineComponent& c : wave.extra) add(c.temporal_freq_deg_s);
  }
  const auto temporal = static_cast<std::size_t>(WaveKey::TemporalFreq);
  for (const Segment& seg : gait.segments) {
    for (const AxisOverride& ov : seg.axes) {
      if (ov.value[temporal]) add(*ov.value[temporal]);
    }
  }
}

bool is_multiple(double x, double period) {
  const double k = x / period;
  return std::abs(k - std::round(k)) < 1e-6;
}

}  // namespace

double gait_cycle_s(const GaitSpec& gait) {
  std::vector<double> periods;
  collect_periods(gait, periods);
  if (periods.empty()) return 0.0;
  const double longest = *std::max_element(periods.begin(), periods.end());
  // The common period, when the frequencies are small integer ratios of each other (slithering's
  // lateral wave at half the vertical frequency); otherwise the longest period stands in for it.
  for (int k = 1; k <= 16; ++k) {
    const double candidate = k * longest;
    if (std::all_of(periods.begin(), periods.end(),
                    [&](double p) { return is_multiple(candidate, p); })) {
      return candidate;
    }
  }
  return longest;
}

PreflightReport preflight(const GaitSpec& gait, const RobotModel& robot, Orientation orientation) {
  PreflightReport report;
  report.max_joint_speed_deg_s = robot.max_joint_speed_deg_s;
  report.cycle_s = gait_cycle_s(gait);

  const std::size_t modules = robot.module_count();
  // 720 samples per shortest period keep the finite-difference speed within 0.01 % of the
  // analytic peak; the cap bounds the cost of incommensurate frequencies.
  std::vector<double> periods;
  collect_periods(gait, periods);
  const double shortest = periods.empty() ? 0.0 : *std::min_element(periods.begin(), periods.end());
  std::size_t samples = 1;
  double dt = 0.0;
  if (report.cycle_s > 0.0) {
    dt = shortest / 720.0;
    samples =
        std::min<std::size_t>(static_cast<std::size_t>(std::ceil(report.cycle_s / dt)), 200000);
    dt = report.cycle_s / static_cast<double>(samples);
  }
  report.samples = samples;

  GaitSampler sampler(robot);
  WavePhase phase;
  phase.reset(gait);
  GaitFrame frame(modules);
  GaitFrame previous(modules);
  std::vector<std::size_t> clamped_samples(modules, 0);
  std::vector<PreflightReport::ClampedJoint> worst(modules);

  // One extra sample closes the cycle so the last interval's speed counts too.
  for (std::size_t i = 0; i <= samples; ++i) {
    // Played as the tick plays it: the phase advanced step by step.
    if (i > 0) phase.advance(gait, dt);
    sampler.sample(gait, phase, orientation, frame);
    for (std::size_t n = 0; n < modules; ++n) {
      if (i < samples && frame.clamped[n]) {
        ++clamped_samples[n];
        const double over = std::abs(frame.raw_deg[n] - frame.desired_deg[n]);
        const double worst_over = std::abs(worst[n].worst_raw_deg - worst[n].limit_deg);
        if (clamped_samples[n] == 1 || over > worst_over) {
          worst[n] = {n, frame.raw_deg[n], frame.desired_deg[n], 0.0};
        }
      }
      if (i > 0 && dt > 0.0) {
        const double speed = std::abs(frame.desired_deg[n] - previous.desired_deg[n]) / dt;
        if (speed > report.peak_speed_deg_s) {
          report.peak_speed_deg_s = speed;
          report.peak_speed_module = n;
        }
      }
    }
    std::swap(frame, previous);
  }
  for (std::size_t n = 0; n < modules; ++n) {
    if (clamped_samples[n] == 0) continue;
    worst[n].fraction_clamped =
        static_cast<double>(clamped_samples[n]) / static_cast<double>(samples);
    report.clamped.push_back(worst[n]);
  }
  return report;
}

}  // namespace snake
