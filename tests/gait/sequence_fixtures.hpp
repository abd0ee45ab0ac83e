#pragma once

// SequenceSpecs built in code for the player's tests (the loader is another module's), and a
// small driver that steps a player on virtual time.

#include <catch2/catch.hpp>

#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "snake/gait/expression.hpp"
#include "snake/gait/sequence_player.hpp"
#include "snake/gait/sequence_spec.hpp"
#include "test_robot.hpp"

namespace snake::testing {

/// An expression of `names`, which must parse.
inline Expression expr(const std::string& text, const std::vector<std::string>& names = {}) {
  std::string error;
  std::size_t at = 0;
  std::optional<Expression> e = Expression::parse(text, names, error, at);
  INFO(text << ": " << error);
  REQUIRE(e);
  return *e;
}

/// A keyframe of constant angles.
inline Keyframe key(std::vector<double> angles, double move_s, double hold_s = 0.0,
                    std::string name = "") {
  Keyframe kf;
  kf.name = std::move(name);
  for (double a : angles) kf.angles_deg.push_back(Expression::constant(a));
  kf.move_s = move_s;
  kf.hold_s = hold_s;
  return kf;
}

/// A keyframe whose angles are expressions of `names`.
inline Keyframe key_expr(const std::vector<std::string>& angles,
                         const std::vector<std::string>& names, double move_s,
                         double hold_s = 0.0) {
  Keyframe kf;
  for (const std::string& a : angles) kf.angles_deg.push_back(expr(a, names));
  kf.move_s = move_s;
  kf.hold_s = hold_s;
  return kf;
}

/// Every one of `modules` modules at `angle`.
inline std::vector<double> all(double angle, std::size_t modules = 4) {
  return std::vector<double>(modules, angle);
}

inline SequencePhase keyframe_phase(std::string name, std::vector<Keyframe> keyframes,
                                    Interpolation interpolation = Interpolation::Smooth,
                                    bool wait = false) {
  SequencePhase ph;
  ph.name = std::move(name);
  ph.keyframes = std::move(keyframes);
  ph.interpolation = interpolation;
  ph.wait = wait;
  return ph;
}

inline SequencePhase gait_phase(std::string name, GaitSpec gait, GaitPhaseEnd end, double amount,
                                bool wait = false) {
  SequencePhase ph;
  ph.name = std::move(name);
  ph.gait_name = gait.name;
  ph.gait = std::move(gait);
  ph.end = end;
  if (end == GaitPhaseEnd::Time) ph.duration_s = amount;
  if (end == GaitPhaseEnd::Cycles) ph.cycles = amount;
  ph.wait = wait || end == GaitPhaseEnd::Operator;
  return ph;
}

inline SequenceSpec sequence(std::vector<SequencePhase> phases, bool loop = false,
                             std::vector<SequenceParam> params = {}, std::size_t modules = 4) {
  SequenceSpec spec;
  spec.name = "test_sequence";
  spec.loop = loop;
  spec.module_count = modules;
  spec.params = std::move(params);
  spec.phases = std::move(phases);
  return spec;
}

/// A slow travelling wave (one cycle in 4 s), for gait phases.
inline GaitSpec slow_wave(double amplitude_deg = 20.0) {
  GaitSpec g = two_axis_gait({amplitude_deg, 45, 90, 0}, {0, 0, 0, 0});
  g.name = "slow_wave";
  g.transition_s = 1.0;
  return g;
}

/// Steps a player on virtual time and keeps the latest pose.
struct Driver {
  SequencePlayer& player;
  std::vector<double> pose;
  double amplitude = 1.0;

  explicit Driver(SequencePlayer& p, std::size_t modules = 4) : player(p), pose(modules, 0.0) {
    player.step(0.0, Orientation::Upright, amplitude, pose);
  }
  const std::vector<double>& step(double dt_s) {
    player.step(dt_s, Orientation::Upright, amplitude, pose);
    return pose;
  }
  /// Runs `seconds` in steps of `dt_s`, returning every pose (the last one included).
  std::vector<std::vector<double>> run(double seconds, double dt_s = 0.001) {
    std::vector<std::vector<double>> poses;
    const auto steps = static_cast<long>(std::llround(seconds / dt_s));
    for (long i = 0; i < steps; ++i) poses.push_back(step(dt_s));
    return poses;
  }
  /// The fastest joint speed over `seconds` (finite differences at `dt_s`).
  double peak_speed(double seconds, double dt_s = 0.0005) {
    double peak = 0.0;
    std::vector<double> before = pose;
    const auto steps = static_cast<long>(std::llround(seconds / dt_s));
    for (long i = 0; i < steps; ++i) {
      step(dt_s);
      for (std::size_t j = 0; j < pose.size(); ++j) {
        peak = std::max(peak, std::abs(pose[j] - before[j]) / dt_s);
      }
      before = pose;
    }
    return peak;
  }
  SequenceMode mode() const { return player.status().mode; }
};

}  // namespace snake::testing
