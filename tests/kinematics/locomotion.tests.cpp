// The locomotion model (locomotion.md): the shipped gaits, fed their ideal angles, go where the
// method says (directions and robust ratios, never exact numbers); the body rests on the ground;
// joints that lift hold more; the model is deterministic and survives bad input.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "snake/config/gait_loader.hpp"
#include "snake/config/robot_loader.hpp"
#include "snake/gait/gait_sampler.hpp"
#include "snake/gait/wave_phase.hpp"
#include "snake/kinematics/backbone.hpp"
#include "snake/kinematics/locomotion.hpp"

using namespace snake;

namespace {

const std::string kRoot = SNAKE_SOURCE_DIR;

RobotModel snake16() {
  Loaded<RobotModel> robot = load_robot_file(kRoot + "/robots/snake16.toml");
  REQUIRE(robot.ok());
  return *robot.value;
}

GaitSpec shipped_gait(const RobotModel& robot, const std::string& name) {
  Loaded<GaitLibrary> lib =
      load_gait_dir(kRoot + "/gaits", robot.module_count(), robot.even_module_axis);
  for (const Diagnostic& d : lib.diagnostics) UNSCOPED_INFO(format_diagnostic(d));
  REQUIRE(lib.ok());
  const GaitSpec* gait = lib.value->find(name);
  REQUIRE(gait != nullptr);
  return *gait;
}

/// Where a run ended, relative to where it started (the world frame: +x the head's way at the
/// start, +y the robot's left), and how the body met the ground on the way.
struct Run {
  double dx = 0.0;
  double dy = 0.0;
  double dheading_deg = 0.0;
  WorldSample last;
  /// Over every step: the deepest the model's contact points (a module's shell below its sample
  /// points at 1/4 and 3/4 of its length) went below the ground, and the farthest the lowest of
  /// them was from it.
  double deepest_contact_m = 0.0;
  double worst_lowest_m = 0.0;
  bool finite = true;

  double displacement() const { return std::hypot(dx, dy); }
};

/// The model's contact points of `s` (locomotion.cpp samples each module at 1/4 and 3/4 of its
/// length), checked against the ground.
void check_ground(const WorldSample& s, double radius_m, Run& run) {
  double lowest = std::numeric_limits<double>::max();
  for (std::size_t n = 0; n + 1 < s.body.size(); ++n) {
    for (double f : {0.25, 0.75}) {
      const double z = s.body[n].z + f * (s.body[n + 1].z - s.body[n].z) - radius_m;
      lowest = std::min(lowest, z);
    }
  }
  run.deepest_contact_m = std::min(run.deepest_contact_m, lowest);
  run.worst_lowest_m = std::max(run.worst_lowest_m, std::abs(lowest));
}

bool sample_finite(const WorldSample& s) {
  bool ok = std::isfinite(s.t_s) && std::isfinite(s.x_m) && std::isfinite(s.y_m) &&
            std::isfinite(s.heading_deg) && std::isfinite(s.speed_m_s) &&
            std::isfinite(s.distance_m) && std::isfinite(s.energy_j);
  for (const Point3& p : s.body) {
    ok = ok && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
  }
  for (double v : s.normal_share) ok = ok && std::isfinite(v);
  for (double v : s.joint_torque_nm) ok = ok && std::isfinite(v);
  return ok;
}

/// `gait`'s ideal angles (the sampler's, from gait time 0) fed to the model at `rate_hz` for
/// `seconds`. `every` (if given) sees each sample.
template <typename Each>
Run run_gait(const RobotModel& robot, const GaitSpec& gait, const LocomotionOptions& options,
             double seconds, double rate_hz, Each every) {
  const GaitSampler sampler(robot);
  GaitFrame frame(robot.module_count());
  WavePhase phase;
  phase.reset(gait, 0.0);
  sampler.sample(gait, phase, Orientation::Upright, frame);
  LocomotionModel model(robot, options, frame.desired_deg);
  const WorldSample start = model.sample();
  Run run;
  check_ground(start, options.module_radius_m, run);
  const double dt = 1.0 / rate_hz;
  const int steps = static_cast<int>(std::lround(seconds * rate_hz));
  for (int k = 0; k < steps; ++k) {
    phase.advance(gait, dt);
    sampler.sample(gait, phase, Orientation::Upright, frame);
    model.step(frame.desired_deg, dt);
    const WorldSample& s = model.sample();
    check_ground(s, options.module_radius_m, run);
    run.finite = run.finite && sample_finite(s);
    every(s);
  }
  run.last = model.sample();
  run.dx = run.last.x_m - start.x_m;
  run.dy = run.last.y_m - start.y_m;
  run.dheading_deg = run.last.heading_deg - start.heading_deg;
  return run;
}

Run run_gait(const RobotModel& robot, const GaitSpec& gait, const LocomotionOptions& options,
             double seconds = 10.0, double rate_hz = 50.0) {
  return run_gait(robot, gait, options, seconds, rate_hz, [](const WorldSample&) {});
}

/// What the tests saw: in the failure message, and printed when LOCOMOTION_REPORT is set (the
/// README's table).
void report(const char* what, const Run& r) {
  if (std::getenv("LOCOMOTION_REPORT") != nullptr)
    std::printf("%-44s dx %+.3f m  dy %+.3f m  heading %+7.1f deg  path %.3f m  energy %.1f J\n",
                what, r.dx, r.dy, r.dheading_deg, r.last.distance_m, r.last.energy_j);
  UNSCOPED_INFO(what << ": dx " << r.dx << " dy " << r.dy << " heading " << r.dheading_deg);
}

GaitSpec with_delta(GaitSpec gait, double delta_deg) {
  gait.axis(Axis::Lateral).base.phase_deg = delta_deg;
  return gait;
}

LocomotionOptions isotropic(const RobotModel& robot, double mu = 0.5) {
  LocomotionOptions o = locomotion_options(robot);
  o.friction_along = mu;
  o.friction_across = mu;
  return o;
}

}  // namespace

