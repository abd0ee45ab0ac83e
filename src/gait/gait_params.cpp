// The table of a gait's live-tunable parameters: paths, ranges and pointers into the spec.
#include "snake/gait/gait_params.hpp"

#include <algorithm>
#include <cmath>

namespace snake {
namespace {

constexpr std::array<Axis, 2> kAxes = {Axis::Vertical, Axis::Lateral};

std::string_view last_key(std::string_view path) {
  const auto dot = path.rfind('.');
  return dot == std::string_view::npos ? path : path.substr(dot + 1);
}

void add(std::vector<ParamRef>& out, const GaitSpec& spec, std::string path, double& value) {
  ParamRange range = param_range(spec, path);
  out.push_back(ParamRef{std::move(path), &value, range});
}

}  // namespace

ParamRange default_param_range(std::string_view key) {
  if (key == "offset_deg") return {-90.0, 90.0, 1.0};
  if (key == "amplitude_deg") return {0.0, 90.0, 1.0};
  if (key == "spatial_freq_deg") return {-180.0, 180.0, 2.5};
  if (key == "temporal_freq_deg_s") return {-720.0, 720.0, 10.0};
  if (key == "phase_deg") return {-180.0, 180.0, 5.0};
  if (key.ends_with("_scale_head") || key.ends_with("_scale_tail")) return {-2.0, 2.0, 0.05};
  if (key == "angle_deg") return {-90.0, 90.0, 5.0};
  if (key == "start_module") return {-8.0, 256.0, 1.0};
  if (key == "modules_per_cycle") return {-8.0, 8.0, 0.1};
  return {-1e9, 1e9, 1.0};
}

ParamRange param_range(const GaitSpec& spec, std::string_view path) {
  for (const auto& [p, r] : spec.tuning) {
    if (p == path) return r;
  }
  return default_param_range(last_key(path));
}

double clamp_to_range(double value, const ParamRange& range) {
  // max then min, not std::clamp: defined even for a range with min > max (max wins), and a
  // NaN bound compares false, so it limits nothing instead of passing NaN on.
  const double v = std::isnan(value) ? 0.0 : value;
  return std::min(std::max(v, range.min), range.max);
}

std::vector<ParamRef> gait_params(GaitSpec& spec) {
  std::vector<ParamRef> out;
  for (Axis a : kAxes) {
    AxisWave& wave = spec.axis(a);
    const std::string prefix = std::string(axis_name(a)) + ".";
    for (std::size_t k = 0; k < kWaveKeyCount; ++k) {
      const auto key = static_cast<WaveKey>(k);
      add(out, spec, prefix + wave_key_name(key), wave.field(key));
    }
    for (std::size_t c = 0; c < wave.extra.size(); ++c) {
      const std::string cp = prefix + "component" + std::to_string(c + 1) + ".";
      SineComponent& comp = wave.extra[c];
      add(out, spec, cp + "amplitude_deg", comp.amplitude_deg);
      add(out, spec, cp + "spatial_freq_deg", comp.spatial_freq_deg);
      add(out, spec, cp + "temporal_freq_deg_s", comp.temporal_freq_deg_s);
      add(out, spec, cp + "phase_deg", comp.phase_deg);
    }
  }
  for (Segment& seg : spec.segments) {
    for (Axis a : kAxes) {
      AxisOverride& ov = seg.axes[static_cast<std::size_t>(a)];
      for (std::size_t k = 0; k < kWaveKeyCount; ++k) {
        if (!ov.value[k]) continue;
        add(out, spec, seg.name + "." + axis_name(a) + "." + wave_key_name(static_cast<WaveKey>(k)),
            *ov.value[k]);
      }
    }
  }
  if (spec.corner_bend) {
    add(out, spec, "corner_bend.angle_deg", spec.corner_bend->angle_deg);
    add(out, spec, "corner_bend.start_module", spec.corner_bend->start_module);
    add(out, spec, "corner_bend.modules_per_cycle", spec.corner_bend->modules_per_cycle);
  }
  return out;
}

std::optional<ParamRef> find_gait_param(GaitSpec& spec, std::string_view path) {
  for (ParamRef& p : gait_params(spec)) {
    if (p.path == path) return p;
  }
  return std::nullopt;
}

}  // namespace snake
