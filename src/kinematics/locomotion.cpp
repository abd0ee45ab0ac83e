// The quasi-static locomotion model: where the dry run's body goes and what its joints hold.
#include "snake/kinematics/locomotion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "chain.hpp"
#include "locomotion_solvers.hpp"
#include "snake/core/angles.hpp"

namespace snake {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;
using kinematics_detail::Chain;
using locomotion_detail::PlanarPoint;

/// The speed filter's time constant (s): WorldSample::speed_m_s is "smoothed over about 1 s", so
/// a gait's within-cycle surges (0.5 Hz gaits stop and go twice a cycle) do not make it flicker.
constexpr double kSpeedTimeConstantS = 1.0;

/// The soft-max share below which a point bears no load in the planar solve (it is many support
/// widths above the ground); skipping it saves most of the solve on a gait lifting half the body.
constexpr double kLoadedShare = 1e-9;

/// The Kabsch fit's pull towards the previous rotation, relative to the shape's spread (the sum
/// of the points' squared distances from their mean): far above the fit's rounding (1e-16 of
/// it), and some 40 times below the breadth that a single 0.01 deg bend of the 16-module body
/// gives the fit (4e-8 of it), so it only decides what the shape leaves undetermined.
constexpr double kKabschPrior = 1e-9;

/// The support's soft-max width as a fraction of the body's height (the top to the bottom of its
/// sample points), so that the face it rests on stands out from the points above it at any
/// scale of the shape (see solve_step()). Bodies more than 20 mm tall keep
/// LocomotionOptions::support_softness_m; of the shipped gaits rolling, lateral undulation,
/// double linear progression and at times slithering are lower (their motion changes by a few
/// per cent of itself).
constexpr double kSoftnessPerHeight = 0.05;
/// Metres: the narrowest soft-max, for a body lying flat (its points at one height): far above
/// the heights' rounding (1e-16 m), so that their weights stay an even share, not noise.
constexpr double kMinSoftnessM = 1e-6;

/// Support solves of the placement (see place()).
constexpr int kPlacementSettlings = 5;

bool finite_positive(double v) {
  return std::isfinite(v) && v > 0.0;
}

template <typename M>
bool all_finite(const M& m) {
  return m.allFinite();
}

Point3 to_point(const Vector3d& v) {
  return Point3{v.x(), v.y(), v.z()};
}

/// Rotation by `angle` about world z.
Matrix3d rot_z(double angle) {
  return Eigen::AngleAxisd(angle, Vector3d::UnitZ()).toRotationMatrix();
}

}  // namespace

LocomotionOptions locomotion_options(const RobotModel& robot) {
  LocomotionOptions o;
  o.friction_along = robot.friction_along;
  o.friction_across = robot.friction_across;
  o.module_radius_m = robot.module_radius_m;
  o.footprint_width_m = robot.module_footprint_m;
  return o;
}

struct LocomotionModel::State {
  // ---- The robot, fixed at construction --------------------------------------------------------
  std::size_t modules = 0;
  double length_m = 0.0;
  double mass_kg = 0.0;
  double sample_mass_kg = 0.0;  ///< each of the two sample points of a module carries half of it
  LocomotionOptions options;
  std::vector<Vector3d> joint_axis;  ///< each module's joint axis in its own link frame

  // ---- The committed state (the pose of the last successful step) ------------------------------
  std::vector<double> angles_deg;
  Matrix3d body_rotation = Matrix3d::Identity();  ///< chain frame -> world
  Vector3d body_offset = Vector3d::Zero();
  std::vector<Vector3d> world_samples;  ///< sample points' centres in the world
  std::vector<Matrix3d> world_links;    ///< each link's frame in the world
  /// Where each sample point's contact lies across its flat bottom, from its centre (world): the
  /// load-weighted mean of its two feet, so that the next step measures slip from there.
  std::vector<Vector3d> world_feet;
  double heading_rad = 0.0;          ///< unwrapped
  double heading_wrapped_rad = 0.0;  ///< the last raw atan2, for unwrapping
  WorldSample sample;

