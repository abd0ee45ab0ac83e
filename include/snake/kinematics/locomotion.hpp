#pragma once

#include <cstddef>
#include <memory>
#include <span>

#include "snake/core/world_sample.hpp"
#include "snake/model/robot_model.hpp"

namespace snake {

/// How the body meets the ground. Coulomb coefficients (friction force / normal force) for slip
/// along a module's axis and across it; equal values are isotropic friction. Defaults come from
/// the robot profile (RobotModel::friction_along/across), a terrain file overrides them.
struct LocomotionOptions {
  double friction_along = 0.5;
  double friction_across = 0.5;
  /// Radius of a module's round shell (m): the contact point is this far below the centreline,
  /// so a module that turns about its own axis rolls over the ground (rolling gait) instead of
  /// spinning in place.
  double module_radius_m = 0.025;
  /// Width of a module's flat bottom (m): the shell is modelled as two round shells of
  /// module_radius_m side by side, this far apart along the module's pitch axis (its y, fixed in
  /// the module), a stadium in section rather than a circle. A body standing on a line of
  /// contacts (linear progression's vertical wave on its troughs) then stands on a strip and has
  /// to lift its centre of mass over the strip's edge to roll onto its side, as a real module's
  /// boxy shell does; on round point contacts the slightest crookedness (a servo's 0.01 deg
  /// residual) topples it (locomotion.md's MuJoCo note: single capsules topple, two side by side
  /// stay upright). The soft-max support blurs the strip's edges: standing on it is stable only
  /// while (w/2)^2 / support_softness_m exceeds the centre of mass's height above the contacts,
  /// so w > 2 sqrt(softness x height), 11 mm for linear progression's 30 mm arch at 1 mm (10 mm
  /// toppled in replays, 20 mm holds up to a 100 mm arch). Finite and >= 0; 0 is the round
  /// shell of point contacts.
  double footprint_width_m = 0.02;
  double gravity_m_s2 = 9.81;
  /// The soft-max width of the support (locomotion.md step 3): points within a few of these of
  /// the lowest share the weight, so contact changes smoothly. The widest: a body lower than 20
  /// of these uses a twentieth of its height, so that a nearly straight one still rests on its
  /// faces rather than on a blur of them.
  double support_softness_m = 0.001;
  /// A module touches the ground (WorldSample::contact) when its contact point is within this
  /// of the ground.
  double contact_height_m = 0.003;
};

/// The options a robot profile gives (its friction and module radius).
LocomotionOptions locomotion_options(const RobotModel& robot);

/// The quasi-static locomotion model of the dry run (shared/reference/locomotion.md): where the
/// body goes on flat ground and what each joint holds, from the joint angles the simulated
/// servos actually reach (so tracking lag and faults show in the motion). Per step:
/// 1. forward kinematics of the alternating-axis chain (RobotModel::even_module_axis as built;
///    the model is physics, the console's on-side role swap does not enter it), two sample
///    points per module;
/// 2. the new shape fitted onto the previous world points (Kabsch: a virtual chassis), so only
///    the change of shape moves the body;
/// 3. support under gravity: the down direction that locally minimises the height of the centre
///    of mass above the soft-max lowest points (tipping and rolling), whose weights are the
///    modules' normal forces;
/// 4. planar motion (dx, dy, dyaw) minimising Coulomb dissipation sum N_i |slip_i| under the
///    anisotropic (elliptic) friction metric, slip measured at each module's contact point on
///    its shell: a damped Newton solve with line search;
/// 5. each joint's quasi-static torque: gravity on the modules behind it, their normal and
///    friction forces, about the joint's world axis.
///
/// Pure and deterministic (no clock, no randomness; time only through step()); allocation-free
/// after construction. Not thread-safe: one owner.
class LocomotionModel {
 public:
  /// Places the body at rest on the ground in the pose `angles_deg` (one per module, degrees;
  /// non-finite or missing angles count as 0), centre of mass at (0, 0), mean axis along +x.
  /// Throws std::invalid_argument for a robot without modules or options that are not finite
  /// and positive (friction, radius, gravity, softness) or a footprint width that is negative or
  /// not finite.
  LocomotionModel(const RobotModel& robot, const LocomotionOptions& options,
                  std::span<const double> angles_deg);
  ~LocomotionModel();
  LocomotionModel(LocomotionModel&&) noexcept;
  LocomotionModel& operator=(LocomotionModel&&) noexcept;

  /// The body takes the pose `angles_deg` (non-finite angles keep the module's previous angle)
  /// `dt_s` seconds after the previous step (ignored when not finite and positive: the pose
  /// changes, the time and the energy do not advance).
  void step(std::span<const double> angles_deg, double dt_s);
  /// Places the body as the constructor does, with time, distance and energy back at 0.
  void reset(std::span<const double> angles_deg);

  /// The newest state; valid from construction on.
  const WorldSample& sample() const;
  const LocomotionOptions& options() const;
  /// The body's mass (modules x module mass), kg.
  double mass_kg() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace snake