TEST_CASE("Linear progression moves the body forward along its length", "[locomotion]") {
  const RobotModel robot = snake16();
  const Run r = run_gait(robot, shipped_gait(robot, "linear_progression"), isotropic(robot));
  report("linear progression", r);
  CHECK(r.finite);
  CHECK(r.dx > 0.1);
  CHECK(std::abs(r.dy) < 0.3 * r.dx);
}

namespace {

/// Deterministic uniform noise in [-amplitude, amplitude] (a linear congruential generator: the
/// same sequence on every platform).
class Noise {
 public:
  explicit Noise(double amplitude) : amplitude_(amplitude) {}
  double next() {
    state_ = state_ * 6364136223846793005ULL + 1442695040888963407ULL;
    const double unit = static_cast<double>(state_ >> 11) / static_cast<double>(1ULL << 53);
    return amplitude_ * (2.0 * unit - 1.0);
  }

 private:
  double amplitude_;
  std::uint64_t state_ = 12345;
};

/// `gait`'s ideal angles, scaled by a ramp from 0 to 1 over `ramp_s` (0: none), plus `noise` on
/// every joint at every step (a servo's tracking residual), fed to the model at 50 Hz for 10 s.
Run run_noisy(const RobotModel& robot, const GaitSpec& gait, const LocomotionOptions& options,
              double ramp_s, Noise noise) {
  const GaitSampler sampler(robot);
  GaitFrame frame(robot.module_count());
  WavePhase phase;
  phase.reset(gait, 0.0);
  std::vector<double> angles(robot.module_count(), 0.0);
  const auto fill = [&](double t) {
    sampler.sample(gait, phase, Orientation::Upright, frame);
    const double ramp = ramp_s > 0.0 ? std::min(1.0, t / ramp_s) : 1.0;
    for (std::size_t n = 0; n < angles.size(); ++n)
      angles[n] = ramp * frame.desired_deg[n] + noise.next();
  };
  fill(0.0);
  LocomotionModel model(robot, options, angles);
  const WorldSample start = model.sample();
  Run run;
  const double dt = 1.0 / 50.0;
  for (int k = 1; k <= 500; ++k) {
    phase.advance(gait, dt);
    fill(k * dt);
    model.step(angles, dt);
    run.finite = run.finite && sample_finite(model.sample());
  }
  run.last = model.sample();
  run.dx = run.last.x_m - start.x_m;
  run.dy = run.last.y_m - start.y_m;
  run.dheading_deg = run.last.heading_deg - start.heading_deg;
  return run;
}

}  // namespace

// Fed exact planar angles the vertical wave stands upright; a servo's tracking residual of
// hundredths of a degree used to roll it onto its side within a second (point contacts on a line
// of troughs: no width to stand on), after which it went nowhere.
TEST_CASE("Linear progression with +-0.01 deg noise on every joint still moves forward",
          "[locomotion][linear]") {
  const RobotModel robot = snake16();
  const GaitSpec gait = shipped_gait(robot, "linear_progression");
  SECTION("from the gait's own start") {
    const Run r = run_noisy(robot, gait, isotropic(robot), 0.0, Noise(0.01));
    report("linear progression, noisy", r);
    CHECK(r.finite);
    CHECK(r.dx > 0.1);
    CHECK(std::abs(r.dy) < 0.3 * r.dx);
  }
  SECTION("ramped in from straight") {
    const Run r = run_noisy(robot, gait, isotropic(robot), 1.5, Noise(0.01));
    report("linear progression, noisy ramp from straight", r);
    CHECK(r.finite);
    CHECK(r.dx > 0.1);
    CHECK(std::abs(r.dy) < 0.3 * r.dx);
  }
}

TEST_CASE("Sidewinding moves sideways, and the other way when delta changes sign", "[locomotion]") {
  const RobotModel robot = snake16();
  const GaitSpec gait = shipped_gait(robot, "sidewinding");
  REQUIRE(gait.axis(Axis::Lateral).base.phase_deg == 45.0);  // delta as locomotion.md's table
  const Run plus = run_gait(robot, gait, isotropic(robot));
  const Run minus = run_gait(robot, with_delta(gait, -45.0), isotropic(robot));
  report("sidewinding, delta +45 deg", plus);
  report("sidewinding, delta -45 deg", minus);
  for (const Run* r : {&plus, &minus}) {
    CHECK(r->finite);
    CHECK(std::abs(r->dy) > 0.2);
    CHECK(std::abs(r->dy) > 3.0 * std::abs(r->dx));
  }
  CHECK(plus.dy > 0.0);  // toward the robot's left, as the prototype found
  CHECK(minus.dy < 0.0);
}

