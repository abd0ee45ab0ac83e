#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "snake/gait/gait_spec.hpp"
#include "snake/model/robot_model.hpp"

namespace snake {

/// A differentiable gait fitted to joint trajectories (the paper's future work: a piecewise gait
/// re-expressed as sums of sines): per axis, angle(n, t) = offset + sum over k of
/// A_k sin(spatial_k * n + temporal_k * t + phase_k), fitted by least squares (Eigen).
struct SineFit {
  GaitSpec gait;               ///< the fitted gait: the axes' base sine and extra components
  std::size_t components = 0;  ///< K per axis, as used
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
};

/// Fits `samples` (one row of module angles, degrees, every `dt_s` seconds; rows as long as the
/// robot has modules) as one period of a gait: the temporal frequencies are harmonics of the
/// samples' length (rows * dt_s). The gait repeats the trajectory; a trajectory that does not
/// end where it began fits less well, which the errors say.
SineFit fit_sines(const RobotModel& robot, std::span<const std::vector<double>> samples,
                  double dt_s, const SineFitOptions& options = {});

}  // namespace snake
