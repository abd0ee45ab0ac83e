// Turns a gait and its integrated wave phases into every module's joint angle.
#include "snake/gait/gait_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <span>

#include "snake/core/angles.hpp"
#include "wave_terms.hpp"

namespace snake {
namespace {

using gait_detail::lerp;
using gait_detail::value;
using gait_detail::WaveValues;

double sine(double amplitude_deg, double spatial_deg, double phase_acc_deg, double phase_deg,
            double n) {
  return amplitude_deg * std::sin(deg_to_rad(spatial_deg * n + phase_acc_deg + phase_deg));
}

/// Where the corner bend is along the body, in modules, after travelling `travel` modules.
double corner_position(const CornerBend& bend, double travel, std::size_t modules) {
  double p = bend.start_module + travel;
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
  // No default initialisers: fill_evaluation() sets every field, and the frame's table of
  // (kMaxSegments + 1) x 2 entries would otherwise be zeroed on every tick.
  WaveValues values;
  double base_phase_deg;       ///< the base sine's integrated phase
  const SineComponent* extra;  ///< the axis' extra components
  std::size_t extra_count;
  const double* extra_phase;  ///< their phases; null: a state that does not fit
};

double evaluate(const AxisEvaluation& e, Axis axis, const GaitSpec& gait, std::size_t n,
                std::size_t count, double corner_p, double amplitude_factor) {
  const WaveValues& v = e.values;
  const double nd = static_cast<double>(n);
  const double s = gait_detail::body_fraction(n, count);
  double waves = sine(value(v, WaveKey::Amplitude), value(v, WaveKey::SpatialFreq),
                      e.base_phase_deg, value(v, WaveKey::Phase), nd);
  for (std::size_t c = 0; c < e.extra_count; ++c) {
    const SineComponent& x = e.extra[c];
    // Without phases for them (a state reset for another gait) the components stand at 0.
    const double phase = e.extra_phase != nullptr ? e.extra_phase[c] : 0.0;
    waves += sine(x.amplitude_deg, x.spatial_freq_deg, phase, x.phase_deg, nd);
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

/// Fills `e` in place (the frame's table lives on the sampler's stack; no copies).
void fill_evaluation(AxisEvaluation& e, const GaitSpec& gait, const WavePhase& phase,
                     std::size_t slot, Axis axis) {
  e.values = gait_detail::slot_values(gait, slot, axis);
  const std::vector<SineComponent>& extra = gait.axis(axis).extra;
  e.extra = extra.data();
  e.extra_count = extra.size();
  const std::span<const double> phases = phase.components(slot, axis);
  e.base_phase_deg = phases.empty() ? 0.0 : phases[0];
  e.extra_phase = phases.size() == 1 + extra.size() ? phases.data() + 1 : nullptr;
}

double corner_or_zero(const GaitSpec& gait, const WavePhase& phase, std::size_t count) {
  return gait.corner_bend ? corner_position(*gait.corner_bend, phase.corner_travel_modules(), count)
                          : 0.0;
}

}  // namespace

GaitSampler::GaitSampler(const RobotModel& robot) : robot_(robot) {}

double GaitSampler::raw_angle(const GaitSpec& gait, std::size_t n, const WavePhase& phase,
                              Orientation orientation) const {
  const std::size_t count = robot_.module_count();
  const Axis axis = robot_.axis_of(n, orientation);
  AxisEvaluation e;
  fill_evaluation(e, gait, phase, gait_detail::segment_slot(gait, n, count), axis);
  return evaluate(e, axis, gait, n, count, corner_or_zero(gait, phase, count), 1.0);
}

void GaitSampler::sample(const GaitSpec& gait, const WavePhase& phase, Orientation orientation,
                         GaitFrame& out, double amplitude_factor) const {
  const std::size_t count = std::min(robot_.module_count(), out.desired_deg.size());
  // Slot 0 is the base wave, slot k + 1 segment k; on the stack so a tick allocates nothing.
  std::array<std::array<AxisEvaluation, 2>, kMaxSegments + 1> slots;
  const std::size_t used = gait_detail::slot_count(gait);
  for (std::size_t slot = 0; slot < used; ++slot) {
    for (Axis axis : {Axis::Vertical, Axis::Lateral}) {
      fill_evaluation(slots[slot][static_cast<std::size_t>(axis)], gait, phase, slot, axis);
    }
  }
  // Positions use the robot's module count, as raw_angle does, even if `out` is shorter.
  const std::size_t modules = robot_.module_count();
  const double corner_p = corner_or_zero(gait, phase, modules);
  out.clamp_count = 0;
  for (std::size_t n = 0; n < count; ++n) {
    const Axis axis = robot_.axis_of(n, orientation);
    const std::size_t slot =
        gait.segments.empty() ? 0 : gait_detail::segment_slot(gait, n, modules);
    const double raw = evaluate(slots[slot][static_cast<std::size_t>(axis)], axis, gait, n, modules,
                                corner_p, amplitude_factor);
    const ModuleSpec& m = robot_.modules[n];
    const double desired = std::clamp(raw, m.min_deg, m.max_deg);
    out.raw_deg[n] = raw;
    out.desired_deg[n] = desired;
    out.clamped[n] = desired != raw ? 1 : 0;
    out.clamp_count += out.clamped[n];
  }
}

}  // namespace snake