TEST_CASE("Rolling rolls sideways, and mirrored delta mirrors it", "[locomotion]") {
  const RobotModel robot = snake16();
  const GaitSpec gait = shipped_gait(robot, "rolling");
  REQUIRE(gait.axis(Axis::Lateral).base.phase_deg == 90.0);
  const Run plus = run_gait(robot, gait, isotropic(robot));
  const Run minus = run_gait(robot, with_delta(gait, -90.0), isotropic(robot));
  report("rolling, delta +90 deg", plus);
  report("rolling, delta -90 deg", minus);
  for (const Run* r : {&plus, &minus}) {
    CHECK(r->finite);
    CHECK(std::abs(r->dy) > 0.2);
    CHECK(std::abs(r->dy) > 2.0 * std::abs(r->dx));
  }
  // backbone.hpp: with the chain's signs, delta = +90 deg rolls toward -y.
  CHECK(plus.dy < 0.0);
  CHECK(minus.dy > 0.0);
}

TEST_CASE("Rotate in place turns on the spot, its heading unwrapped past a full turn",
          "[locomotion]") {
  const RobotModel robot = snake16();
  const GaitSpec gait = shipped_gait(robot, "rotate_in_place");
  const Run r = run_gait(robot, gait, isotropic(robot));
  report("rotate in place", r);
  CHECK(r.finite);
  CHECK(std::abs(r.dheading_deg) > 90.0);
  CHECK(r.displacement() < 0.3);
  // Twice as long: more than a full turn, counted on (a wrapped heading would stay within 180).
  double previous = 0.0;
  double largest_jump = 0.0;
  const Run longer = run_gait(robot, gait, isotropic(robot), 25.0, 50.0, [&](const WorldSample& s) {
    largest_jump = std::max(largest_jump, std::abs(s.heading_deg - previous));
    previous = s.heading_deg;
  });
  CHECK(std::abs(longer.dheading_deg) > 360.0);
  CHECK(largest_jump < 10.0);  // no jump of a turn at the wrap
}

// The shipped slithering.toml, its vertical wave half a wave from the lateral one (phase_deg 180):
// with phase 0 it went +0.10 m on 0.3 / 0.9 friction and -0.09 m on isotropic friction in this
// model (10 s, 50 Hz), too little apart for locomotion.md's claim; the file was changed to 180.
TEST_CASE("Slithering moves forward only when friction is anisotropic", "[locomotion]") {
  const RobotModel robot = snake16();
  const GaitSpec gait = shipped_gait(robot, "slithering");
  REQUIRE(gait.axis(Axis::Vertical).base.phase_deg == 180.0);
  LocomotionOptions anisotropic = isotropic(robot);
  anisotropic.friction_along = 0.3;
  anisotropic.friction_across = 0.9;
  const Run a = run_gait(robot, gait, anisotropic);
  const Run i = run_gait(robot, gait, isotropic(robot));
  report("slithering, 0.3 / 0.9", a);
  report("slithering, isotropic", i);
  CHECK(a.finite);
  CHECK(i.finite);
  CHECK(a.dx > 0.1);
  CHECK(std::abs(a.dy) < 0.3 * a.dx);
  CHECK(i.displacement() < 0.3 * a.dx);
}

TEST_CASE("Lateral undulation alone needs anisotropic friction too", "[locomotion]") {
  const RobotModel robot = snake16();
  const GaitSpec gait = shipped_gait(robot, "lateral_undulation");
  LocomotionOptions anisotropic = isotropic(robot);
  anisotropic.friction_along = 0.3;
  anisotropic.friction_across = 0.9;
  const Run a = run_gait(robot, gait, anisotropic);
  const Run i = run_gait(robot, gait, isotropic(robot));
  report("lateral undulation, 0.3 / 0.9", a);
  report("lateral undulation, isotropic", i);
  CHECK(a.dx > 0.1);
  CHECK(i.displacement() < 0.3 * a.dx);
}

TEST_CASE("Every gait keeps the body on the ground, never below it", "[locomotion]") {
  const RobotModel robot = snake16();
  for (const char* name : {"linear_progression", "sidewinding", "rolling", "rotate_in_place",
                           "slithering", "helix_rolling", "lateral_undulation"}) {
    INFO(name);
    std::size_t min_contacts = robot.module_count();
    double share_error = 0.0;
    // Checked on round shells (the test's contact points are the centreline's, r below) and on
    // the default flat bottoms, whose centreline stands up to half the footprint higher when a
    // module lies rolled (resting on one edge of its bottom), never lower.
    const bool round = GENERATE(true, false);
    LocomotionOptions options = isotropic(robot);
    if (round) options.footprint_width_m = 0.0;
    const double slack = 0.5 * options.footprint_width_m;
    INFO("footprint " << options.footprint_width_m << " m");
    const Run r =
        run_gait(robot, shipped_gait(robot, name), options, 10.0, 50.0, [&](const WorldSample& s) {
          std::size_t contacts = 0;
          double sum = 0.0;
          for (std::size_t n = 0; n < s.modules(); ++n) {
            contacts += s.contact[n];
            sum += s.normal_share[n];
          }
          min_contacts = std::min(min_contacts, contacts);
          share_error = std::max(share_error, std::abs(sum - 1.0));
        });
    CHECK(r.finite);
    CHECK(r.deepest_contact_m >= -0.001);
    CHECK(r.worst_lowest_m < 0.001 + slack);
    CHECK(min_contacts >= 1);
    CHECK(share_error < 1e-9);
  }
}

