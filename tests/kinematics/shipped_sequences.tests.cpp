// The shipped sequences (gaits/stairs.toml, gap_crossing.toml, head_camera_scan.toml) on the robot
// they are written for: every keyframe stands on its declared base at every parameter's min,
// value and max, within the joints' limits and speeds, and the parameters re-target the poses
// as the files say.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "snake/config/gait_loader.hpp"
#include "snake/config/robot_loader.hpp"
#include "snake/gait/sequence_player.hpp"
#include "snake/kinematics/statics.hpp"

using namespace snake;
using Catch::Matchers::WithinAbs;

namespace {

const std::string kRoot = SNAKE_SOURCE_DIR;
constexpr double kPi = 3.14159265358979323846;
/// The least margin a shipped keyframe keeps (m). A cantilever of seven modules over a base of
/// nine (the gap's) leaves about 18 mm; the modules' own width, not modelled, adds more.
constexpr double kMinMarginM = 0.015;

RobotModel snake16() {
  Loaded<RobotModel> robot = load_robot_file(kRoot + "/robots/snake16.toml");
  REQUIRE(robot.ok());
  return *robot.value;
}

GaitLibrary library(const RobotModel& robot) {
  Loaded<GaitLibrary> lib =
      load_gait_dir(kRoot + "/gaits", robot.module_count(), robot.even_module_axis);
  for (const Diagnostic& d : lib.diagnostics) UNSCOPED_INFO(format_diagnostic(d));
  REQUIRE(lib.ok());
  return *lib.value;
}

/// Every combination of each parameter at its min, value and max.
std::vector<std::vector<double>> parameter_grid(const SequenceSpec& spec) {
  std::vector<std::vector<double>> grid{{}};
  for (const SequenceParam& p : spec.params) {
    std::vector<std::vector<double>> next;
    for (const std::vector<double>& partial : grid) {
      for (double v : {p.range.min, p.value, p.range.max}) {
        next.push_back(partial);
        next.back().push_back(v);
      }
    }
    grid = next;
  }
  return grid;
}

/// The statics of the keyframe named `name` in phase `phase` at `params`.
PoseStatics keyframe_statics(const SequenceSpec& spec, const RobotModel& robot,
                             const std::string& phase, const std::string& name,
                             const std::vector<double>& params) {
  for (const KeyframePose& pose : keyframe_poses(spec, params)) {
    const SequencePhase& ph = spec.phases[pose.phase];
    const Keyframe& k = ph.keyframes[pose.keyframe];
    if (ph.name == phase && k.name == name) {
      return pose_statics(robot, pose.angles_deg, k.base_modules);
    }
  }
  FAIL("no keyframe '" << name << "' in phase '" << phase << "' of " << spec.name);
  return {};
}

double horizontal(const Point3& a, const Point3& b, double dx, double dy) {
  return (a.x - b.x) * dx + (a.y - b.y) * dy;
}

}  // namespace

TEST_CASE("Every shipped sequence stands on its declared base at its parameters' min, value, max",
          "[statics][shipped]") {
  const RobotModel robot = snake16();
  const GaitLibrary lib = library(robot);
  for (const char* name : {"stairs", "gap_crossing", "head_camera_scan"}) {
    const SequenceSpec* spec = lib.find_sequence(name);
    REQUIRE(spec != nullptr);
    for (const std::vector<double>& params : parameter_grid(*spec)) {
      INFO(name << " at parameters " << ::Catch::Detail::stringify(params));
      const SequencePreflight check = preflight_sequence(*spec, robot, params);
      CHECK(check.ok());
      // The moves are slow enough that the plan never needs to stretch them, and far from the
      // joints' speed: a smooth move peaks above its mean.
      CHECK(check.stretched.empty());
      CHECK(check.peak_joint_speed_deg_s <= 0.5 * robot.max_joint_speed_deg_s);

      const std::vector<KeyframePose> poses = keyframe_poses(*spec, params);
      REQUIRE_FALSE(poses.empty());
      for (const KeyframePose& pose : poses) {
        const Keyframe& k = spec->phases[pose.phase].keyframes[pose.keyframe];
        INFO("phase '" << spec->phases[pose.phase].name << "' keyframe '" << k.name << "'");
        REQUIRE(pose.angles_deg.size() == robot.module_count());
        for (std::size_t n = 0; n < robot.module_count(); ++n) {
          REQUIRE(std::isfinite(pose.angles_deg[n]));
          CHECK(pose.angles_deg[n] >= robot.modules[n].min_deg);
          CHECK(pose.angles_deg[n] <= robot.modules[n].max_deg);
        }
        // Every shipped keyframe says what it stands on; that base lies flat and holds it.
        REQUIRE_FALSE(k.base_modules.empty());
        const PoseStatics s = pose_statics(robot, pose.angles_deg, k.base_modules);
        CHECK(s.base_error_m < 1e-6);
        CHECK(s.margin_m >= kMinMarginM);
      }
    }
  }
}