  // ---- Scratch, sized once so that step() allocates nothing ------------------------------------
  std::vector<double> new_angles_deg;
  Chain chain;                       ///< the new pose's chain, in the chain frame
  std::vector<Vector3d> samples;     ///< the new pose's sample points in the chain frame
  std::vector<Vector3d> candidate;   ///< the new pose's sample points in the world
  std::vector<Vector3d> relative;    ///< ... relative to the centre of mass
  std::vector<double> weights;       ///< the support's soft-max weights (normal-force shares)
  std::vector<Vector3d> sides;       ///< each sample's half footprint, along its module's y (world)
  std::vector<Vector3d> feet;        ///< each sample's two feet (centre +- side), relative to COM
  std::vector<double> foot_weights;  ///< the support's soft-max weights of the feet
  std::vector<Vector3d> new_feet;    ///< the new pose's contact offsets (see world_feet)
  std::vector<PlanarPoint> planar;   ///< the planar solve's per-point data
  std::vector<Vector2d> friction;    ///< friction force at each contact point (N)
  std::vector<double> torques;
  std::vector<Vector3d> joints;    ///< joint positions relative to the centre of mass
  std::vector<Vector3d> axes;      ///< joint axes in the world
  std::vector<Vector3d> contacts;  ///< contact points relative to the centre of mass
  std::vector<double> normals;     ///< each point's normal force for the torques (relaxed), N
  locomotion_detail::RelaxScratch relax;

  State(const RobotModel& robot, const LocomotionOptions& o);
  void fill_chain(std::span<const double> angles);
  void place(std::span<const double> angles);
  bool solve_step(double dt_s, bool advance_time);
  void commit_sample(const Vector3d& com_world);
};

LocomotionModel::State::State(const RobotModel& robot, const LocomotionOptions& o)
    : modules(robot.module_count()),
      length_m(robot.module_length_m),
      mass_kg(static_cast<double>(robot.module_count()) * robot.module_mass_kg),
      sample_mass_kg(robot.module_mass_kg / 2.0),
      options(o) {
  if (modules == 0) throw std::invalid_argument("locomotion model: the robot has no modules");
  if (!finite_positive(robot.module_length_m) || !finite_positive(robot.module_mass_kg)) {
    throw std::invalid_argument(
        "locomotion model: module length and mass must be finite and positive");
  }
  if (!finite_positive(o.friction_along) || !finite_positive(o.friction_across) ||
      !finite_positive(o.module_radius_m) || !finite_positive(o.gravity_m_s2) ||
      !finite_positive(o.support_softness_m) || !std::isfinite(o.contact_height_m) ||
      !std::isfinite(o.footprint_width_m) || o.footprint_width_m < 0.0) {
    throw std::invalid_argument(
        "locomotion model: friction, module radius, gravity and support softness must be finite "
        "and positive, the contact height finite, the footprint width finite and >= 0");
  }
  joint_axis.reserve(modules);
  for (std::size_t n = 0; n < modules; ++n) {
    // Built axes (Upright): the model is physics; the console's on-side role swap is a naming of
    // the same joints, not a different robot.
    joint_axis.push_back(robot.axis_of(n, Orientation::Upright) == Axis::Vertical
                             ? Vector3d::UnitY()
                             : Vector3d::UnitZ());
  }
  angles_deg.assign(modules, 0.0);
  new_angles_deg.assign(modules, 0.0);
  world_samples.assign(2 * modules, Vector3d::Zero());
  world_links.assign(modules, Matrix3d::Identity());
  chain.points.assign(modules + 1, Vector3d::Zero());
  chain.frames.assign(modules, Matrix3d::Identity());
  samples.assign(2 * modules, Vector3d::Zero());
  candidate.assign(2 * modules, Vector3d::Zero());
  relative.assign(2 * modules, Vector3d::Zero());
  weights.assign(2 * modules, 0.0);
  sides.assign(2 * modules, Vector3d::Zero());
  feet.assign(4 * modules, Vector3d::Zero());
  foot_weights.assign(4 * modules, 0.0);
  new_feet.assign(2 * modules, Vector3d::Zero());
  world_feet.assign(2 * modules, Vector3d::Zero());
  planar.assign(2 * modules, PlanarPoint{});
  friction.assign(2 * modules, Vector2d::Zero());
  torques.assign(modules, 0.0);
  joints.assign(modules, Vector3d::Zero());
  axes.assign(modules, Vector3d::Zero());
  contacts.assign(2 * modules, Vector3d::Zero());
  normals.assign(2 * modules, 0.0);
  relax.resize(modules, 2 * modules);
  sample.resize(modules);
}

