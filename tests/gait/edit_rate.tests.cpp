#include "snake/gait/edit_rate.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "snake/config/gait_loader.hpp"
#include "snake/config/robot_loader.hpp"
#include "snake/gait/gait_params.hpp"
#include "snake/gait/gait_sampler.hpp"
#include "snake/gait/preflight.hpp"
#include "test_robot.hpp"

using namespace snake;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

const std::string kRoot = SNAKE_SOURCE_DIR;

RobotModel snake16() {
  Loaded<RobotModel> r = load_robot_file(kRoot + "/robots/snake16.toml");
  REQUIRE(r.ok());
  return *r.value;
}

std::vector<GaitSpec> shipped_gaits() {
  Loaded<GaitLibrary> lib = load_gait_dir(kRoot + "/gaits");
  REQUIRE(lib.ok());
  REQUIRE(lib.value->gaits.size() >= 11);
  return lib.value->gaits;
}

double max_raw_difference(const GaitFrame& a, const GaitFrame& b) {
  double worst = 0.0;
  for (std::size_t n = 0; n < a.raw_deg.size(); ++n) {
    worst = std::max(worst, std::abs(a.raw_deg[n] - b.raw_deg[n]));
  }
  return worst;
}

}  // namespace

TEST_CASE("Every parameter of every shipped gait has a positive, finite edit rate", "[gait]") {
  const RobotModel robot = snake16();
  for (GaitSpec& g : shipped_gaits()) {
    for (const ParamRef& p : gait_params(g)) {
      INFO(g.name << " " << p.path);
      const double rate = max_edit_rate(g, p.path, robot, robot.max_joint_speed_deg_s);
      CHECK(std::isfinite(rate));
      CHECK(rate > 0.0);
      // Never faster than a sweep of the whole range in kMinRangeSweepS.
      CHECK(rate <= (p.range.max - p.range.min) / kMinRangeSweepS * (1 + 1e-12));
    }
  }
}

TEST_CASE("An edit at its max rate for one tick moves no joint more than budget * dt",
          "[gait][property]") {
  const RobotModel robot = snake16();
  const GaitSampler sampler(robot);
  const double budget = robot.max_joint_speed_deg_s;
  const double dt = 0.01;
  std::mt19937 rng(20261212);  // fixed seed: the same cases every run
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  GaitFrame plain(robot.module_count()), edited(robot.module_count());
  double worst_ratio = 0.0;
  std::string worst_case;
  std::size_t cases = 0;
  double amplitude_ratio = 0.0, spatial_ratio = 0.0, offset_ratio = 0.0;
  for (const GaitSpec& shipped : shipped_gaits()) {
    for (int trial = 0; trial < 40; ++trial) {
      GaitSpec state = shipped;
      const std::vector<ParamRef> params = gait_params(state);
      if (trial % 2 == 1) {
        // Half the cases at random values of every parameter, anywhere in its range.
        for (const ParamRef& p : params) {
          *p.value = p.range.min + (p.range.max - p.range.min) * unit(rng);
        }
      }
      const double t = 60.0 * unit(rng);
      const Orientation o = unit(rng) < 0.5 ? Orientation::Upright : Orientation::OnSide;
      const WavePhase at_t = snake::testing::phase_at(state, t);
      for (const ParamRef& p : params) {
        const double rate = max_edit_rate(state, p.path, robot, budget);
        REQUIRE(std::isfinite(rate));
        REQUIRE(rate > 0.0);
        WavePhase a = at_t;
        a.advance(state, dt);
        sampler.sample(state, a, o, plain);
        // The edit, as the control loop ramps it: the value moves by rate * dt, then the tick.
        const double original = *p.value;
        *p.value += (unit(rng) < 0.5 ? -1.0 : 1.0) * rate * dt;
        WavePhase b = at_t;
        b.advance(state, dt);
        sampler.sample(state, b, o, edited);
        *p.value = original;
        const double ratio = max_raw_difference(plain, edited) / (budget * dt);
        ++cases;
        if (ratio > worst_ratio) {
          worst_ratio = ratio;
          worst_case = shipped.name + " " + p.path + " trial " + std::to_string(trial);
        }
        if (shipped.name == "sidewinding" && trial % 2 == 0) {
          if (p.path == "vertical.amplitude_deg")
            amplitude_ratio = std::max(amplitude_ratio, ratio);
          if (p.path == "vertical.spatial_freq_deg") spatial_ratio = std::max(spatial_ratio, ratio);
          if (p.path == "lateral.offset_deg") offset_ratio = std::max(offset_ratio, ratio);
        }
      }
    }
  }
  INFO(cases << " cases; worst " << worst_ratio << " of the budget: " << worst_case);
  CHECK(cases > 5000);
  CHECK(worst_ratio <= 1.0 + 1e-9);
  // And the bound is not loose: at the worst instant an edit does use most of the budget.
  CHECK(amplitude_ratio > 0.5);
  CHECK(spatial_ratio > 0.5);
  CHECK_THAT(offset_ratio, WithinAbs(1.0, 1e-6));
}

