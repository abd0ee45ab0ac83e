// Names and fields of the gait description (wave keys by name).
#include "snake/gait/gait_spec.hpp"

#include <string_view>

namespace snake {
namespace {

constexpr std::array<const char*, kWaveKeyCount> kWaveKeyNames = {
    "offset_deg",           "amplitude_deg",     "spatial_freq_deg",
    "temporal_freq_deg_s",  "phase_deg",         "amplitude_scale_head",
    "amplitude_scale_tail", "offset_scale_head", "offset_scale_tail",
};

}  // namespace

const char* wave_key_name(WaveKey key) {
  return kWaveKeyNames[static_cast<std::size_t>(key)];
}

std::optional<WaveKey> wave_key_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kWaveKeyCount; ++i) {
    if (name == kWaveKeyNames[i]) return static_cast<WaveKey>(i);
  }
  return std::nullopt;
}

double& AxisWave::field(WaveKey key) {
  switch (key) {
    case WaveKey::Offset:
      return offset_deg;
    case WaveKey::Amplitude:
      return base.amplitude_deg;
    case WaveKey::SpatialFreq:
      return base.spatial_freq_deg;
    case WaveKey::TemporalFreq:
      return base.temporal_freq_deg_s;
    case WaveKey::Phase:
      return base.phase_deg;
    case WaveKey::AmplitudeScaleHead:
      return amplitude_scale_head;
    case WaveKey::AmplitudeScaleTail:
      return amplitude_scale_tail;
    case WaveKey::OffsetScaleHead:
      return offset_scale_head;
    case WaveKey::OffsetScaleTail:
      return offset_scale_tail;
  }
  return offset_deg;  // unreachable: every enumerator is handled above
}

double AxisWave::field(WaveKey key) const {
  return const_cast<AxisWave*>(this)->field(key);
}

}  // namespace snake