/// kinematics_detail::chain() (backbone.cpp) into the preallocated chain, so that a step does not
/// allocate: the same recursion, frame_{n+1} = frame_n * translate(-L x) * rotate(axis_n, angle_n),
/// started at the head. The sample points sit at 1/4 and 3/4 of each link: two per module, so a
/// module resting on one end (the other lifted) still carries load near its true contact.
void LocomotionModel::State::fill_chain(std::span<const double> angles) {
  Matrix3d frame = Matrix3d::Identity();
  Vector3d position = Vector3d::Zero();
  chain.points[0] = position;
  for (std::size_t n = 0; n < modules; ++n) {
    chain.frames[n] = frame;
    const Vector3d forward = frame.col(0);
    samples[2 * n] = position - 0.25 * length_m * forward;
    samples[2 * n + 1] = position - 0.75 * length_m * forward;
    position -= length_m * forward;
    chain.points[n + 1] = position;
    frame = frame * Eigen::AngleAxisd(deg_to_rad(angles[n]), joint_axis[n]).toRotationMatrix();
  }
}

/// The constructor's and reset()'s placement: the shape laid down by the support solve from the
/// body's own mean up, then turned and moved so that its mean axis is along +x and its centre of
/// mass at the origin.
void LocomotionModel::State::place(std::span<const double> angles) {
  for (std::size_t n = 0; n < modules; ++n) {
    const double a = n < angles.size() ? angles[n] : 0.0;
    angles_deg[n] = std::isfinite(a) ? a : 0.0;
  }
  new_angles_deg = angles_deg;
  fill_chain(angles_deg);
  const kinematics_detail::BodyFrame frame = kinematics_detail::body_frame(chain, length_m);
  Matrix3d to_body;
  to_body.row(0) = frame.x.transpose();
  to_body.row(1) = frame.y.transpose();
  to_body.row(2) = frame.z.transpose();
  body_rotation = to_body;
  body_offset = -to_body * frame.origin;
  // The support solve measures slip against the previous sample points: here they are the pose
  // itself, so the planar solve has nothing to do and the body only settles.
  for (std::size_t i = 0; i < samples.size(); ++i) {
    world_samples[i] = body_rotation * samples[i] + body_offset;
  }
  for (std::size_t n = 0; n < modules; ++n) world_links[n] = body_rotation * chain.frames[n];
  for (Vector3d& f : world_feet) f = Vector3d::Zero();
  heading_rad = 0.0;
  heading_wrapped_rad = 0.0;
  // Settled a few times over: the support's soft-max width follows the body's height as it
  // stands, so a body laid down from far off (its own frame rolled well away from its rest, as
  // the flat bottom's feet make likely) rests at a slightly different tilt once it is down; each
  // settling shrinks that some fifty-fold, so the first step() of an unchanged pose holds still.
  bool settled = true;
  for (int k = 0; k < kPlacementSettlings && settled; ++k) settled = solve_step(0.0, false);
  if (!settled) {
    // A pose whose solve fails (it should not): lay it down as the body frame has it.
    body_rotation = to_body;
    body_offset = -to_body * frame.origin;
  }
  // Turn the settled body so that its mean axis on the ground is +x, about the centre of mass,
  // then move the centre of mass to the origin.
  Vector3d com = Vector3d::Zero();
  for (const Vector3d& s : samples) com += body_rotation * s + body_offset;
  com /= static_cast<double>(samples.size());
  const Vector3d axis = body_rotation * frame.x;
  const double yaw = std::hypot(axis.x(), axis.y()) > 1e-9 ? std::atan2(axis.y(), axis.x()) : 0.0;
  const Matrix3d turn = rot_z(-yaw);
  const Vector3d com_ground(com.x(), com.y(), 0.0);
  body_rotation = turn * body_rotation;
  body_offset = turn * (body_offset - com_ground);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    world_samples[i] = body_rotation * samples[i] + body_offset;
  }
  for (std::size_t n = 0; n < modules; ++n) world_links[n] = body_rotation * chain.frames[n];
  for (Vector3d& f : world_feet) f = turn * f;
  heading_rad = 0.0;
  heading_wrapped_rad = 0.0;
  sample.t_s = 0.0;
  sample.distance_m = 0.0;
  sample.energy_j = 0.0;
  sample.speed_m_s = 0.0;
  commit_sample(Vector3d(0.0, 0.0, com.z()));
  heading_rad = 0.0;  // exactly, not the rounding of the turn above
  sample.heading_deg = 0.0;
}

