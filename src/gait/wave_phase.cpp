// The gait's integrated wave phases: one accumulator per sine component, advanced by gait time.
#include "snake/gait/wave_phase.hpp"

#include <algorithm>
#include <cmath>

#include "wave_terms.hpp"

namespace snake {
namespace {

using gait_detail::override_for;
using gait_detail::slot_count;

constexpr std::array<Axis, 2> kAxes = {Axis::Vertical, Axis::Lateral};

/// The temporal frequency of component `c` of `axis` in segment `slot`: a segment may set or
/// negate the base sine's, never an extra component's.
double temporal_deg_s(const GaitSpec& gait, std::size_t slot, Axis axis, std::size_t c) {
  const AxisWave& wave = gait.axis(axis);
  if (c > 0) return wave.extra[c - 1].temporal_freq_deg_s;
  double omega = wave.base.temporal_freq_deg_s;
  if (const AxisOverride* ov = override_for(gait, slot, axis)) {
    const auto k = static_cast<std::size_t>(WaveKey::TemporalFreq);
    if (ov->value[k]) omega = *ov->value[k];
    if (ov->negate[k]) omega = -omega;
  }
  return omega;
}

}  // namespace

void WavePhase::reset(const GaitSpec& gait, double time_s) {
  if (!std::isfinite(time_s)) time_s = 0.0;  // a phase is never NaN
  slots_ = slot_count(gait);
  for (Axis a : kAxes) components_[static_cast<std::size_t>(a)] = 1 + gait.axis(a).extra.size();
  phases_.assign(slots_ * stride(), 0.0);
  std::size_t i = 0;
  for (std::size_t slot = 0; slot < slots_; ++slot) {
    for (Axis a : kAxes) {
      for (std::size_t c = 0; c < components_[static_cast<std::size_t>(a)]; ++c) {
        // Not wrapped: exactly the time-based equation's omega * t, so that playback at constant
        // frequencies reproduces it bit for bit.
        phases_[i++] = temporal_deg_s(gait, slot, a, c) * time_s;
      }
    }
  }
  const double cycles = gait_detail::corner_temporal_deg_s(gait) * time_s / 360.0;
  corner_travel_modules_ = gait.corner_bend ? gait.corner_bend->modules_per_cycle * cycles : 0.0;
  time_s_ = time_s;
}

void WavePhase::advance(const GaitSpec& gait, double gait_dt_s) {
  if (!std::isfinite(gait_dt_s) || gait_dt_s == 0.0) return;
  // fmod is exact, so wrapping adds no error of its own; it runs about once a turn.
  auto step = [](double& p, double delta) {
    const double next = p + delta;
    p = std::abs(next) < kWrapDeg ? next : std::fmod(next, 360.0);
  };
  // A gait that does not fit advances the components both share; the sampler reads 0 for the rest.
  const std::size_t slots = std::min(slots_, slot_count(gait));
  for (Axis a : kAxes) {
    const std::size_t ai = static_cast<std::size_t>(a);
    const std::vector<SineComponent>& extra = gait.axis(a).extra;
    const std::size_t held = std::min(components_[ai], 1 + extra.size());
    double* row = phases_.data() + (ai == 0 ? 0 : components_[0]);
    for (std::size_t slot = 0; slot < slots; ++slot, row += stride()) {
      step(row[0], temporal_deg_s(gait, slot, a, 0) * gait_dt_s);
      for (std::size_t c = 1; c < held; ++c) {
        step(row[c], extra[c - 1].temporal_freq_deg_s * gait_dt_s);
      }
    }
  }
  if (gait.corner_bend) {
    const double cycles = gait_detail::corner_temporal_deg_s(gait) * gait_dt_s / 360.0;
    corner_travel_modules_ += gait.corner_bend->modules_per_cycle * cycles;
  }
  time_s_ += gait_dt_s;
}

double WavePhase::head_phase_deg() const {
  const double p = std::fmod(phase_deg(0, Axis::Vertical, 0), 360.0);
  const double wrapped = p < 0.0 ? p + 360.0 : p;
  return wrapped >= 360.0 ? 0.0 : wrapped;  // -1e-17 + 360 rounds to 360
}

bool WavePhase::fits(const GaitSpec& gait) const {
  return slots_ == slot_count(gait) &&
         components_[0] == 1 + gait.axis(Axis::Vertical).extra.size() &&
         components_[1] == 1 + gait.axis(Axis::Lateral).extra.size();
}

}  // namespace snake
