// Forward kinematics of the alternating-axis chain: the body shape from joint angles.
#include "snake/kinematics/backbone.hpp"

#include <cmath>
#include <cstddef>

#include <Eigen/Geometry>

#include "chain.hpp"
#include "snake/core/angles.hpp"

namespace snake {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

/// `v` with its component along the unit vector `x` removed, normalised; false if almost nothing
/// is left, i.e. `v` is (nearly) parallel to `x` or zero. Callers pass sums of unit vectors, so an
/// absolute threshold is enough.
bool orthonormalise(const Vector3d& x, Vector3d v, Vector3d& out) {
  v -= v.dot(x) * x;
  const double norm = v.norm();
  if (!(norm > 1e-9)) return false;
  out = v / norm;
  return true;
}

}  // namespace

namespace kinematics_detail {

Chain chain(const RobotModel& robot, std::span<const double> angles_deg, Orientation orientation) {
  const std::size_t links = robot.module_count();
  const double length = robot.module_length_m;
  Chain c;
  c.points.reserve(links + 1);
  c.frames.reserve(links);
  Matrix3d frame = Matrix3d::Identity();
  Vector3d position = Vector3d::Zero();
  c.points.push_back(position);
  for (std::size_t n = 0; n < links; ++n) {
    c.frames.push_back(frame);
    position -= length * frame.col(0);
    c.points.push_back(position);
    const double deg = n < angles_deg.size() ? angles_deg[n] : 0.0;
    const double angle = std::isfinite(deg) ? deg_to_rad(deg) : 0.0;
    const Vector3d axis =
        robot.axis_of(n, orientation) == Axis::Vertical ? Vector3d::UnitY() : Vector3d::UnitZ();
    frame = frame * Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  }
  return c;
}

BodyFrame body_frame(const Chain& c, double length) {
  const std::vector<Vector3d>& points = c.points;
  const std::size_t count = points.size();
  const std::size_t links = count - 1;
  Vector3d up_sum = Vector3d::Zero();
  Vector3d left_sum = Vector3d::Zero();
  for (const Matrix3d& f : c.frames) {
    up_sum += f.col(2);
    left_sum += f.col(1);
  }

  BodyFrame b;
  for (const Vector3d& p : points) b.origin += p;
  b.origin /= static_cast<double>(count);

  // The slope of position against index, pointing toward the head (index 0).
  const double middle = static_cast<double>(links) / 2.0;
  Vector3d slope = Vector3d::Zero();
  for (std::size_t i = 0; i < count; ++i) {
    slope += (middle - static_cast<double>(i)) * (points[i] - b.origin);
  }
  // Thresholds scale with the module length so that a tiny robot is not "degenerate".
  const double scale = length > 0.0 ? length : 1.0;
  Vector3d x = Vector3d::UnitX();
  const Vector3d chord = points.front() - points.back();
  if (slope.norm() > 1e-9 * scale) {
    x = slope.normalized();
  } else if (chord.norm() > 1e-9 * scale) {
    x = chord.normalized();
  }

  Vector3d y;
  Vector3d z;
  if (orthonormalise(x, up_sum, z)) {
    y = z.cross(x);
  } else if (orthonormalise(x, left_sum, y)) {
    z = x.cross(y);
  } else {
    // Only with no modules, or a pose whose up and left axes cancel out: any up will do.
    const Vector3d any = std::abs(x.z()) < 0.9 ? Vector3d::UnitZ() : Vector3d::UnitY();
    orthonormalise(x, any, z);
    y = z.cross(x);
  }
  b.x = x;
  b.y = y;
  b.z = z;
  return b;
}

}  // namespace kinematics_detail

std::vector<Point3> backbone(const RobotModel& robot, std::span<const double> angles_deg,
                             Orientation orientation) {
  const kinematics_detail::Chain c = kinematics_detail::chain(robot, angles_deg, orientation);
  const kinematics_detail::BodyFrame b = kinematics_detail::body_frame(c, robot.module_length_m);
  std::vector<Point3> result;
  result.reserve(c.points.size());
  for (const Vector3d& p : c.points) {
    const Vector3d r = p - b.origin;
    result.push_back(Point3{r.dot(b.x), r.dot(b.y), r.dot(b.z)});
  }
  return result;
}

}  // namespace snake