namespace {

/// A flat, straight pose with `angle_deg` at module `module`.
std::vector<double> bent(std::size_t modules, std::size_t module, double angle_deg) {
  std::vector<double> angles(modules, 0.0);
  angles[module] = angle_deg;
  return angles;
}

}  // namespace

TEST_CASE("A joint that lifts part of the body holds more torque than one lying flat",
          "[locomotion][torque]") {
  const RobotModel robot = snake16();
  REQUIRE(robot.axis_of(2, Orientation::Upright) == Axis::Vertical);
  // Joint 2 (at the tail end of module 2) turns everything behind it: +40 deg bends the body
  // concave up, so with the long rear on the ground the three head modules rise; +40 deg at
  // joint 12 raises the three tail modules.
  SECTION("head raised") {
    LocomotionModel model(robot, isotropic(robot), bent(16, 2, 40.0));
    const WorldSample& s = model.sample();
    INFO("torque at 2: " << s.joint_torque_nm[2] << ", at 8: " << s.joint_torque_nm[8]);
    CHECK(s.contact[0] == 0);
    CHECK(s.contact[8] == 1);
    CHECK(s.body[0].z > 0.1);
    // The motor holds the head up against its weight, which would flatten the bend: its torque
    // has the angle's sign.
    CHECK(s.joint_torque_nm[2] > 0.0);
    CHECK(std::abs(s.joint_torque_nm[2]) > 3.0 * std::abs(s.joint_torque_nm[8]));
    // About the weight of three modules at half their reach: m g L 1.5 cos 40.
    const double expected = 3 * robot.module_mass_kg * 9.81 * 1.5 * robot.module_length_m *
                            std::cos(40.0 * 3.14159265358979 / 180.0);
    CHECK(std::abs(s.joint_torque_nm[2]) > 0.5 * expected);
    CHECK(std::abs(s.joint_torque_nm[2]) < 2.0 * expected);
  }
  SECTION("tail raised") {
    LocomotionModel model(robot, isotropic(robot), bent(16, 12, 40.0));
    const WorldSample& s = model.sample();
    INFO("torque at 12: " << s.joint_torque_nm[12] << ", at 6: " << s.joint_torque_nm[6]);
    CHECK(s.contact[15] == 0);
    CHECK(s.body[16].z > 0.1);
    CHECK(s.joint_torque_nm[12] > 0.0);
    CHECK(std::abs(s.joint_torque_nm[12]) > 3.0 * std::abs(s.joint_torque_nm[6]));
  }
  SECTION("the last joint turns nothing") {
    LocomotionModel model(robot, isotropic(robot), bent(16, 15, 40.0));
    CHECK(model.sample().joint_torque_nm[15] == 0.0);
  }
}

