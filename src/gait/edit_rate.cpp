// How fast a live edit may move each gait parameter, and the gait's own peak joint speed.
#include "snake/gait/edit_rate.hpp"

#include <cmath>
#include <optional>

#include "snake/core/angles.hpp"
#include "snake/gait/gait_params.hpp"
#include "wave_terms.hpp"

namespace snake {
namespace {

using gait_detail::lerp;
using gait_detail::value;

/// What a parameter path names, resolved without allocating.
struct Target {
  enum class Kind { BaseKey, Extra, SegmentKey, Corner };
  Kind kind = Kind::BaseKey;
  Axis axis = Axis::Vertical;
  WaveKey key = WaveKey::Offset;
  std::size_t index = 0;  ///< the extra component, or the segment
  int corner_key = 0;     ///< 0 angle_deg, 1 start_module, 2 modules_per_cycle
};

std::optional<Axis> axis_from(std::string_view s) {
  if (s == axis_name(Axis::Vertical)) return Axis::Vertical;
  if (s == axis_name(Axis::Lateral)) return Axis::Lateral;
  return std::nullopt;
}

/// Splits "a.b.c" into at most three parts; nothing for more.
std::optional<std::array<std::string_view, 3>> split(std::string_view path, std::size_t& parts) {
  std::array<std::string_view, 3> out{};
  parts = 0;
  while (true) {
    if (parts == out.size()) return std::nullopt;
    const auto dot = path.find('.');
    out[parts++] = path.substr(0, dot);
    if (dot == std::string_view::npos) return out;
    path.remove_prefix(dot + 1);
  }
}

std::optional<std::size_t> component_index(std::string_view s, std::size_t extras) {
  constexpr std::string_view kPrefix = "component";
  if (!s.starts_with(kPrefix) || s.size() == kPrefix.size()) return std::nullopt;
  std::size_t k = 0;
  for (char ch : s.substr(kPrefix.size())) {
    if (ch < '0' || ch > '9' || k > extras) return std::nullopt;
    k = k * 10 + static_cast<std::size_t>(ch - '0');
  }
  if (k == 0 || k > extras) return std::nullopt;
  return k - 1;
}

std::optional<Target> resolve(const GaitSpec& gait, std::string_view path) {
  std::size_t parts = 0;
  const auto p = split(path, parts);
  if (!p) return std::nullopt;
  const auto& part = *p;
  Target t;
  if (parts == 2 && part[0] == "corner_bend") {
    if (!gait.corner_bend) return std::nullopt;
    t.kind = Target::Kind::Corner;
    t.axis = Axis::Lateral;
    if (part[1] == "angle_deg")
      t.corner_key = 0;
    else if (part[1] == "start_module")
      t.corner_key = 1;
    else if (part[1] == "modules_per_cycle")
      t.corner_key = 2;
    else
      return std::nullopt;
    return t;
  }
  if (parts == 2) {
    const auto axis = axis_from(part[0]);
    const auto key = wave_key_from_name(part[1]);
    if (!axis || !key) return std::nullopt;
    t.axis = *axis;
    t.key = *key;
    return t;
  }
  if (parts != 3) return std::nullopt;
  if (const auto axis = axis_from(part[0])) {
    if (const auto c = component_index(part[1], gait.axis(*axis).extra.size())) {
      const auto key = wave_key_from_name(part[2]);
      if (!key || static_cast<std::size_t>(*key) == 0 ||
          static_cast<std::size_t>(*key) >= kBaseWaveKeyCount) {
        return std::nullopt;  // a component has amplitude, spatial, temporal and phase only
      }
      t.kind = Target::Kind::Extra;
      t.axis = *axis;
      t.key = *key;
      t.index = *c;
      return t;
    }
  }
  for (std::size_t j = 0; j < gait.segments.size(); ++j) {
    if (gait.segments[j].name != part[0]) continue;
    const auto axis = axis_from(part[1]);
    const auto key = wave_key_from_name(part[2]);
    if (!axis || !key) return std::nullopt;
    if (!gait.segments[j]
             .axes[static_cast<std::size_t>(*axis)]
             .value[static_cast<std::size_t>(*key)]) {
      return std::nullopt;  // gait_params() lists a segment's own values only
    }
    t.kind = Target::Kind::SegmentKey;
    t.axis = *axis;
    t.key = *key;
    t.index = j;
    return t;
  }
  return std::nullopt;
}

/// Whether a parameter moves the joint angle itself, or (integrated phase) only its speed.
bool moves_speed_only(const Target& t) {
  if (t.kind == Target::Kind::Corner) return t.corner_key == 2;
  return t.key == WaveKey::TemporalFreq;
}

double sum_of_amplitudes(const gait_detail::WaveValues& v, const AxisWave& wave) {
  double sum = std::abs(value(v, WaveKey::Amplitude));
  for (const SineComponent& c : wave.extra) sum += std::abs(c.amplitude_deg);
  return sum;
}

/// |d angle / d value| of an axis-wave parameter at module n (or, for a temporal frequency,
/// |d joint speed / d value|), 0 where it does not reach.
double wave_sensitivity(const GaitSpec& gait, const Target& t, std::size_t n, std::size_t count) {
  const std::size_t slot = gait_detail::segment_slot(gait, n, count);
  const std::size_t k = static_cast<std::size_t>(t.key);
  const AxisOverride* ov = gait_detail::override_for(gait, slot, t.axis);
  if (t.kind == Target::Kind::BaseKey && ov != nullptr && ov->value[k]) return 0.0;
  if (t.kind == Target::Kind::SegmentKey && slot != t.index + 1) return 0.0;

  const gait_detail::WaveValues v = gait_detail::slot_values(gait, slot, t.axis);
  const AxisWave& wave = gait.axis(t.axis);
  const double s = gait_detail::body_fraction(n, count);
  const double amplitude_scale = std::abs(
      lerp(value(v, WaveKey::AmplitudeScaleHead), value(v, WaveKey::AmplitudeScaleTail), s));
  const double nd = static_cast<double>(n);
  // The sine's amplitude the parameter acts on: the slot's base one, or the extra component's.
  const double amplitude = t.kind == Target::Kind::Extra
                               ? std::abs(wave.extra[t.index].amplitude_deg)
                               : std::abs(value(v, WaveKey::Amplitude));
  switch (t.key) {
    case WaveKey::Offset:
      return std::abs(
          lerp(value(v, WaveKey::OffsetScaleHead), value(v, WaveKey::OffsetScaleTail), s));
    case WaveKey::Amplitude:
      return amplitude_scale;
    case WaveKey::SpatialFreq:
      return amplitude_scale * amplitude * deg_to_rad(nd);
    case WaveKey::TemporalFreq:  // d(A sin(phi)) / dt changes by A cos(phi) per unit omega
    case WaveKey::Phase:
      return amplitude_scale * amplitude * kRadPerDeg;
    case WaveKey::AmplitudeScaleHead:
      return (1.0 - s) * sum_of_amplitudes(v, wave);
    case WaveKey::AmplitudeScaleTail:
      return s * sum_of_amplitudes(v, wave);
    case WaveKey::OffsetScaleHead:
      return (1.0 - s) * std::abs(value(v, WaveKey::Offset));
    case WaveKey::OffsetScaleTail:
      return s * std::abs(value(v, WaveKey::Offset));
  }
  return 0.0;
}

/// The worst module's sensitivity to the parameter: joint degrees per unit, or for a temporal
/// frequency (deg/s of joint speed) per unit.
double worst_sensitivity(const GaitSpec& gait, const Target& t, std::size_t count) {
  const CornerBend* bend = gait.corner_bend ? &*gait.corner_bend : nullptr;
  if (t.kind == Target::Kind::Corner) {
    const double half_angle = std::abs(bend->angle_deg) / 2.0;  // the share's slope is 1/2
    switch (t.corner_key) {
      case 0:
        return 1.0;  // the share is at most 1
      case 1:
        return half_angle;
      default:  // the bend's speed, modules/s, per module per cycle
        return half_angle * std::abs(gait_detail::corner_temporal_deg_s(gait)) / 360.0;
    }
  }
  double worst = 0.0;
  for (std::size_t n = 0; n < count; ++n)
    worst = std::max(worst, wave_sensitivity(gait, t, n, count));
  // The base vertical frequency also drives the corner bend, on the lateral modules.
  if (bend != nullptr && t.kind == Target::Kind::BaseKey && t.axis == Axis::Vertical &&
      t.key == WaveKey::TemporalFreq) {
    worst = std::max(worst,
                     std::abs(bend->angle_deg) / 2.0 * std::abs(bend->modules_per_cycle) / 360.0);
  }
  return worst;
}

}  // namespace

double max_edit_rate(const GaitSpec& gait, std::string_view param_path, const RobotModel& robot,
                     double joint_budget_deg_s) {
  if (!(joint_budget_deg_s > 0.0) || !std::isfinite(joint_budget_deg_s)) return 0.0;
  const std::optional<Target> target = resolve(gait, param_path);
  if (!target) return 0.0;

  const ParamRange range = param_range(gait, param_path);
  const double span = range.max - range.min;
  const double cap = (std::isfinite(span) && span > 0.0 ? span : 1.0) / kMinRangeSweepS;

  double budget = joint_budget_deg_s;
  if (moves_speed_only(*target)) {
    // Speed changes by at most the budget per second, and never faster than the servos accelerate.
    const double accel = robot.max_joint_accel_deg_s2;
    if (std::isfinite(accel) && accel > 0.0) budget = std::min(budget, accel);
  }
  const double sensitivity = worst_sensitivity(gait, *target, robot.module_count());
  const double rate = budget / sensitivity;  // inf for no effect; NaN only from NaN values
  return rate < cap ? rate : cap;
}

double peak_joint_speed_deg_s(const GaitSpec& gait, const RobotModel& robot) {
  const std::size_t count = robot.module_count();
  double peak = 0.0;
  for (std::size_t n = 0; n < count; ++n) {
    const std::size_t slot = gait_detail::segment_slot(gait, n, count);
    const double s = gait_detail::body_fraction(n, count);
    for (Axis axis : {Axis::Vertical, Axis::Lateral}) {
      const gait_detail::WaveValues v = gait_detail::slot_values(gait, slot, axis);
      const AxisWave& wave = gait.axis(axis);
      const double scale = std::abs(
          lerp(value(v, WaveKey::AmplitudeScaleHead), value(v, WaveKey::AmplitudeScaleTail), s));
      double speed = std::abs(value(v, WaveKey::Amplitude)) *
                     deg_to_rad(std::abs(value(v, WaveKey::TemporalFreq)));
      for (const SineComponent& c : wave.extra) {
        speed += std::abs(c.amplitude_deg) * deg_to_rad(std::abs(c.temporal_freq_deg_s));
      }
      speed *= scale;
      if (axis == Axis::Lateral && gait.corner_bend) {
        const CornerBend& bend = *gait.corner_bend;
        const double modules_per_s =
            std::abs(bend.modules_per_cycle * gait_detail::corner_temporal_deg_s(gait)) / 360.0;
        speed += std::abs(bend.angle_deg) / 2.0 * modules_per_s;
      }
      peak = std::max(peak, speed);
    }
  }
  return peak;
}

bool finite_in_range(double value, const ParamRange& range) {
  return std::isfinite(value) && value >= range.min && value <= range.max;
}

}  // namespace snake