TEST_CASE("A spatial frequency edit is slower than a phase edit by the body length", "[gait]") {
  // d angle / d spatial = A n (radians): the tail module (n = 15) moves 15 times as far as a
  // phase edit moves any module.
  const RobotModel robot = snake16();
  const GaitSpec g = testing::two_axis_gait({29, 45, 180, 0}, {29, 45, 180, 45});
  const double budget = 240.0;
  const double phase_rate = max_edit_rate(g, "lateral.phase_deg", robot, budget);
  CHECK_THAT(phase_rate, WithinRel(budget / (29.0 * M_PI / 180.0), 1e-12));
  CHECK_THAT(max_edit_rate(g, "vertical.spatial_freq_deg", robot, budget),
             WithinRel(phase_rate / 15.0, 1e-12));
  CHECK_THAT(max_edit_rate(g, "vertical.amplitude_deg", robot, budget), WithinRel(budget, 1e-12));
  // A temporal frequency moves no joint; its rate bounds the joint acceleration the edit causes
  // to budget per second (here below the robot's 3000 deg/s^2).
  CHECK_THAT(max_edit_rate(g, "lateral.temporal_freq_deg_s", robot, budget),
             WithinRel(budget / (29.0 * M_PI / 180.0), 1e-12));
  RobotModel sluggish = robot;
  sluggish.max_joint_accel_deg_s2 = 100.0;
  CHECK_THAT(max_edit_rate(g, "lateral.temporal_freq_deg_s", sluggish, budget),
             WithinRel(100.0 / (29.0 * M_PI / 180.0), 1e-12));
  // A parameter with no effect now (no offset to scale) still gets a finite rate.
  CHECK(max_edit_rate(g, "lateral.offset_scale_tail", robot, budget) == 4.0 / kMinRangeSweepS);
}

