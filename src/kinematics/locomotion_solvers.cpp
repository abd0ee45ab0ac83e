// The locomotion model's minimisations: the support's down direction and the planar slip.
#include "locomotion_solvers.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace snake::locomotion_detail {
namespace {

using Eigen::Matrix2d;
using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

// ---- Support
// -------------------------------------------------------------------------------------

/// Newton iterations of the support: a step's change of shape tips the body by a few degrees at
/// most, which Newton settles in 2-5; the bound only stops a pathological pose.
constexpr int kSupportIterations = 40;
/// Metres: the centre of mass's horizontal offset from the support point at which it balances.
/// Far below anything a servo resolves (0.088 deg on a 0.9 m body is 1.4 mm).
constexpr double kSupportToleranceM = 1e-12;
/// Radians: the largest tilt of one Newton step, so that a far guess cannot flip the body over.
constexpr double kMaxTiltStepRad = 0.2;
/// Backtracking halvings of a line search (2^-40 of a step is below rounding).
constexpr int kLineSearchHalvings = 40;
/// Armijo's sufficient-decrease fraction.
constexpr double kArmijo = 1e-4;

/// H(d) (see solve_down) in a numerically safe form (the largest exponent factored out); fills
/// `weights` with the soft-max weights when it is not empty.
double soft_depth(std::span<const Vector3d> q, const Vector3d& d, double s,
                  std::span<double> weights) {
  double top = -std::numeric_limits<double>::max();
  for (const Vector3d& p : q) top = std::max(top, d.dot(p));
  double sum = 0.0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const double e = std::exp((d.dot(q[i]) - top) / s);
    if (!weights.empty()) weights[i] = e;
    sum += e;
  }
  if (!weights.empty()) {
    for (double& w : weights) w /= sum;
  }
  return top + s * std::log(sum);
}

/// Two unit vectors that complete the unit `d` to an orthonormal basis.
void tangent_basis(const Vector3d& d, Vector3d& e1, Vector3d& e2) {
  const Vector3d a = d.cwiseAbs();
  const Vector3d pick = a.x() <= a.y() && a.x() <= a.z() ? Vector3d::UnitX()
                        : a.y() <= a.z()                 ? Vector3d::UnitY()
                                                         : Vector3d::UnitZ();
  e1 = d.cross(pick).normalized();
  e2 = d.cross(e1);
}

// ---- Planar slip
// -----------------------------------------------------------------------------------

/// Metres: the slip below which friction is smoothed (sqrt(s^2 + eps^2)), so that the dissipation
/// is differentiable and Newton converges. A step at 50 Hz slips millimetres; 10 um of "creep"
/// per step is the model's static friction, far below what the world view or a test resolves.
constexpr double kSlipSmoothingM = 1e-5;
constexpr int kPlanarIterations = 30;
/// Convergence: a Newton step moving every point less than this (metres).
constexpr double kPlanarToleranceM = 1e-9;
/// The largest step of one Newton iteration: a step's slips are millimetres, so anything larger
/// is a guess gone wrong that the line search would have to undo.
constexpr double kMaxShiftM = 0.05;
constexpr double kMaxYawRad = 0.2;

// ---- Relaxed normal forces
// -----------------------------------------------------------------------

/// m^2: the prior's weight against the squared torques (N^2 m^2 against N^2). Small next to the
/// levers' squares (0.01-1 m^2), so loaded points share freely; divided by the soft-max weight,
/// so a point off the ground (weight ~0) keeps its ~0.
constexpr double kRelaxPriorM2 = 3e-5;
constexpr double kRelaxWeightFloor = 1e-9;
/// The penalty that keeps the total force and its moment (units of the levers' squares): large
/// enough that the balance moves by well under a millinewton.
constexpr double kRelaxPenalty = 1e4;

/// Soft-max weights below this are points off the ground (a few softness widths up).
constexpr double kRelaxUnloaded = 1e-6;
constexpr int kRelaxRounds = 8;