namespace {

/// The model's sample points (1/4 and 3/4 along each module) of `s`, whose shells rest on the
/// ground.
std::vector<Point3> sample_points(const std::vector<Point3>& body) {
  std::vector<Point3> points;
  for (std::size_t n = 0; n + 1 < body.size(); ++n) {
    for (double f : {0.25, 0.75}) {
      points.push_back(Point3{body[n].x + f * (body[n + 1].x - body[n].x),
                              body[n].y + f * (body[n + 1].y - body[n].y),
                              body[n].z + f * (body[n + 1].z - body[n].z)});
    }
  }
  return points;
}

/// The centre of mass's height above the lowest sample point (equal masses): what the support
/// minimises.
double com_height(const WorldSample& s) {
  double sum = 0.0;
  double lowest = std::numeric_limits<double>::max();
  const std::vector<Point3> points = sample_points(s.body);
  for (const Point3& p : points) {
    sum += p.z;
    lowest = std::min(lowest, p.z);
  }
  return sum / static_cast<double>(points.size()) - lowest;
}

/// The same height for the pose `angles` lying with the links from `first_link` on flat on the
/// ground (they must be coplanar and span a plane): computed from the backbone, not the model.
double com_height_lying_on(const RobotModel& robot, const std::vector<double>& angles,
                           std::size_t first_link) {
  const std::vector<Point3> shape = backbone(robot, angles);
  auto sub = [](const Point3& a, const Point3& b) {
    return std::array<double, 3>{a.x - b.x, a.y - b.y, a.z - b.z};
  };
  const Point3& origin = shape[first_link];
  const std::array<double, 3> u = sub(shape[first_link + 1], origin);
  std::array<double, 3> normal{0.0, 0.0, 0.0};
  double best = 0.0;
  for (std::size_t k = first_link + 2; k < shape.size(); ++k) {
    const std::array<double, 3> v = sub(shape[k], origin);
    const std::array<double, 3> c{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                                  u[0] * v[1] - u[1] * v[0]};
    const double norm = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    if (norm > best) {
      best = norm;
      normal = {c[0] / norm, c[1] / norm, c[2] / norm};
    }
  }
  REQUIRE(best > 1e-6);
  double sum = 0.0;
  double low = std::numeric_limits<double>::max();
  double high = -std::numeric_limits<double>::max();
  const std::vector<Point3> points = sample_points(shape);
  for (const Point3& p : points) {
    const std::array<double, 3> r = sub(p, origin);
    const double h = r[0] * normal[0] + r[1] * normal[1] + r[2] * normal[2];
    sum += h;
    low = std::min(low, h);
    high = std::max(high, h);
  }
  // The links on the plane are the lowest points, the rest stands up on one side of it.
  REQUIRE((low > -1e-9 || high < 1e-9));
  const double mean = sum / static_cast<double>(points.size());
  return low > -1e-9 ? mean : -mean;
}

std::string contact_string(const WorldSample& s) {
  std::string c;
  for (std::uint8_t v : s.contact) c += v ? '1' : '0';
  return c;
}

/// The model brought from straight to `target` in `ramp_steps` steps at 100 Hz (as a gait's
/// ramp-in does), then held 0.2 s; `every` sees each step's sample.
template <typename Each>
WorldSample ramp_from_straight(const RobotModel& robot, const std::vector<double>& target,
                               int ramp_steps, Each every) {
  const std::size_t modules = robot.module_count();
  LocomotionModel model(robot, isotropic(robot), std::vector<double>(modules, 0.0));
  std::vector<double> angles(modules, 0.0);
  for (int k = 1; k <= ramp_steps + 20; ++k) {
    const double f = std::min(1.0, static_cast<double>(k) / ramp_steps);
    for (std::size_t n = 0; n < modules; ++n) angles[n] = f * target[n];
    model.step(angles, 0.01);
    every(k, model.sample());
  }
  return model.sample();
}

/// Joint 2 raises the head (+40 deg, as in "A joint that lifts part of the body ..."), the
/// lateral joints behind it lie in one plane: a flat body with its head up.
std::vector<double> head_raised_over(std::initializer_list<std::pair<std::size_t, double>> yaw) {
  std::vector<double> angles(16, 0.0);
  angles[2] = 40.0;
  for (const auto& [module, deg] : yaw) angles[module] = deg;
  return angles;
}

void check_flat_with_head_up(RobotModel robot, const std::vector<double>& target) {
  // The lateral joints (odd) are all behind joint 2 and bend in the plane of links 3 to 15, so
  // that plane can lie flat with the three head modules raised; it is the lowest resting state
  // and the body, lying flat and straight at the start, never has a reason to leave it: the
  // centre of mass stays well inside the flat part's support (a tripod on the raised head and
  // two bends of the body would hold it higher, 18 mm against 10 mm for the S below). So it
  // holds for any module radius and ramp rate (the support once rolled the nearly straight body
  // over at the ramp's first steps, depending on both).
  REQUIRE(robot.axis_of(2, Orientation::Upright) == Axis::Vertical);
  const double flat_height = com_height_lying_on(robot, target, 3);
  for (double radius : {0.020, 0.025, 0.0255, 0.030}) {
    for (int ramp_steps : {50, 100, 200}) {
      robot.module_radius_m = radius;
      INFO("module radius " << radius << " m, ramp over " << ramp_steps << " steps");
      int lifted_steps = 0;
      std::string first_lifted;
      const WorldSample end =
          ramp_from_straight(robot, target, ramp_steps, [&](int k, const WorldSample& s) {
            // The body behind the raised head stays on the ground all along the ramp.
            bool flat = true;
            for (std::size_t n = 4; n < 16; ++n) flat = flat && s.contact[n] == 1;
            if (!flat && lifted_steps++ == 0) {
              first_lifted = std::to_string(k) + ": " + contact_string(s);
            }
          });
      INFO("contacts at the end " << contact_string(end)
                                  << "; first step off the flat: " << first_lifted);
      CHECK(lifted_steps == 0);
      // The three head modules up, the other thirteen down.
      CHECK(contact_string(end) == std::string(3, '0') + std::string(13, '1'));
      CHECK(end.body[0].z > 0.1);
      // It rests where the centre of mass is lowest: as low as lying on the flat part allows
      // (the soft-max support tilts it by a fraction of a millimetre).
      INFO("centre of mass " << com_height(end) * 1e3 << " mm up, lying flat " << flat_height * 1e3
                             << " mm");
      CHECK(com_height(end) == Approx(flat_height).margin(0.001));
    }
  }
}

}  // namespace

TEST_CASE(
    "A flat S-shaped body with its head raised stays flat: head modules off the ground, "
    "the others on it",
    "[locomotion][support]") {
  check_flat_with_head_up(
      snake16(),
      head_raised_over({{3, 40.0}, {5, 40.0}, {7, -40.0}, {9, -40.0}, {11, 40.0}, {13, 40.0}}));
}

TEST_CASE("A flat curl with its head raised rests on the curl, head up", "[locomotion][support]") {
  check_flat_with_head_up(
      snake16(),
      head_raised_over({{3, 45.0}, {5, 45.0}, {7, 45.0}, {9, 45.0}, {11, 45.0}, {13, 45.0}}));
}