/// One step from the committed pose to the shape in `chain`/`samples` (already filled), steps 2 to
/// 5 of locomotion.md. Writes the committed state and the sample only when every number came out
/// finite; returns false (nothing changed) otherwise.
bool LocomotionModel::State::solve_step(double dt_s, bool advance_time) {
  const std::size_t count = samples.size();
  const double r = options.module_radius_m;

  // 2. The virtual chassis: the rigid motion that best carries the new shape onto the previous
  // world points (Kabsch, equal masses), so a change of shape alone does not move the body.
  Vector3d mean_new = Vector3d::Zero();
  Vector3d mean_old = Vector3d::Zero();
  for (std::size_t i = 0; i < count; ++i) {
    mean_new += samples[i];
    mean_old += world_samples[i];
  }
  mean_new /= static_cast<double>(count);
  mean_old /= static_cast<double>(count);
  Matrix3d cross = Matrix3d::Zero();
  double spread = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    cross += (samples[i] - mean_new) * (world_samples[i] - mean_old).transpose();
    spread += (samples[i] - mean_new).squaredNorm();
  }
  // The fit alone leaves the turn about the body's axis undetermined when the previous shape is
  // a straight line (every ramp from straight starts there): the SVD would pick a roll from
  // rounding and lay the new bends down on whatever side that gives. A faint pull towards the
  // previous rotation (maximising tr(R cross) + prior tr(R previous^T)) keeps the body's own
  // frame where it was in that direction, and is lost in the fit wherever the shape has any
  // breadth to fit by.
  cross += kKabschPrior * spread * body_rotation.transpose();
  const Eigen::JacobiSVD<Matrix3d> svd(cross, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Matrix3d fix = Matrix3d::Identity();
  fix(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  Matrix3d rotation = svd.matrixV() * fix * svd.matrixU().transpose();
  Vector3d offset = mean_old - rotation * mean_new;

  // 3. Support: the down direction that minimises the centre of mass's height above the soft-max
  // lowest points, from the previous down (world -z).
  Vector3d com = Vector3d::Zero();
  for (std::size_t i = 0; i < count; ++i) {
    candidate[i] = rotation * samples[i] + offset;
    com += candidate[i];
  }
  com /= static_cast<double>(count);
  double top = -std::numeric_limits<double>::max();
  double bottom = std::numeric_limits<double>::max();
  for (std::size_t i = 0; i < count; ++i) {
    relative[i] = candidate[i] - com;
    top = std::max(top, candidate[i].z());
    bottom = std::min(bottom, candidate[i].z());
  }
  // The soft-max resolves the support only where the points' heights differ by several of its
  // widths. A nearly straight body (the first steps of a ramp from straight) stands a fraction
  // of a millimetre tall: to a 1 mm soft-max it is a cloud, laid along its flattest direction
  // whatever its faces (a straight back with a raised head and a bent tail rolled 74 deg at
  // the first step and back over the next eight). So the width is held to a fraction of the
  // body's height as well, which keeps the support's landscape the same at every scale.
  const double softness = std::min(options.support_softness_m,
                                   std::max(kMinSoftnessM, kSoftnessPerHeight * (top - bottom)));
  // Each sample stands on its flat bottom's two edges (feet), half the footprint to either side
  // along its module's y, fixed in the module: rolling the body lifts one foot and lowers the
  // other, so a body standing on a line of troughs has a strip's width to balance on. (Feet kept
  // level whatever the module's roll would leave the roll as free as on point contacts.)
  const double half_foot = 0.5 * options.footprint_width_m;
  Vector3d down;
  Vector3d support = Vector3d::Zero();
  if (half_foot > 0.0) {
    for (std::size_t i = 0; i < count; ++i) {
      sides[i] = half_foot * (rotation * chain.frames[i / 2].col(1));
      feet[2 * i] = relative[i] + sides[i];
      feet[2 * i + 1] = relative[i] - sides[i];
    }
    down = locomotion_detail::solve_down(feet, softness, -Vector3d::UnitZ(), foot_weights);
    for (std::size_t i = 0; i < count; ++i) {
      const double a = foot_weights[2 * i];
      const double b = foot_weights[2 * i + 1];
      weights[i] = a + b;
      support += a * (candidate[i] + sides[i]) + b * (candidate[i] - sides[i]);
    }
  } else {
    down = locomotion_detail::solve_down(relative, softness, -Vector3d::UnitZ(), weights);
    for (std::size_t i = 0; i < count; ++i) support += weights[i] * candidate[i];
  }
  // Tip the body about its support point, where the ground holds it (no slip from tipping).
  const Matrix3d tip =
      Eigen::Quaterniond::FromTwoVectors(down, -Vector3d::UnitZ()).toRotationMatrix();
  rotation = tip * rotation;
  offset = tip * (offset - support) + support;
  double lowest = std::numeric_limits<double>::max();
  for (std::size_t i = 0; i < count; ++i) {
    candidate[i] = rotation * samples[i] + offset;
    // The contact: the load-weighted foot (the lower one, or the middle of a level bottom).
    new_feet[i] = Vector3d::Zero();
    if (half_foot > 0.0) {
      sides[i] = tip * sides[i];
      const double a = foot_weights[2 * i];
      const double b = foot_weights[2 * i + 1];
      const double share = a + b > 0.0 ? (a - b) / (a + b) : (sides[i].z() < 0.0 ? 1.0 : -1.0);
      new_feet[i] = share * sides[i];
    }
    lowest = std::min(lowest, candidate[i].z() - std::abs(sides[i].z()));
  }
  // The contact points (centreline + r down) on z = 0; the lowest exactly, the others above.
  offset.z() -= lowest - r;
  com = Vector3d::Zero();
  for (std::size_t i = 0; i < count; ++i) {
    candidate[i].z() -= lowest - r;
    com += candidate[i];
  }
  com /= static_cast<double>(count);

  // 4. Planar motion. Slip is measured at the MATERIAL point of each module's shell that touched
  // the ground last step (r below the old centre), carried by the link's rotation since then: a
  // module turning about its own axis then slips at its contact unless it rolls, which is what
  // makes the rolling gait (and partly sidewinding) move.
  const Vector2d centre(com.x(), com.y());
  const double weight_n = mass_kg * options.gravity_m_s2;
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t n = i / 2;
    const Matrix3d link = rotation * chain.frames[n];
    const Vector3d carried =
        link * (world_links[n].transpose() * (world_feet[i] - Vector3d(0.0, 0.0, r)));
    const Vector3d material = candidate[i] + carried;
    PlanarPoint& p = planar[i];
    // Points off the ground (a share below 1e-9) are left out of the solve: they slip freely.
    p.normal_n = weights[i] >= kLoadedShare ? weights[i] * weight_n : 0.0;
    p.arm = Vector2d(material.x(), material.y()) - centre;
    p.rest = centre - Vector2d(world_samples[i].x() + world_feet[i].x(),
                               world_samples[i].y() + world_feet[i].y());
    Vector2d along(link(0, 0), link(1, 0));
    const double norm = along.norm();
    // A module standing upright has no direction on the ground: its friction is taken as the
    // mean of the two (it bears little load that way anyway).
    along = norm > 1e-9 ? Vector2d(along / norm) : Vector2d::UnitX();
    const Vector2d across(-along.y(), along.x());
    const double mu_along = norm > 1e-9 ? options.friction_along
                                        : 0.5 * (options.friction_along + options.friction_across);
    const double mu_across = norm > 1e-9 ? options.friction_across : mu_along;
    p.metric = mu_along * mu_along * along * along.transpose() +
               mu_across * mu_across * across * across.transpose();
  }
  const Vector3d u =
      locomotion_detail::solve_planar(planar, length_m * static_cast<double>(modules), friction);
  const Matrix3d yaw = rot_z(u.z());
  const Vector3d pivot(centre.x(), centre.y(), 0.0);
  rotation = yaw * rotation;
  offset = yaw * (offset - pivot) + pivot + Vector3d(u.x(), u.y(), 0.0);
  for (std::size_t i = 0; i < count; ++i) {
    candidate[i] = rotation * samples[i] + offset;
    new_feet[i] = yaw * new_feet[i];
  }
  com = yaw * (com - pivot) + pivot + Vector3d(u.x(), u.y(), 0.0);

  // 5. Joint torques: for joint n (at chain point n + 1, turning the links behind it) the moment
  // of the external forces on those links about the joint's axis; the motor holds its opposite.
  // Accumulated from the tail, about the centre of mass (small arms, little cancellation).
  Vector3d force = Vector3d::Zero();
  Vector3d moment = Vector3d::Zero();
  const Vector3d gravity(0.0, 0.0, -sample_mass_kg * options.gravity_m_s2);
  for (std::size_t k = modules; k-- > 0;) {
    joints[k] = rotation * chain.points[k + 1] + offset - com;
    axes[k] = rotation * chain.frames[k] * joint_axis[k];
    torques[k] = -axes[k].dot(moment - joints[k].cross(force));
    for (std::size_t i = 2 * k; i < 2 * k + 2; ++i) {
      const Vector3d centre_arm = candidate[i] - com;
      contacts[i] = centre_arm + new_feet[i] - Vector3d(0.0, 0.0, r);
      normals[i] = planar[i].normal_n;
      const Vector3d ground(friction[i].x(), friction[i].y(), normals[i]);
      force += gravity + ground;
      moment += centre_arm.cross(gravity) + contacts[i].cross(ground);
    }
  }
  // The soft-max shares are a rigid body's; the joints hold what a body whose resting modules
  // settle onto the floor holds (see relax_normals()).
  locomotion_detail::relax_normals(joints, axes, contacts, weights, normals, torques, relax);

  bool finite = all_finite(rotation) && all_finite(offset) && all_finite(com);
  for (double t : torques) finite = finite && std::isfinite(t);
  for (double w : normals) finite = finite && std::isfinite(w);
  if (!finite) return false;

  // Commit.
  body_rotation = rotation;
  body_offset = offset;
  const Vector3d old_com_sum = [&] {
    Vector3d c = Vector3d::Zero();
    for (const Vector3d& s : world_samples) c += s;
    return Vector3d(c / static_cast<double>(count));
  }();
  for (std::size_t i = 0; i < count; ++i) {
    world_samples[i] = candidate[i];
    world_feet[i] = new_feet[i];
  }
  for (std::size_t n = 0; n < modules; ++n) world_links[n] = rotation * chain.frames[n];
  double work = 0.0;
  for (std::size_t n = 0; n < modules; ++n) {
    work += std::abs(torques[n] * deg_to_rad(new_angles_deg[n] - angles_deg[n]));
  }
  angles_deg = new_angles_deg;
  if (advance_time) sample.energy_j += work;
  const Vector2d moved(com.x() - old_com_sum.x(), com.y() - old_com_sum.y());
  sample.distance_m += moved.norm();
  if (advance_time) {
    sample.t_s += dt_s;
    const double blend = 1.0 - std::exp(-dt_s / kSpeedTimeConstantS);
    sample.speed_m_s += blend * (moved.norm() / dt_s - sample.speed_m_s);
  }
  commit_sample(com);
  return true;
}

