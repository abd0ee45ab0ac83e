#include "snake/gait/gait_sampler.hpp"

#include <algorithm>
#include <cmath>

#include "snake/core/angles.hpp"

namespace snake {
namespace {

/// The scalar keys of one axis wave after a segment's overrides and negations.
using WaveValues = std::array<double, kWaveKeyCount>;

double value(const WaveValues& v, WaveKey key) {
  return v[static_cast<std::size_t>(key)];
}

WaveValues effective_values(const AxisWave& base, const AxisOverride* ov) {
  WaveValues v{};
  for (std::size_t k = 0; k < kWaveKeyCount; ++k) {
    v[k] = base.field(static_cast<WaveKey>(k));
    if (ov == nullptr) continue;
    if (ov->value[k]) v[k] = *ov->value[k];
    if (ov->negate[k]) v[k] = -v[k];
  }
  return v;
}

double lerp(double a, double b, double s) {
  return a + (b - a) * s;
}

double sine(double amplitude_deg, double spatial_deg, double temporal_deg_s, double phase_deg,
            double n, double t) {
  return amplitude_deg * std::sin(deg_to_rad(spatial_deg * n + temporal_deg_s * t + phase_deg));
}

/// Which segment module n belongs to: 0 for none, k + 1 for segments[k] (the last that matches).
std::size_t segment_slot(const GaitSpec& gait, std::size_t n, std::size_t count) {
  const double centre = (static_cast<double>(n) + 0.5) / static_cast<double>(count);
  std::size_t slot = 0;
  const std::size_t segs = std::min(gait.segments.size(), kMaxSegments);
  for (std::size_t k = 0; k < segs; ++k) {
    if (gait.segments[k].contains(centre)) slot = k + 1;
  }
  return slot;
}

/// Where the corner bend is along the body, in modules, at gait time t.
double corner_position(const CornerBend& bend, const GaitSpec& gait, double t,
                       std::size_t modules) {
  const double cycles = gait.axis(Axis::Vertical).base.temporal_freq_deg_s * t / 360.0;
  double p = bend.start_module + bend.modules_per_cycle * cycles;
  if (bend.repeat) {
    // Off the tail by the bend's half-width, then in again at the head.
    const double span = static_cast<double>(modules) + 2.0;
    p = bend.start_module + std::fmod(std::fmod(p - bend.start_module, span) + span, span);
  }
  return p;
}

/// Everything about one module's axis that does not change along a segment, worked out once
/// per frame instead of once per module.
struct AxisEvaluation {
  WaveValues values{};
  const AxisWave* base = nullptr;
};

double evaluate(const AxisEvaluation& e, Axis axis, const GaitSpec& gait, std::size_t n,
                std::size_t count, double t, double corner_p, double amplitude_factor) {
  const WaveValues& v = e.values;
  const double nd = static_cast<double>(n);
  const double s = count > 1 ? nd / static_cast<double>(count - 1) : 0.0;
  double waves = sine(value(v, WaveKey::Amplitude), value(v, WaveKey::SpatialFreq),
                      value(v, WaveKey::TemporalFreq), value(v, WaveKey::Phase), nd, t);
  for (const SineComponent& c : e.base->extra) {
    waves += sine(c.amplitude_deg, c.spatial_freq_deg, c.temporal_freq_deg_s, c.phase_deg, nd, t);
  }
  const double amplitude_scale =
      lerp(value(v, WaveKey::AmplitudeScaleHead), value(v, WaveKey::AmplitudeScaleTail), s);
  const double offset_scale =
      lerp(value(v, WaveKey::OffsetScaleHead), value(v, WaveKey::OffsetScaleTail), s);
  double angle =
      value(v, WaveKey::Offset) * offset_scale + amplitude_factor * amplitude_scale * waves;

  if (axis == Axis::Lateral && gait.corner_bend) {
    // Triangular share of half-width 2 modules: the bend passes from one lateral module to the
    // next (n to n + 2) gradually instead of jumping.
    const double share = std::max(0.0, 1.0 - std::abs(corner_p - nd) / 2.0);
    angle += gait.corner_bend->angle_deg * share;
  }
  return angle;
}

AxisEvaluation evaluation_for(const GaitSpec& gait, std::size_t slot, Axis axis) {
  const AxisWave& base = gait.axis(axis);
  const AxisOverride* ov =
      slot == 0 ? nullptr : &gait.segments[slot - 1].axes[static_cast<std::size_t>(axis)];
  return {effective_values(base, ov), &base};
}

double corner_or_zero(const GaitSpec& gait, double t, std::size_t count) {
  return gait.corner_bend ? corner_position(*gait.corner_bend, gait, t, count) : 0.0;
}

}  // namespace

GaitSampler::GaitSampler(const RobotModel& robot) : robot_(robot) {}

double GaitSampler::raw_angle(const GaitSpec& gait, std::size_t n, double t,
                              Orientation orientation) const {
  const std::size_t count = robot_.module_count();
  const Axis axis = robot_.axis_of(n, orientation);
  const AxisEvaluation e = evaluation_for(gait, segment_slot(gait, n, count), axis);
  return evaluate(e, axis, gait, n, count, t, corner_or_zero(gait, t, count), 1.0);
}

void GaitSampler::sample(const GaitSpec& gait, double t, Orientation orientation, GaitFrame& out,
                         double amplitude_factor) const {
  const std::size_t count = std::min(robot_.module_count(), out.desired_deg.size());
  // Slot 0 is the base wave, slot k + 1 segment k; on the stack so a tick allocates nothing.
  std::array<std::array<AxisEvaluation, 2>, kMaxSegments + 1> slots;
  const std::size_t used = std::min(gait.segments.size(), kMaxSegments) + 1;
  for (std::size_t slot = 0; slot < used; ++slot) {
    for (Axis axis : {Axis::Vertical, Axis::Lateral}) {
      slots[slot][static_cast<std::size_t>(axis)] = evaluation_for(gait, slot, axis);
    }
  }
  const double corner_p = corner_or_zero(gait, t, count);
  out.clamp_count = 0;
  for (std::size_t n = 0; n < count; ++n) {
    const Axis axis = robot_.axis_of(n, orientation);
    const std::size_t slot = gait.segments.empty() ? 0 : segment_slot(gait, n, count);
    const double raw = evaluate(slots[slot][static_cast<std::size_t>(axis)], axis, gait, n, count,
                                t, corner_p, amplitude_factor);
    const ModuleSpec& m = robot_.modules[n];
    const double desired = std::clamp(raw, m.min_deg, m.max_deg);
    out.raw_deg[n] = raw;
    out.desired_deg[n] = desired;
    out.clamped[n] = desired != raw ? 1 : 0;
    out.clamp_count += out.clamped[n];
  }
}

}  // namespace snake