TEST_CASE("A straight back with its head raised and its tail bent flat stays on its belly",
          "[locomotion][support]") {
  // Lying on its side (the head's bend flat, the tail's raised) would hold the centre of mass
  // lower, 4.6 mm against 10.3 mm, but a quasi-static body does not roll over the ridge between:
  // on its belly the centre of mass stays inside the triangle of the back and the bent tail.
  check_flat_with_head_up(snake16(), head_raised_over({{13, 40.0}}));
}

namespace {

/// com_height() of `s`'s body turned by `angle_rad` about the horizontal axis at `axis_rad` from
/// +x, through its centre of mass: what rolling or tipping that way would do to it.
double com_height_tilted(const WorldSample& s, double axis_rad, double angle_rad) {
  const std::vector<Point3> points = sample_points(s.body);
  Point3 com{0.0, 0.0, 0.0};
  for (const Point3& p : points) {
    com.x += p.x / static_cast<double>(points.size());
    com.y += p.y / static_cast<double>(points.size());
    com.z += p.z / static_cast<double>(points.size());
  }
  // Rodrigues' rotation about the unit axis (ax, ay, 0); only the heights matter, and the axis
  // has no height, so z' = z cos + (axis x r)_z sin.
  const double ax = std::cos(axis_rad);
  const double ay = std::sin(axis_rad);
  const double c = std::cos(angle_rad);
  const double sn = std::sin(angle_rad);
  double lowest = std::numeric_limits<double>::max();
  for (const Point3& p : points) {
    const double x = p.x - com.x;
    const double y = p.y - com.y;
    const double z = p.z - com.z;
    lowest = std::min(lowest, z * c + (ax * y - ay * x) * sn);
  }
  return -lowest;
}

}  // namespace

namespace {

/// The crooked start of the next two tests (joints within 5 deg of straight) ramped over 1 s
/// into a flat curl with its head raised, then held for 0.2 s: where it ends.
WorldSample crooked_curl(const RobotModel& robot, const LocomotionOptions& options) {
  const std::vector<double> start{-3.7, -3.6, -0.5, -4.8, -1.5, 4.1,  -0.3, -4.3,
                                  0.7,  1.4,  -4.1, 0.6,  2.9,  -2.8, -0.8, -2.5};
  const std::vector<double> curl =
      head_raised_over({{3, 45.0}, {5, 45.0}, {7, 45.0}, {9, 45.0}, {11, 45.0}, {13, 45.0}});
  LocomotionModel model(robot, options, start);
  std::vector<double> angles(16, 0.0);
  for (int k = 1; k <= 120; ++k) {
    const double f = std::min(1.0, k / 100.0);
    for (std::size_t n = 0; n < 16; ++n) angles[n] = start[n] + f * (curl[n] - start[n]);
    model.step(angles, 0.01);
  }
  return model.sample();
}

}  // namespace

TEST_CASE("A curl formed from a crooked pose may rest propped on its raised head",
          "[locomotion][support]") {
  // Not every start ends flat. A body lying a few degrees off straight rests on whichever face
  // its bends give it; from this one (joints within 5 deg of straight) the curl, as it forms,
  // rolls the body downhill onto its other side, and the head's bend then points into the
  // ground: the body ends propped on its head's tip and two modules of the curl. Higher than
  // lying flat with the head up (32 mm against 10 mm) but a rest all the same: every small
  // roll or tip from there lifts the centre of mass, and getting flat would take rolling over.
  const RobotModel robot = snake16();
  const std::vector<double> curl =
      head_raised_over({{3, 45.0}, {5, 45.0}, {7, 45.0}, {9, 45.0}, {11, 45.0}, {13, 45.0}});
  // Round shells (point contacts): the modules' flat bottoms of the default options change the
  // outcome (see the next test).
  LocomotionOptions round = isotropic(robot);
  round.footprint_width_m = 0.0;
  const WorldSample end = crooked_curl(robot, round);
  const double height = com_height(end);
  INFO("contacts " << contact_string(end) << ", centre of mass " << height * 1e3 << " mm up");
  CHECK(end.contact[0] == 1);
  CHECK(end.contact[1] == 0);
  CHECK(end.contact[2] == 0);
  CHECK(height > com_height_lying_on(robot, curl, 3) + 0.01);
  for (int k = 0; k < 8; ++k) {
    const double axis = k * 3.14159265358979 / 4.0;
    INFO("tilted 5 deg about the axis at "
         << k * 45 << " deg: " << com_height_tilted(end, axis, 0.0873) * 1e3 << " mm");
    CHECK(com_height_tilted(end, axis, 0.0873) > height);
  }
}

// The same start on the modules' flat bottoms (the default footprint): rolling onto the side
// where the head's bend points down would lift the body over its bottoms' edges, so it lies flat
// on the curl with its head up.
TEST_CASE("On flat-bottomed modules the curl from a crooked pose lies flat, head up",
          "[locomotion][support]") {
  const RobotModel robot = snake16();
  const std::vector<double> curl =
      head_raised_over({{3, 45.0}, {5, 45.0}, {7, 45.0}, {9, 45.0}, {11, 45.0}, {13, 45.0}});
  const WorldSample end = crooked_curl(robot, isotropic(robot));
  const double height = com_height(end);
  INFO("contacts " << contact_string(end) << ", centre of mass " << height * 1e3 << " mm up");
  CHECK(end.contact[0] == 0);
  CHECK(end.contact[1] == 0);
  CHECK(end.contact[15] == 1);
  CHECK(height < com_height_lying_on(robot, curl, 3) + 0.002);
}

