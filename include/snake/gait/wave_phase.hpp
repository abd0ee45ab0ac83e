#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "snake/gait/gait_spec.hpp"

namespace snake {

/// The integrated phase of every sine component of a gait (per segment slot, per axis, base and
/// extra components; segments may override the temporal frequency) and the corner bend's travel.
/// State, advanced by the gait's own time step; never recomputed from total time, so that an edit
/// of a temporal frequency (or of the bend's modules_per_cycle) changes how fast the wave travels
/// from that instant on, never where it is.
///
/// Slot 0 is the base wave, slot k + 1 segment k (as in GaitSampler); component 0 is the axis'
/// base sine, component c + 1 its extra[c].
struct WavePhase {
  /// The magnitude at which advance() wraps a phase back by whole turns: small enough that a
  /// step's rounding stays ~1e-13 deg, large enough that fmod runs once a turn, not every tick.
  static constexpr double kWrapDeg = 720.0;

  /// Sizes the state for `gait` with all phases at gait time `time_s` (omega * t, exactly the
  /// time-based equation's value; the bend's travel modules_per_cycle * cycles): call outside
  /// the tick, when a gait is selected. Allocates only when `gait` has more components than any
  /// gait this state held before. A non-finite time counts as 0.
  void reset(const GaitSpec& gait, double time_s = 0.0);
  /// Advances by `gait_dt_s` seconds of gait time (signed: speed and direction already applied)
  /// at the gait's CURRENT temporal frequencies. Allocation-free. A phase is wrapped (exactly, by
  /// fmod) once its magnitude reaches kWrapDeg, so precision does not decay over a long run.
  /// A non-finite step is ignored.
  void advance(const GaitSpec& gait, double gait_dt_s);
  /// The vertical base wave's phase at the head (its integrated omega * t, without phase_deg),
  /// degrees in [0, 360): for the display.
  double head_phase_deg() const;

  /// Whether this state was reset for a gait of `gait`'s shape (segments and components).
  bool fits(const GaitSpec& gait) const;
  /// The integrated phase (degrees) of `component` of `axis` in segment `slot`; 0 for one this
  /// state does not hold, so a state that does not fit its gait can never read out of bounds.
  double phase_deg(std::size_t slot, Axis axis, std::size_t component) const {
    const std::size_t a = static_cast<std::size_t>(axis);
    if (slot >= slots_ || component >= components_[a]) return 0.0;
    return phases_[slot * stride() + (a == 0 ? 0 : components_[0]) + component];
  }
  /// The phases of every component of `axis` in segment `slot` (base first): empty for a slot
  /// this state does not hold.
  std::span<const double> components(std::size_t slot, Axis axis) const {
    const std::size_t a = static_cast<std::size_t>(axis);
    if (slot >= slots_) return {};
    return {phases_.data() + slot * stride() + (a == 0 ? 0 : components_[0]), components_[a]};
  }
  /// How far the corner bend has travelled from its start_module, in modules (signed).
  double corner_travel_modules() const { return corner_travel_modules_; }
  /// Gait time integrated so far (the sum of every step since reset).
  double time_s() const { return time_s_; }

 private:
  std::size_t stride() const { return components_[0] + components_[1]; }

  std::vector<double> phases_;               ///< [slot][vertical components, lateral components]
  std::size_t slots_ = 0;                    ///< segment slots held, base wave included
  std::array<std::size_t, 2> components_{};  ///< per axis: 1 + extra components
  double corner_travel_modules_ = 0.0;
  double time_s_ = 0.0;
};

}  // namespace snake