TEST_CASE("stairs: the reach clears the step by 30 mm and the head rests at the step's height",
          "[statics][shipped]") {
  const RobotModel robot = snake16();
  const GaitLibrary lib = library(robot);
  const SequenceSpec* spec = lib.find_sequence("stairs");
  REQUIRE(spec != nullptr);
  REQUIRE(spec->params.size() == 1);
  const ParamRange& range = spec->params[0].range;
  for (double h_mm : {range.min, spec->params[0].value, range.max}) {
    INFO("stair_height_mm = " << h_mm);
    const double h = h_mm / 1000.0;
    // Heights from the floor base's plane (the modules' centre lines).
    const PoseStatics reach = keyframe_statics(*spec, robot, "reach up", "raise head", {h_mm});
    CHECK_THAT(reach.points[0].z, WithinAbs(h + 0.030, 1e-6));
    CHECK_THAT(reach.points[1].z, WithinAbs(h + 0.030, 1e-6));  // the head level over the step
    const PoseStatics rest = keyframe_statics(*spec, robot, "onto the step", "lower head", {h_mm});
    CHECK_THAT(rest.points[0].z, WithinAbs(h, 1e-6));
    const PoseStatics push = keyframe_statics(*spec, robot, "push", "bend back", {h_mm});
    for (std::size_t i = 0; i <= 3; ++i) CHECK_THAT(push.points[i].z, WithinAbs(h, 1e-6));
    // On the step's base, the floor lies the step's height below: the tail's end is down there.
    const PoseStatics pull = keyframe_statics(*spec, robot, "pull up", "base on the step", {h_mm});
    CHECK_THAT(pull.lowest_m, WithinAbs(-h, 1e-6));
    CHECK_THAT(pull.points[16].z, WithinAbs(-h, 1e-6));
  }
}

TEST_CASE("gap_crossing: the lowered head lands one module beyond the far edge at every gap",
          "[statics][shipped]") {
  const RobotModel robot = snake16();
  const GaitLibrary lib = library(robot);
  const SequenceSpec* spec = lib.find_sequence("gap_crossing");
  REQUIRE(spec != nullptr);
  REQUIRE(spec->params.size() == 1);
  const ParamRange& range = spec->params[0].range;
  CHECK(range.min == 6.0);
  CHECK(range.max == 13.0);
  for (double gap_in : {range.min, spec->params[0].value, range.max}) {
    INFO("gap_in = " << gap_in);
    const PoseStatics s =
        keyframe_statics(*spec, robot, "lower onto the far side", "lower", {gap_in});
    // The near edge is at module 7's head end; the gap runs along module 7's direction.
    const Point3& edge = s.points[7];
    const double dx = edge.x - s.points[8].x;
    const double dy = edge.y - s.points[8].y;
    const double len = std::hypot(dx, dy);
    CHECK_THAT(horizontal(s.points[0], edge, dx / len, dy / len),
               WithinAbs(gap_in * 0.0254 + robot.module_length_m, 1e-6));
    // The near base lies behind the edge.
    for (std::size_t i = 8; i <= 16; ++i) CHECK(horizontal(s.points[i], edge, dx, dy) < 0.0);
    // Lifted, the front is clear of the near side: nothing in front of the edge is below the
    // ground behind it.
    const PoseStatics lifted = keyframe_statics(*spec, robot, "lift out", "lift", {gap_in});
    for (std::size_t i = 0; i < 7; ++i) CHECK(lifted.points[i].z > 0.0);
  }
}

TEST_CASE("head_camera_scan: the head looks left and right by look_deg and up by tilt_deg",
          "[statics][shipped]") {
  const RobotModel robot = snake16();
  const GaitLibrary lib = library(robot);
  const SequenceSpec* spec = lib.find_sequence("head_camera_scan");
  REQUIRE(spec != nullptr);
  REQUIRE(spec->params.size() == 2);
  REQUIRE(spec->params[0].name == "look_deg");
  REQUIRE(spec->params[1].name == "tilt_deg");
  const double neck = 4 * robot.module_length_m;
  for (const std::vector<double>& params : parameter_grid(*spec)) {
    INFO("look_deg, tilt_deg = " << params[0] << ", " << params[1]);
    for (const char* side : {"left", "right"}) {
      const PoseStatics s = keyframe_statics(*spec, robot, "look left and right", side, params);
      // The head (modules 0, 1) turns about module 1's joint against module 2, level at the
      // neck's height; its turn, seen from above, is counter-clockwise (left) or clockwise.
      for (std::size_t i = 0; i <= 3; ++i) CHECK_THAT(s.points[i].z, WithinAbs(neck, 1e-6));
      const double ax = s.points[2].x - s.points[3].x;
      const double ay = s.points[2].y - s.points[3].y;
      const double bx = s.points[1].x - s.points[2].x;
      const double by = s.points[1].y - s.points[2].y;
      const double turn = std::atan2(ax * by - ay * bx, ax * bx + ay * by) * 180.0 / kPi;
      CHECK_THAT(turn, WithinAbs(std::string(side) == "left" ? params[0] : -params[0], 1e-6));
    }
    const PoseStatics up = keyframe_statics(*spec, robot, "look up and hold", "up", params);
    CHECK_THAT(up.points[0].z - up.points[1].z,
               WithinAbs(robot.module_length_m * std::sin(params[1] * kPi / 180.0), 1e-6));
  }
}