TEST_CASE("Edit rates resolve every kind of parameter path", "[gait]") {
  const RobotModel robot = testing::test_robot(16);
  GaitSpec g = testing::two_axis_gait({30, 45, 180, 0}, {20, 45, 180, 45}, 0, 10);
  g.axis(Axis::Lateral).extra.push_back({5, 90, 360, 0});
  Segment rear;
  rear.name = "rear";
  rear.from_fraction = 0.5;
  rear.axes[static_cast<std::size_t>(Axis::Lateral)]
      .value[static_cast<std::size_t>(WaveKey::Amplitude)] = 40.0;
  g.segments.push_back(rear);
  g.corner_bend = CornerBend{60.0, 1.0, 1.25, true};
  const double b = 100.0;
  // The base phase reaches both halves; the rear's own amplitude (40) is the worst it moves.
  CHECK_THAT(max_edit_rate(g, "lateral.phase_deg", robot, b),
             WithinRel(b / (40.0 * M_PI / 180.0), 1e-12));
  CHECK_THAT(max_edit_rate(g, "rear.lateral.amplitude_deg", robot, b), WithinRel(b, 1e-12));
  CHECK_THAT(max_edit_rate(g, "lateral.component1.phase_deg", robot, b),
             WithinRel(b / (5.0 * M_PI / 180.0), 1e-12));
  CHECK_THAT(max_edit_rate(g, "lateral.component1.spatial_freq_deg", robot, b),
             WithinRel(b / (5.0 * 15.0 * M_PI / 180.0), 1e-12));
  // Amplitude scale at the head: (1 - s) * (20 + 5) at the head, where the rear's 40 is not.
  CHECK_THAT(max_edit_rate(g, "lateral.amplitude_scale_head", robot, b),
             WithinRel(b / 25.0, 1e-12));
  CHECK_THAT(max_edit_rate(g, "lateral.offset_deg", robot, b), WithinRel(b, 1e-12));
  CHECK_THAT(max_edit_rate(g, "corner_bend.angle_deg", robot, b), WithinRel(b, 1e-12));
  CHECK_THAT(max_edit_rate(g, "corner_bend.start_module", robot, b), WithinRel(b / 30.0, 1e-12));
  // The bend moves 1.25 modules per 2 s cycle; its joint speed is 30 deg per module of travel.
  CHECK_THAT(max_edit_rate(g, "corner_bend.modules_per_cycle", robot, b),
             WithinRel(b / (30.0 * 0.5), 1e-12));
  // The vertical frequency drives the wave and the bend: the wave's 30 deg * rad dominates.
  CHECK_THAT(max_edit_rate(g, "vertical.temporal_freq_deg_s", robot, b),
             WithinRel(b / (30.0 * M_PI / 180.0), 1e-12));
  CHECK(max_edit_rate(g, "lateral.component2.phase_deg", robot, b) == 0.0);
  CHECK(max_edit_rate(g, "lateral.component1.offset_deg", robot, b) == 0.0);
  CHECK(max_edit_rate(g, "front.lateral.amplitude_deg", robot, b) == 0.0);
  CHECK(max_edit_rate(g, "rear.lateral.phase_deg", robot, b) == 0.0);  // not a rear value
  CHECK(max_edit_rate(g, "lateral.amplitude", robot, b) == 0.0);
  CHECK(max_edit_rate(g, "a.b.c.d", robot, b) == 0.0);
  CHECK(max_edit_rate(g, "lateral.phase_deg", robot, 0.0) == 0.0);
  CHECK(max_edit_rate(g, "lateral.phase_deg", robot, std::nan("")) == 0.0);
  CHECK(max_edit_rate(g, "lateral.phase_deg", robot, INFINITY) == 0.0);
}

TEST_CASE("Peak joint speed bounds every shipped gait's measured peak", "[gait]") {
  const RobotModel robot = snake16();
  CHECK_THAT(
      peak_joint_speed_deg_s(testing::two_axis_gait({30, 45, 180, 0}, {10, 45, 180, 0}), robot),
      WithinRel(30.0 * M_PI, 1e-12));
  GaitSpec with_bend = testing::two_axis_gait({0, 45, 180, 0}, {10, 45, 90, 0});
  with_bend.axis(Axis::Lateral).extra.push_back({4, 0, -360, 0});
  with_bend.corner_bend = CornerBend{60.0, 1.0, 2.0, false};  // 1 module/s: 30 deg/s
  CHECK_THAT(peak_joint_speed_deg_s(with_bend, robot),
             WithinRel(10.0 * M_PI / 2 + 4.0 * 2 * M_PI + 30.0, 1e-12));
  for (const GaitSpec& g : shipped_gaits()) {
    INFO(g.name);
    const double bound = peak_joint_speed_deg_s(g, robot);
    const PreflightReport r = preflight(g, robot);
    CHECK(bound >= r.peak_speed_deg_s * (1 - 1e-9));
    CHECK(bound <= robot.max_joint_speed_deg_s);  // the shipped gaits stay within the servos
  }
}

TEST_CASE("finite_in_range refuses NaN and infinities", "[gait]") {
  const ParamRange r{0.0, 90.0, 1.0};
  CHECK(finite_in_range(0.0, r));
  CHECK(finite_in_range(90.0, r));
  CHECK(finite_in_range(45.5, r));
  CHECK_FALSE(finite_in_range(90.0001, r));
  CHECK_FALSE(finite_in_range(-1e-9, r));
  CHECK_FALSE(finite_in_range(std::nan(""), r));
  CHECK_FALSE(finite_in_range(INFINITY, ParamRange{-INFINITY, INFINITY, 1.0}));
  CHECK_FALSE(finite_in_range(-INFINITY, r));
}