/// The sample's per-step fields from the committed pose.
void LocomotionModel::State::commit_sample(const Vector3d& com_world) {
  sample.valid = true;
  sample.x_m = com_world.x();
  sample.y_m = com_world.y();
  const kinematics_detail::BodyFrame frame = kinematics_detail::body_frame(chain, length_m);
  const Vector3d axis = body_rotation * frame.x;
  if (std::hypot(axis.x(), axis.y()) > 1e-9) {
    // Unwrapped: the change since the last step taken the short way round.
    const double raw = std::atan2(axis.y(), axis.x());
    heading_rad += std::remainder(raw - heading_wrapped_rad, 2.0 * std::numbers::pi);
    heading_wrapped_rad = raw;
  }
  sample.heading_deg = rad_to_deg(heading_rad);
  for (std::size_t n = 0; n <= modules; ++n) {
    sample.body[n] = to_point(body_rotation * chain.points[n] + body_offset);
  }
  const double r = options.module_radius_m;
  double total = 0.0;
  for (double v : normals) total += v;
  for (std::size_t n = 0; n < modules; ++n) {
    // The lower edge of the module's flat bottom.
    const double edge = 0.5 * options.footprint_width_m * std::abs(world_links[n](2, 1));
    const double low = std::min(world_samples[2 * n].z(), world_samples[2 * n + 1].z()) - edge - r;
    sample.contact[n] = low <= options.contact_height_m ? 1 : 0;
    sample.normal_share[n] = total > 0.0 ? (normals[2 * n] + normals[2 * n + 1]) / total
                                         : weights[2 * n] + weights[2 * n + 1];
    sample.joint_torque_nm[n] = torques[n];
  }
}

