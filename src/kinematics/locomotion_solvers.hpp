// Private to src/kinematics: the locomotion model's two minimisations (support and planar slip).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace snake::locomotion_detail {

/// The down direction that locally minimises H(d) = s log(sum_i exp(d . q_i / s)), the soft-max
/// depth of the points `q` below their centre of mass (so the centre of mass's height above the
/// soft lowest points), starting from `down` (a unit vector). `weights` (one per point) receives
/// the soft-max weights at the result: each point's share of the normal force, which balance the
/// weight in force and moment at the minimum. Allocation-free.
Eigen::Vector3d solve_down(std::span<const Eigen::Vector3d> q, double softness_m,
                           Eigen::Vector3d down, std::span<double> weights);

/// One contact of the planar solve, on the ground plane.
struct PlanarPoint {
  double normal_n = 0.0;                           ///< the normal force it bears (N)
  Eigen::Vector2d arm = Eigen::Vector2d::Zero();   ///< material point - centre of mass, before
  Eigen::Vector2d rest = Eigen::Vector2d::Zero();  ///< centre of mass - where it was last step
  /// The friction metric: mu_along^2 t t^T + mu_across^2 n n^T (t the module's axis on the
  /// ground, n its normal), so that sqrt(s^T metric s) is the Coulomb force per newton of load.
  Eigen::Matrix2d metric = Eigen::Matrix2d::Identity();
};

/// The planar correction u = (dx, dy, dyaw) about the centre of mass that minimises the Coulomb
/// dissipation F(u) = sum_i N_i sqrt(s_i^T M_i s_i + eps^2), with the slip
/// s_i(u) = Rz(dyaw) arm_i + rest_i + (dx, dy): the motion for which the friction forces balance
/// in force and in moment. `length_m` scales the yaw in the convergence test. `friction` (one per
/// point) receives each contact's friction force at the result, -N_i dF_i/ds_i (N).
/// Allocation-free.
Eigen::Vector3d solve_planar(std::span<const PlanarPoint> points, double length_m,
                             std::span<Eigen::Vector2d> friction);

/// Scratch of relax_normals(), sized once (resize()) so that it allocates nothing.
struct RelaxScratch {
  std::vector<double> lever;      ///< joints x points: d torque_n / d N_i
  std::vector<double> system;     ///< free x free (row stride: the free count), then its factor
  std::vector<double> rhs;        ///< free
  std::vector<double> solution;   ///< free
  std::vector<double> change;     ///< points: each point's change of load
  std::vector<double> shifted;    ///< joints: the torques with the held points' changes
  std::vector<std::size_t> free;  ///< the points still free to share load
  void resize(std::size_t joints, std::size_t points) {
    lever.assign(joints * points, 0.0);
    system.assign(points * points, 0.0);
    rhs.assign(points, 0.0);
    solution.assign(points, 0.0);
    change.assign(points, 0.0);
    shifted.assign(joints, 0.0);
    free.assign(points, 0);
  }
};

/// The normal forces a body with (slightly) compliant joints rests on, for its joint torques.
/// The soft-max support's weights are the distribution of a rigid body (statically indeterminate
/// on a flat floor: with a raised head the shares fall off exponentially along the flat part,
/// and its joints would hold the bending moment of a beam). Real servos give a little (backlash,
/// finite stiffness), so each resting module settles onto the floor and a flat stretch carries
/// itself. This redistributes the load among the loaded points to minimise sum tau_n^2 while
/// keeping the total force and its moment (so the motion is unchanged), with a prior that holds
/// each point near its soft-max share in proportion to that share (a point off the ground stays
/// unloaded). Points 2k and 2k + 1 belong to link k; joint n turns links n + 1 and behind.
/// `joints`, `axes`: each joint's position and world axis; `contacts`: the contact points; all
/// relative to the centre of mass. `normals` (N) and `torques` (N m, as the motor holds them) are
/// updated in place; nothing changes if the system is singular.
void relax_normals(std::span<const Eigen::Vector3d> joints, std::span<const Eigen::Vector3d> axes,
                   std::span<const Eigen::Vector3d> contacts, std::span<const double> weights,
                   std::span<double> normals, std::span<double> torques, RelaxScratch& scratch);

}  // namespace snake::locomotion_detail
