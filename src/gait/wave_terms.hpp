// Private to src/gait: how a gait's waves resolve per body segment, shared by the sampler, the
// phase state and the edit-rate bounds so that all three read a gait the same way.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>

#include "snake/gait/gait_spec.hpp"

namespace snake::gait_detail {

/// The scalar keys of one axis wave after a segment's overrides and negations.
using WaveValues = std::array<double, kWaveKeyCount>;

inline double value(const WaveValues& v, WaveKey key) {
  return v[static_cast<std::size_t>(key)];
}

inline WaveValues effective_values(const AxisWave& base, const AxisOverride* ov) {
  WaveValues v{};
  for (std::size_t k = 0; k < kWaveKeyCount; ++k) {
    v[k] = base.field(static_cast<WaveKey>(k));
    if (ov == nullptr) continue;
    if (ov->value[k]) v[k] = *ov->value[k];
    if (ov->negate[k]) v[k] = -v[k];
  }
  return v;
}

/// The override segment slot `slot` applies to `axis`: none for slot 0 (the base wave), else
/// segments[slot - 1]'s.
inline const AxisOverride* override_for(const GaitSpec& gait, std::size_t slot, Axis axis) {
  return slot == 0 ? nullptr : &gait.segments[slot - 1].axes[static_cast<std::size_t>(axis)];
}

inline WaveValues slot_values(const GaitSpec& gait, std::size_t slot, Axis axis) {
  return effective_values(gait.axis(axis), override_for(gait, slot, axis));
}

/// Slots the sampler evaluates: the base wave plus at most kMaxSegments segments.
inline std::size_t slot_count(const GaitSpec& gait) {
  return std::min(gait.segments.size(), kMaxSegments) + 1;
}

/// Which segment module n belongs to: 0 for none, k + 1 for segments[k] (the last that matches).
inline std::size_t segment_slot(const GaitSpec& gait, std::size_t n, std::size_t count) {
  const double centre = (static_cast<double>(n) + 0.5) / static_cast<double>(count);
  std::size_t slot = 0;
  const std::size_t segs = std::min(gait.segments.size(), kMaxSegments);
  for (std::size_t k = 0; k < segs; ++k) {
    if (gait.segments[k].contains(centre)) slot = k + 1;
  }
  return slot;
}

/// Module n's position along the body, 0 at the head and 1 at the tail.
inline double body_fraction(std::size_t n, std::size_t count) {
  return count > 1 ? static_cast<double>(n) / static_cast<double>(count - 1) : 0.0;
}

inline double lerp(double a, double b, double s) {
  return a + (b - a) * s;
}

/// The temporal frequency that drives the corner bend: the base vertical wave's.
inline double corner_temporal_deg_s(const GaitSpec& gait) {
  return gait.axis(Axis::Vertical).base.temporal_freq_deg_s;
}

}  // namespace snake::gait_detail