TEST_CASE("A straight body at rest stays where it is, on every module", "[locomotion]") {
  const RobotModel robot = snake16();
  const std::vector<double> straight(16, 0.0);
  LocomotionModel model(robot, locomotion_options(robot), straight);
  CHECK(model.mass_kg() == Approx(16 * robot.module_mass_kg));
  for (int k = 0; k < 100; ++k) model.step(straight, 0.02);
  const WorldSample& s = model.sample();
  CHECK(s.valid);
  CHECK(s.t_s == Approx(2.0));
  CHECK(std::hypot(s.x_m, s.y_m) < 0.001);
  CHECK(std::abs(s.heading_deg) < 0.01);
  CHECK(s.energy_j == 0.0);
  for (std::size_t n = 0; n < 16; ++n) {
    INFO("module " << n);
    CHECK(s.contact[n] == 1);
    CHECK(s.normal_share[n] == Approx(1.0 / 16).epsilon(0.01));
    CHECK(std::abs(s.joint_torque_nm[n]) < 1e-6);
  }
  // Laid along +x, head first, centreline a radius above the ground.
  CHECK(s.body[0].x == Approx(8 * robot.module_length_m));
  CHECK(s.body[16].x == Approx(-8 * robot.module_length_m));
  for (const Point3& p : s.body) CHECK(p.z == Approx(robot.module_radius_m));
}

TEST_CASE("The world shape is the backbone's shape, laid down", "[locomotion]") {
  // The model runs its own allocation-free copy of the chain's recursion: the same distances.
  const RobotModel robot = snake16();
  std::vector<double> angles(16);
  for (std::size_t n = 0; n < 16; ++n) angles[n] = 30.0 * std::sin(0.7 * static_cast<double>(n));
  const LocomotionModel model(robot, isotropic(robot), angles);
  const std::vector<Point3> shape = backbone(robot, angles);
  const std::vector<Point3>& world = model.sample().body;
  REQUIRE(world.size() == shape.size());
  auto dist = [](const Point3& a, const Point3& b) {
    return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) +
                     (a.z - b.z) * (a.z - b.z));
  };
  for (std::size_t i = 0; i < shape.size(); ++i) {
    for (std::size_t j = i + 1; j < shape.size(); ++j) {
      CHECK(dist(world[i], world[j]) == Approx(dist(shape[i], shape[j])).margin(1e-12));
    }
  }
}

TEST_CASE("The model is deterministic and survives bad input", "[locomotion]") {
  const RobotModel robot = snake16();
  const GaitSpec gait = shipped_gait(robot, "sidewinding");
  std::vector<WorldSample> first;
  std::vector<WorldSample> second;
  run_gait(robot, gait, isotropic(robot), 4.0, 50.0,
           [&](const WorldSample& s) { first.push_back(s); });
  run_gait(robot, gait, isotropic(robot), 4.0, 50.0,
           [&](const WorldSample& s) { second.push_back(s); });
  REQUIRE(first.size() == second.size());
  for (std::size_t k = 0; k < first.size(); ++k) {
    const WorldSample& a = first[k];
    const WorldSample& b = second[k];
    REQUIRE(a.x_m == b.x_m);
    REQUIRE(a.y_m == b.y_m);
    REQUIRE(a.heading_deg == b.heading_deg);
    REQUIRE(a.energy_j == b.energy_j);
    for (std::size_t n = 0; n < a.modules(); ++n) {
      REQUIRE(a.joint_torque_nm[n] == b.joint_torque_nm[n]);
      REQUIRE(a.body[n].z == b.body[n].z);
    }
  }

  SECTION("non-finite angles keep the previous ones; a bad dt moves no clock") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<double> angles(16, 10.0);
    LocomotionModel model(robot, isotropic(robot), angles);
    model.step(angles, 0.02);
    const WorldSample before = model.sample();
    std::vector<double> bad(16, nan);
    bad[3] = inf;
    bad[4] = -inf;
    model.step(bad, 0.02);
    const WorldSample& s = model.sample();
    CHECK(sample_finite(s));
    CHECK(s.t_s == Approx(0.04));
    for (std::size_t n = 0; n <= 16; ++n) {
      CHECK(s.body[n].x == Approx(before.body[n].x).margin(1e-9));
      CHECK(s.body[n].z == Approx(before.body[n].z).margin(1e-9));
    }
    // A short span keeps the modules it does not name.
    model.step(std::span<const double>(angles.data(), 4), 0.02);
    CHECK(sample_finite(model.sample()));
    // dt not finite and positive: the pose changes, time and energy stay.
    const double energy = model.sample().energy_j;
    angles.assign(16, 20.0);
    for (double dt : {nan, inf, 0.0, -0.02}) {
      model.step(angles, dt);
      angles[5] += 5.0;
    }
    CHECK(model.sample().t_s == Approx(0.06));
    CHECK(model.sample().energy_j == energy);
    CHECK(sample_finite(model.sample()));
    // Wild but finite angles still give a valid sample.
    for (int k = 0; k < 50; ++k) {
      for (std::size_t n = 0; n < 16; ++n)
        angles[n] = (k * 37 + static_cast<int>(n) * 101) % 360 - 180.0;
      model.step(angles, 0.01);
      REQUIRE(sample_finite(model.sample()));
      REQUIRE(model.sample().valid);
    }
  }

  SECTION("construction from non-finite or missing angles lays them straight") {
    std::vector<double> angles(16, std::numeric_limits<double>::quiet_NaN());
    const LocomotionModel model(robot, isotropic(robot), angles);
    CHECK(sample_finite(model.sample()));
    CHECK(model.sample().body[0].x == Approx(8 * robot.module_length_m));
    const LocomotionModel short_span(robot, isotropic(robot), std::span<const double>{});
    CHECK(short_span.sample().body[16].x == Approx(-8 * robot.module_length_m));
  }
}