/// Solves a x = b for the symmetric positive definite `a` (its lower triangle, n x n, row-major;
/// overwritten by its Cholesky factor). False if it is not positive definite.
bool cholesky_solve(std::vector<double>& a, const std::vector<double>& b, std::vector<double>& x,
                    std::size_t n) {
  // Row stride n: the caller fills the leading n x n block.
  for (std::size_t j = 0; j < n; ++j) {
    double d = a[j * n + j];
    for (std::size_t k = 0; k < j; ++k) d -= a[j * n + k] * a[j * n + k];
    if (!(d > 0.0)) return false;
    d = std::sqrt(d);
    a[j * n + j] = d;
    for (std::size_t i = j + 1; i < n; ++i) {
      double v = a[i * n + j];
      for (std::size_t k = 0; k < j; ++k) v -= a[i * n + k] * a[j * n + k];
      a[i * n + j] = v / d;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    double v = b[i];
    for (std::size_t k = 0; k < i; ++k) v -= a[i * n + k] * x[k];
    x[i] = v / a[i * n + i];
  }
  for (std::size_t i = n; i-- > 0;) {
    double v = x[i];
    for (std::size_t k = i + 1; k < n; ++k) v -= a[k * n + i] * x[k];
    x[i] = v / a[i * n + i];
  }
  return true;
}

struct Rotation2 {
  double c = 1.0;
  double s = 0.0;
  Vector2d apply(const Vector2d& v) const {
    return Vector2d(c * v.x() - s * v.y(), s * v.x() + c * v.y());
  }
};

double dissipation(std::span<const PlanarPoint> points, const Vector3d& u) {
  const Rotation2 rot{std::cos(u.z()), std::sin(u.z())};
  const Vector2d shift(u.x(), u.y());
  double sum = 0.0;
  for (const PlanarPoint& p : points) {
    if (!(p.normal_n > 0.0)) continue;
    const Vector2d slip = rot.apply(p.arm) + p.rest + shift;
    sum += p.normal_n * std::sqrt(slip.dot(p.metric * slip) + kSlipSmoothingM * kSlipSmoothingM);
  }
  return sum;
}

}  // namespace

Vector3d solve_down(std::span<const Vector3d> q, double s, Vector3d d, std::span<double> weights) {
  for (int iteration = 0; iteration < kSupportIterations; ++iteration) {
    const double h0 = soft_depth(q, d, s, weights);
    // Euclidean gradient: the weighted support point (relative to the centre of mass); Hessian
    // (1/s) times the weighted covariance of the points.
    Vector3d support = Vector3d::Zero();
    for (std::size_t i = 0; i < q.size(); ++i) support += weights[i] * q[i];
    Vector3d e1;
    Vector3d e2;
    tangent_basis(d, e1, e2);
    const Vector2d g(e1.dot(support), e2.dot(support));
    if (!(g.norm() > kSupportToleranceM)) break;
    Matrix2d cov = Matrix2d::Zero();
    for (std::size_t i = 0; i < q.size(); ++i) {
      const Vector2d r(e1.dot(q[i] - support), e2.dot(q[i] - support));
      cov += weights[i] * r * r.transpose();
    }
    // The Riemannian Hessian on the sphere: (1/s) P Cov P - (d . grad) P.
    const Matrix2d hessian = cov / s - d.dot(support) * Matrix2d::Identity();
    // Not positive definite where the body balances on a point or an edge (a maximum or a
    // saddle of the height): the eigenvalues' magnitudes (a floor on them) make the step a
    // descent direction that still follows the curvature, rather than a plain gradient step.
    Eigen::SelfAdjointEigenSolver<Matrix2d> eig;
    eig.computeDirect(hessian);
    const Vector2d lambda = eig.eigenvalues().cwiseAbs();
    const double floor = std::max(1e-6 * lambda.maxCoeff(), 1e-9);
    const Matrix2d& v = eig.eigenvectors();
    Vector2d step = -(v * (v.transpose() * g).cwiseQuotient(lambda.cwiseMax(floor)));
    if (!step.allFinite()) break;
    if (step.norm() > kMaxTiltStepRad) step *= kMaxTiltStepRad / step.norm();
    const double slope = g.dot(step);
    double alpha = 1.0;
    bool accepted = false;
    Vector3d next = d;
    for (int k = 0; k < kLineSearchHalvings; ++k, alpha *= 0.5) {
      next = (d + alpha * (step.x() * e1 + step.y() * e2)).normalized();
      if (soft_depth(q, next, s, {}) <= h0 + kArmijo * alpha * slope) {
        accepted = true;
        break;
      }
    }
    if (!accepted) break;
    d = next;
    if (alpha * step.norm() < 1e-13) break;
  }
  soft_depth(q, d, s, weights);
  return d;
}

