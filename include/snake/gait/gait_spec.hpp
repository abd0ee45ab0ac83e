#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "snake/model/robot_model.hpp"

namespace snake {

/// One travelling sine wave: amplitude * sin(spatial * n + temporal * t + phase), all in degrees
/// (spatial per module, temporal per second of gait time).
struct SineComponent {
  double amplitude_deg = 0.0;
  double spatial_freq_deg = 0.0;     ///< d theta / d n
  double temporal_freq_deg_s = 0.0;  ///< d theta / d t
  double phase_deg = 0.0;            ///< delta on the lateral axis
};

/// The scalar keys of one axis wave, in file order. Segments override and negate these by key.
enum class WaveKey {
  Offset,
  Amplitude,
  SpatialFreq,
  TemporalFreq,
  Phase,
  AmplitudeScaleHead,
  AmplitudeScaleTail,
  OffsetScaleHead,
  OffsetScaleTail,
};
constexpr std::size_t kWaveKeyCount = 9;
constexpr std::size_t kBaseWaveKeyCount = 5;  ///< the paper's five keys, required in every file

/// File key of a wave key, e.g. "amplitude_deg".
const char* wave_key_name(WaveKey key);
std::optional<WaveKey> wave_key_from_name(std::string_view name);

/// The wave on one axis (vertical or lateral). For module n at body fraction s (0 head, 1 tail):
///   angle = offset * lerp(offset_scale_head, offset_scale_tail, s)
///         + lerp(amplitude_scale_head, amplitude_scale_tail, s) * sum over components of sines
/// The paper's equation is the case of one component and unit scales.
struct AxisWave {
  double offset_deg = 0.0;
  SineComponent base;
  std::vector<SineComponent> extra;  ///< further sine components summed with the base one
  double amplitude_scale_head = 1.0;
  double amplitude_scale_tail = 1.0;
  double offset_scale_head = 1.0;
  double offset_scale_tail = 1.0;

  double& field(WaveKey key);
  double field(WaveKey key) const;
};

/// Per-axis changes a body segment makes to the base wave: keys set to their own value, and keys
/// whose base value it negates (so tuning the base moves both halves, mirrored).
struct AxisOverride {
  std::array<std::optional<double>, kWaveKeyCount> value{};
  std::array<bool, kWaveKeyCount> negate{};
};

/// A stretch of the body, [from_fraction, to_fraction) of its length, with its own wave settings.
/// Module n belongs to the last segment containing (n + 0.5) / N.
struct Segment {
  std::string name;
  double from_fraction = 0.0;
  double to_fraction = 1.0;
  std::array<AxisOverride, 2> axes{};  ///< indexed by Axis

  bool contains(double body_fraction) const {
    return body_fraction >= from_fraction && body_fraction < to_fraction;
  }
};
constexpr std::size_t kMaxSegments = 8;

/// A sharp lateral bend that travels from head to tail in step with the gait's progress, for
/// taking corners inside pipes. Its position along the body, in modules, is
///   start_module + modules_per_cycle * (gait cycles elapsed)
/// where a cycle is one period of the vertical wave; it is shared by the two lateral modules
/// around that position, passing gradually from module n to module n + 2.
struct CornerBend {
  double angle_deg = 0.0;
  double start_module = 0.0;
  double modules_per_cycle = 1.0;
  bool repeat = false;  ///< start again at the head once the bend has left the tail
};

/// Declared live-tuning range of one parameter.
struct ParamRange {
  double min = 0.0;
  double max = 0.0;
  double step = 1.0;
};

/// A parametric gait: the paper's two-axis sine equation plus its future-work extensions.
/// Pure data, loaded from gaits/*.toml; the sampler turns it into joint angles.
struct GaitSpec {
  std::string name;
  std::string description;
  std::string source_path;
  /// Which folder of the lookup it came from ("shipped", "user", "here", "given"; "" when loaded
  /// on its own): the operator sees whose gait it is.
  std::string origin;
  double transition_s = 1.0;       ///< blend time when starting, switching to or stopping this gait
  std::array<AxisWave, 2> axes{};  ///< indexed by Axis
  std::vector<Segment> segments;
  std::optional<CornerBend> corner_bend;
  /// Ranges that differ from the defaults, by parameter path ("lateral.amplitude_deg").
  std::vector<std::pair<std::string, ParamRange>> tuning;

  AxisWave& axis(Axis a) { return axes[static_cast<std::size_t>(a)]; }
  const AxisWave& axis(Axis a) const { return axes[static_cast<std::size_t>(a)]; }
};

}  // namespace snake
