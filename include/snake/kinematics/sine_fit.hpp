#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "snake/gait/gait_spec.hpp"
#include "snake/model/robot_model.hpp"

namespace snake {

/// A differentiable gait fitted to joint trajectories (the paper's future work: a piecewise gait
/// re-expressed as sums of sines): per axis, angle(n, t) = offset + sum over k of
/// A_k sin(spatial_k * n + temporal_k * t + phase_k), fitted by least squares (Eigen).
///
/// How: per axis, greedily. For every candidate harmonic k (temporal_k = k * 360 / T deg/s, T =
/// rows * dt_s; k = 0 is a still shape along the body) the per-module complex Fourier coefficient
/// of what is not fitted yet; spatial_k is the spatial frequency (deg per module) whose wave
/// takes out the most of it, found on a fine grid and refined by golden section; the (k,
/// spatial_k) that takes out the most is added, then the offset and every component's amplitude
/// and phase are refitted by linear least squares (Eigen), and so on. The components come out in
/// GaitSampler's terms (module index n, phase_deg added inside the sine, degrees): the base sine
/// is the largest, the others extra; scales 1, no segments. The offset is the axis' mean (exactly
/// so unless a still component is used, then refitted with it). One axis' modules all share a
/// parity, so spatial frequencies come out in [-90, 90) (s and s + 180 are the same wave there).
struct SineFit {
  GaitSpec gait;               ///< the fitted gait: the axes' base sine and extra components
  std::size_t components = 0;  ///< K per axis, as used: the larger of the two axes'
  std::array<std::size_t, 2> axis_components{};  ///< K of each axis, indexed by Axis
  /// Per module: root-mean-square error of the fit over the samples, degrees.
  std::vector<double> rms_error_deg;
  double max_rms_error_deg = 0.0;
};

struct SineFitOptions {
  /// Sines per axis; 0: the smallest K from 1 to max_components whose worst module error is at
  /// most target_rms_deg (else max_components).
  std::size_t components = 0;
  std::size_t max_components = 6;
  double target_rms_deg = 2.0;
  /// The highest harmonic of the samples' length considered (below their Nyquist limit in any
  /// case): a gait is slow beside a sequence's length, and the cost grows with it.
  std::size_t max_harmonic = 64;
};

/// Fits `samples` (one row of module angles, degrees, every `dt_s` seconds; rows as long as the
/// robot has modules) as one period of a gait: the temporal frequencies are harmonics of the
/// samples' length (rows * dt_s). The gait repeats the trajectory; a trajectory that does not
/// end where it began fits less well, which the errors say. A component that would take out
/// nothing (the trajectory already fitted to 1e-10 deg) is not added, so K may stay below the
/// one asked for. Throws std::invalid_argument for no rows, a row of the wrong length, a
/// non-finite angle or a dt_s that is not a positive number.
SineFit fit_sines(const RobotModel& robot, std::span<const std::vector<double>> samples,
                  double dt_s, const SineFitOptions& options = {});

}  // namespace snake