Vector3d solve_planar(std::span<const PlanarPoint> points, double length_m,
                      std::span<Vector2d> friction) {
  Vector3d u = Vector3d::Zero();
  double f0 = dissipation(points, u);
  for (int iteration = 0; iteration < kPlanarIterations; ++iteration) {
    const Rotation2 rot{std::cos(u.z()), std::sin(u.z())};
    const Vector2d shift(u.x(), u.y());
    Vector3d grad = Vector3d::Zero();
    Matrix3d hessian = Matrix3d::Zero();
    for (const PlanarPoint& p : points) {
      if (!(p.normal_n > 0.0)) continue;
      const Vector2d turned = rot.apply(p.arm);
      const Vector2d slip = turned + p.rest + shift;
      const Vector2d pulled = p.metric * slip;
      const double f = std::sqrt(slip.dot(pulled) + kSlipSmoothingM * kSlipSmoothingM);
      const Vector2d gs = pulled / f;
      const Vector2d dyaw(-turned.y(), turned.x());  // d slip / d yaw
      grad.head<2>() += p.normal_n * gs;
      grad.z() += p.normal_n * gs.dot(dyaw);
      // Hessian of sqrt(s^T M s + eps^2) in s, carried through s's Jacobian [I | dyaw]. The
      // yaw's own curvature term (gs . d^2 s / d yaw^2) is left out: it can make the matrix
      // indefinite, and the line search on the exact dissipation keeps every step a descent.
      const Matrix2d hs = (p.metric - pulled * pulled.transpose() / (f * f)) / f;
      Eigen::Matrix<double, 2, 3> jac;
      jac << 1.0, 0.0, dyaw.x(), 0.0, 1.0, dyaw.y();
      hessian += p.normal_n * jac.transpose() * hs * jac;
    }
    const double regular = 1e-12 * hessian.trace() + std::numeric_limits<double>::min();
    hessian.diagonal().array() += regular;
    const Eigen::LLT<Matrix3d> llt(hessian);
    Vector3d step = llt.info() == Eigen::Success ? Vector3d(llt.solve(-grad)) : Vector3d(-grad);
    if (!step.allFinite()) break;
    const double shift_norm = step.head<2>().norm();
    double scale = 1.0;
    if (shift_norm > kMaxShiftM) scale = std::min(scale, kMaxShiftM / shift_norm);
    if (std::abs(step.z()) > kMaxYawRad) scale = std::min(scale, kMaxYawRad / std::abs(step.z()));
    step *= scale;
    const double slope = grad.dot(step);
    if (!(slope < 0.0)) break;
    double alpha = 1.0;
    bool accepted = false;
    for (int k = 0; k < kLineSearchHalvings; ++k, alpha *= 0.5) {
      const double f1 = dissipation(points, u + alpha * step);
      if (f1 <= f0 + kArmijo * alpha * slope) {
        f0 = f1;
        accepted = true;
        break;
      }
    }
    if (!accepted) break;
    u += alpha * step;
    if (alpha * (step.head<2>().norm() + std::abs(step.z()) * length_m) < kPlanarToleranceM) break;
  }
  // The friction forces at the result.
  const Rotation2 rot{std::cos(u.z()), std::sin(u.z())};
  const Vector2d shift(u.x(), u.y());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const PlanarPoint& p = points[i];
    friction[i] = Vector2d::Zero();
    if (!(p.normal_n > 0.0)) continue;
    const Vector2d slip = rot.apply(p.arm) + p.rest + shift;
    const Vector2d pulled = p.metric * slip;
    const double f = std::sqrt(slip.dot(pulled) + kSlipSmoothingM * kSlipSmoothingM);
    friction[i] = -p.normal_n * pulled / f;
  }
  return u;
}