TEST_CASE("The model refuses a robot without modules and options that are not physical",
          "[locomotion]") {
  const RobotModel robot = snake16();
  const std::vector<double> angles(16, 0.0);
  RobotModel empty = robot;
  empty.modules.clear();
  CHECK_THROWS_AS(LocomotionModel(empty, locomotion_options(robot), angles), std::invalid_argument);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double bad : {0.0, -1.0, nan}) {
    for (int field = 0; field < 5; ++field) {
      LocomotionOptions o = locomotion_options(robot);
      double* fields[] = {&o.friction_along, &o.friction_across, &o.module_radius_m,
                          &o.gravity_m_s2, &o.support_softness_m};
      *fields[field] = bad;
      INFO("field " << field << " = " << bad);
      CHECK_THROWS_AS(LocomotionModel(robot, o, angles), std::invalid_argument);
    }
  }
  LocomotionOptions from_profile = locomotion_options(robot);
  CHECK(from_profile.friction_along == robot.friction_along);
  CHECK(from_profile.module_radius_m == robot.module_radius_m);
}

TEST_CASE("Reset places the body again, time, distance and energy start over", "[locomotion]") {
  const RobotModel robot = snake16();
  const GaitSpec gait = shipped_gait(robot, "sidewinding");
  const GaitSampler sampler(robot);
  GaitFrame frame(16);
  WavePhase phase;
  phase.reset(gait, 0.0);
  sampler.sample(gait, phase, Orientation::Upright, frame);
  LocomotionModel model(robot, isotropic(robot), frame.desired_deg);
  const WorldSample start = model.sample();
  for (int k = 0; k < 200; ++k) {
    phase.advance(gait, 0.02);
    sampler.sample(gait, phase, Orientation::Upright, frame);
    model.step(frame.desired_deg, 0.02);
  }
  const WorldSample& s = model.sample();
  CHECK(s.t_s == Approx(4.0));
  CHECK(s.distance_m > 0.1);
  CHECK(s.energy_j > 0.0);
  // Smoothed over about a second, the speed is of the order of the mean speed.
  const double mean_speed = s.distance_m / s.t_s;
  CHECK(s.speed_m_s > 0.3 * mean_speed);
  CHECK(s.speed_m_s < 3.0 * mean_speed);
  phase.reset(gait, 0.0);
  sampler.sample(gait, phase, Orientation::Upright, frame);
  model.reset(frame.desired_deg);
  const WorldSample& r = model.sample();
  CHECK(r.t_s == 0.0);
  CHECK(r.distance_m == 0.0);
  CHECK(r.energy_j == 0.0);
  CHECK(r.speed_m_s == 0.0);
  CHECK(r.heading_deg == 0.0);
  CHECK(std::abs(r.x_m) < 1e-12);
  CHECK(std::abs(r.y_m) < 1e-12);
  for (std::size_t n = 0; n <= 16; ++n) CHECK(r.body[n].z == Approx(start.body[n].z).margin(1e-12));
}

TEST_CASE("The result hardly depends on the step rate", "[locomotion]") {
  // locomotion.md: within 5 % from 50 to 400 steps per cycle; 50 and 100 Hz here (100 and 200).
  const RobotModel robot = snake16();
  for (const char* name : {"sidewinding", "linear_progression", "rolling"}) {
    INFO(name);
    const GaitSpec gait = shipped_gait(robot, name);
    const Run slow = run_gait(robot, gait, isotropic(robot), 10.0, 50.0);
    const Run fast = run_gait(robot, gait, isotropic(robot), 10.0, 100.0);
    CHECK(std::hypot(slow.dx - fast.dx, slow.dy - fast.dy) < 0.1 * fast.displacement());
  }
}

TEST_CASE("Short robots step without trouble", "[locomotion]") {
  for (std::size_t modules : {1u, 2u, 3u, 5u}) {
    INFO(modules << " modules");
    RobotModel robot = snake16();
    robot.modules.resize(modules);
    std::vector<double> angles(modules, 0.0);
    LocomotionModel model(robot, locomotion_options(robot), angles);
    REQUIRE(sample_finite(model.sample()));
    REQUIRE(model.sample().body.size() == modules + 1);
    for (int k = 0; k < 200; ++k) {
      for (std::size_t n = 0; n < modules; ++n) {
        angles[n] = 60.0 * std::sin(0.1 * k + static_cast<double>(n));
      }
      model.step(angles, 0.02);
      REQUIRE(sample_finite(model.sample()));
    }
    double share = 0.0;
    for (double v : model.sample().normal_share) share += v;
    CHECK(share == Approx(1.0));
  }
}