LocomotionModel::LocomotionModel(const RobotModel& robot, const LocomotionOptions& options,
                                 std::span<const double> angles_deg)
    : state_(std::make_unique<State>(robot, options)) {
  state_->place(angles_deg);
}

LocomotionModel::~LocomotionModel() = default;
LocomotionModel::LocomotionModel(LocomotionModel&&) noexcept = default;
LocomotionModel& LocomotionModel::operator=(LocomotionModel&&) noexcept = default;

void LocomotionModel::step(std::span<const double> angles_deg, double dt_s) {
  State& s = *state_;
  for (std::size_t n = 0; n < s.modules; ++n) {
    const double a = n < angles_deg.size() ? angles_deg[n] : s.angles_deg[n];
    s.new_angles_deg[n] = std::isfinite(a) ? a : s.angles_deg[n];
  }
  const bool advance = finite_positive(dt_s);
  s.fill_chain(s.new_angles_deg);
  if (!s.solve_step(advance ? dt_s : 0.0, advance)) {
    // The previous pose stands; only the clock moves on, so the sample stays valid and current.
    if (advance) s.sample.t_s += dt_s;
  }
}

void LocomotionModel::reset(std::span<const double> angles_deg) {
  state_->place(angles_deg);
}

const WorldSample& LocomotionModel::sample() const {
  return state_->sample;
}

const LocomotionOptions& LocomotionModel::options() const {
  return state_->options;
}

double LocomotionModel::mass_kg() const {
  return state_->mass_kg;
}

}  // namespace snake