void relax_normals(std::span<const Vector3d> joints, std::span<const Vector3d> axes,
                   std::span<const Vector3d> contacts, std::span<const double> weights,
                   std::span<double> normals, std::span<double> torques, RelaxScratch& scratch) {
  const std::size_t m = joints.size();
  const std::size_t count = contacts.size();
  std::vector<double>& lever = scratch.lever;
  std::vector<double>& a = scratch.system;
  std::vector<double>& b = scratch.rhs;
  std::vector<double>& x = scratch.change;
  std::vector<double>& shifted = scratch.shifted;
  std::vector<std::size_t>& free = scratch.free;
  // A vertical force N at contact c adds -a . ((c - J) x z) N to the torque the motor holds
  // (joint n turns the points from 2 (n + 1) on).
  for (std::size_t n = 0; n < m; ++n) {
    for (std::size_t i = 2 * (n + 1); i < count; ++i) {
      const Vector3d arm = contacts[i] - joints[n];
      lever[n * count + i] = -(axes[n].x() * arm.y() - axes[n].y() * arm.x());
    }
  }
  // The unknowns: the loaded points' changes d (the others, off the ground, keep their ~0).
  // Minimised: |tau + K d|^2 + sum prior_i d_i^2 + penalty |C d|^2, C the total force and its two
  // horizontal moments about the centre of mass. A point the solution would make pull is held at
  // zero load (d = -N) and the others solved again: an active set that only grows, a few rounds.
  std::size_t nfree = 0;
  for (std::size_t i = 0; i < count; ++i) {
    x[i] = 0.0;
    if (weights[i] >= kRelaxUnloaded) free[nfree++] = i;
  }
  bool solved = false;
  for (int round = 0; round < kRelaxRounds && !solved && nfree > 0; ++round) {
    // The torques and the balance with the held points' changes in (the free ones' at 0).
    for (std::size_t p = 0; p < nfree; ++p) x[free[p]] = 0.0;
    double held_force = 0.0;
    double held_mx = 0.0;
    double held_my = 0.0;
    for (std::size_t n = 0; n < m; ++n) {
      double t = torques[n];
      for (std::size_t i = 2 * (n + 1); i < count; ++i) t += lever[n * count + i] * x[i];
      shifted[n] = t;
    }
    for (std::size_t i = 0; i < count; ++i) {
      held_force += x[i];
      held_mx += x[i] * contacts[i].x();
      held_my += x[i] * contacts[i].y();
    }
    // Normal equations over the free points (lower triangle).
    for (std::size_t p = 0; p < nfree; ++p) {
      const std::size_t i = free[p];
      b[p] = -kRelaxPenalty * (held_force + contacts[i].x() * held_mx + contacts[i].y() * held_my);
      for (std::size_t q = 0; q <= p; ++q) {
        const std::size_t j = free[q];
        a[p * nfree + q] = kRelaxPenalty * (1.0 + contacts[i].x() * contacts[j].x() +
                                            contacts[i].y() * contacts[j].y());
      }
      a[p * nfree + p] += kRelaxPriorM2 / (weights[i] + kRelaxWeightFloor);
    }
    for (std::size_t n = 0; n < m; ++n) {
      const double* row = &lever[n * count];
      const std::size_t first = 2 * (n + 1);
      for (std::size_t p = 0; p < nfree; ++p) {
        const std::size_t i = free[p];
        if (i < first) continue;
        b[p] -= row[i] * shifted[n];
        for (std::size_t q = 0; q <= p; ++q) {
          if (free[q] >= first) a[p * nfree + q] += row[i] * row[free[q]];
        }
      }
    }
    if (!cholesky_solve(a, b, scratch.solution, nfree)) return;
    solved = true;
    std::size_t kept = 0;
    for (std::size_t p = 0; p < nfree; ++p) {
      const std::size_t i = free[p];
      const double d = scratch.solution[p];
      if (!std::isfinite(d)) return;
      if (normals[i] + d < 0.0) {
        x[i] = -normals[i];  // held at zero load from now on
        solved = false;
      } else {
        x[i] = d;
        free[kept++] = i;
      }
    }
    nfree = kept;
  }
  for (std::size_t i = 0; i < count; ++i) {
    // Clipped only if the rounds ran out (only the torques see the small imbalance).
    const double relaxed = std::max(0.0, normals[i] + x[i]);
    x[i] = relaxed - normals[i];
    normals[i] = relaxed;
  }
  for (std::size_t n = 0; n < m; ++n) {
    double t = torques[n];
    for (std::size_t i = 2 * (n + 1); i < count; ++i) t += lever[n * count + i] * x[i];
    torques[n] = t;
  }
}

}  // namespace snake::locomotion_detail
