#include "snake/kinematics/sine_fit.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "../gait/test_robot.hpp"
#include "snake/config/gait_loader.hpp"
#include "snake/config/robot_loader.hpp"
#include "snake/gait/gait_sampler.hpp"
#include "snake/gait/sequence_player.hpp"
#include "snake/gait/wave_phase.hpp"

using namespace snake;
using Catch::Matchers::WithinAbs;
using snake::testing::phase_at;
using snake::testing::test_robot;

namespace {

constexpr std::size_t kRows = 200;
constexpr double kDt = 0.02;
constexpr double kPeriod = kRows * kDt;  // 4 s: harmonic k is k * 90 deg/s

/// The gait's raw angles every kDt for kRows rows, as the sampler evaluates it.
std::vector<std::vector<double>> sample(const RobotModel& robot, const GaitSpec& gait) {
  const GaitSampler sampler(robot);
  GaitFrame frame(robot.module_count());
  std::vector<std::vector<double>> rows;
  for (std::size_t r = 0; r < kRows; ++r) {
    sampler.sample(gait, phase_at(gait, static_cast<double>(r) * kDt), Orientation::Upright, frame);
    rows.push_back(frame.raw_deg);
  }
  return rows;
}

double max_difference(const std::vector<std::vector<double>>& a,
                      const std::vector<std::vector<double>>& b) {
  double worst = 0.0;
  for (std::size_t r = 0; r < a.size(); ++r) {
    for (std::size_t n = 0; n < a[r].size(); ++n) {
      worst = std::max(worst, std::abs(a[r][n] - b[r][n]));
    }
  }
  return worst;
}

SineComponent wave(double amplitude, double spatial, std::size_t harmonic, double phase) {
  return SineComponent{amplitude, spatial, static_cast<double>(harmonic) * 360.0 / kPeriod, phase};
}

void check_component(const SineComponent& got, const SineComponent& want) {
  CHECK_THAT(got.amplitude_deg, WithinAbs(want.amplitude_deg, 1e-6));
  CHECK_THAT(got.spatial_freq_deg, WithinAbs(want.spatial_freq_deg, 1e-5));
  CHECK_THAT(got.temporal_freq_deg_s, WithinAbs(want.temporal_freq_deg_s, 1e-9));
  CHECK_THAT(got.phase_deg, WithinAbs(want.phase_deg, 1e-4));
}

}  // namespace

TEST_CASE("fit_sines recovers a known sum of two sines per axis", "[sine_fit]") {
  const RobotModel robot = test_robot();
  GaitSpec known;
  AxisWave& v = known.axis(Axis::Vertical);
  v.offset_deg = 5.0;
  v.base = wave(30.0, 40.0, 1, 20.0);
  v.extra = {wave(10.0, -25.0, 3, -70.0)};
  AxisWave& l = known.axis(Axis::Lateral);
  l.offset_deg = -3.0;
  l.base = wave(20.0, 60.0, 2, 100.0);
  l.extra = {wave(8.0, 15.0, 1, 45.0)};
  const std::vector<std::vector<double>> rows = sample(robot, known);

  SineFitOptions options;
  options.target_rms_deg = 1e-6;
  const SineFit fit = fit_sines(robot, rows, kDt, options);
  CHECK(fit.components == 2);
  CHECK(fit.axis_components[0] == 2);
  CHECK(fit.axis_components[1] == 2);
  CHECK(fit.max_rms_error_deg < 1e-6);
  REQUIRE(fit.rms_error_deg.size() == robot.module_count());
  for (Axis axis : {Axis::Vertical, Axis::Lateral}) {
    const AxisWave& want = known.axis(axis);
    const AxisWave& got = fit.gait.axis(axis);
    INFO(axis_name(axis));
    CHECK_THAT(got.offset_deg, WithinAbs(want.offset_deg, 1e-9));
    check_component(got.base, want.base);  // the largest comes first
    REQUIRE(got.extra.size() == 1);
    check_component(got.extra[0], want.extra[0]);
  }
  // The fitted gait, run by the sampler, is the trajectory again.
  CHECK(max_difference(sample(robot, fit.gait), rows) < 1e-5);
}

TEST_CASE("fit_sines fits a still pose with offsets, or a still wave along the body",
          "[sine_fit]") {
  const RobotModel robot = test_robot();
  std::vector<std::vector<double>> rows(kRows, std::vector<double>(robot.module_count()));
  for (auto& row : rows) {
    for (std::size_t n = 0; n < row.size(); ++n) row[n] = n % 2 == 0 ? 12.0 : -7.0;
  }
  const SineFit flat = fit_sines(robot, rows, kDt);
  CHECK(flat.components == 0);
  CHECK_THAT(flat.gait.axis(Axis::Vertical).offset_deg, WithinAbs(12.0, 1e-12));
  CHECK_THAT(flat.gait.axis(Axis::Lateral).offset_deg, WithinAbs(-7.0, 1e-12));
  CHECK(flat.gait.axis(Axis::Vertical).base.amplitude_deg == 0.0);
  CHECK(flat.gait.axis(Axis::Vertical).base.temporal_freq_deg_s == 0.0);
  CHECK(flat.max_rms_error_deg < 1e-12);

  // A shape that does not move but varies along the body: a still wave (temporal 0).
  for (auto& row : rows) {
    for (std::size_t n = 0; n < row.size(); ++n) {
      row[n] = n % 2 == 0
                   ? 10.0 + 20.0 * std::sin((30.0 * static_cast<double>(n) + 15.0) * M_PI / 180.0)
                   : 0.0;
    }
  }
  SineFitOptions options;
  options.target_rms_deg = 1e-6;
  const SineFit still = fit_sines(robot, rows, kDt, options);
  CHECK(still.axis_components[0] == 1);
  CHECK(still.axis_components[1] == 0);
  const AxisWave& v = still.gait.axis(Axis::Vertical);
  CHECK_THAT(v.offset_deg, WithinAbs(10.0, 1e-6));
  CHECK_THAT(v.base.amplitude_deg, WithinAbs(20.0, 1e-6));
  CHECK_THAT(v.base.spatial_freq_deg, WithinAbs(30.0, 1e-5));
  CHECK(v.base.temporal_freq_deg_s == 0.0);
  CHECK_THAT(v.base.phase_deg, WithinAbs(15.0, 1e-4));
  CHECK(max_difference(sample(robot, still.gait), rows) < 1e-5);
}

TEST_CASE("fit_sines picks the smallest K that meets the target, or the K asked for",
          "[sine_fit]") {
  const RobotModel robot = test_robot();
  GaitSpec known;
  AxisWave& v = known.axis(Axis::Vertical);
  v.base = wave(30.0, 45.0, 1, 0.0);
  v.extra = {wave(10.0, 20.0, 2, 30.0), wave(1.0, -50.0, 4, 60.0)};
  const std::vector<std::vector<double>> rows = sample(robot, known);

  SineFitOptions options;  // target 2 deg: the 1-degree sine may stay out
  SineFit fit = fit_sines(robot, rows, kDt, options);
  CHECK(fit.axis_components[0] == 2);
  CHECK(fit.axis_components[1] == 0);  // nothing moves on the lateral axis
  CHECK(fit.components == 2);
  // What is left is the 1-degree sine: rms 1 / sqrt(2) on every vertical module.
  for (std::size_t n = 0; n < robot.module_count(); n += 2) {
    CHECK_THAT(fit.rms_error_deg[n], WithinAbs(1.0 / std::sqrt(2.0), 1e-6));
  }
  CHECK_THAT(fit.max_rms_error_deg, WithinAbs(1.0 / std::sqrt(2.0), 1e-6));

  options.target_rms_deg = 0.5;
  fit = fit_sines(robot, rows, kDt, options);
  CHECK(fit.components == 3);
  CHECK(fit.max_rms_error_deg < 1e-6);

  options.max_components = 2;  // the target cannot be met: the most allowed
  fit = fit_sines(robot, rows, kDt, options);
  CHECK(fit.components == 2);

  SineFitOptions fixed;
  fixed.components = 1;
  fit = fit_sines(robot, rows, kDt, fixed);
  CHECK(fit.axis_components[0] == 1);
  CHECK_THAT(fit.gait.axis(Axis::Vertical).base.amplitude_deg, WithinAbs(30.0, 1e-6));
  CHECK_THAT(fit.max_rms_error_deg, WithinAbs(std::sqrt((100.0 + 1.0) / 2.0), 1e-6));
}

TEST_CASE("fit_sines: a square-ish wave fits better with more sines", "[sine_fit]") {
  const RobotModel robot = test_robot();
  std::vector<std::vector<double>> rows(kRows, std::vector<double>(robot.module_count(), 0.0));
  for (std::size_t r = 0; r < kRows; ++r) {
    for (std::size_t n = 0; n < robot.module_count(); n += 2) {
      const double x = std::sin(
          (40.0 * static_cast<double>(n) + 360.0 * static_cast<double>(r) / kRows) * M_PI / 180.0);
      rows[r][n] = x >= 0.0 ? 30.0 : -30.0;
    }
  }
  double previous = std::numeric_limits<double>::max();
  for (std::size_t k = 1; k <= 3; ++k) {
    SineFitOptions options;
    options.components = k;
    const SineFit fit = fit_sines(robot, rows, kDt, options);
    CHECK(fit.components == k);
    CHECK(fit.max_rms_error_deg < previous);
    previous = fit.max_rms_error_deg;
  }
}

TEST_CASE("fit_sines refuses samples it cannot fit", "[sine_fit]") {
  const RobotModel robot = test_robot();
  const std::vector<std::vector<double>> none;
  CHECK_THROWS_AS(fit_sines(robot, none, kDt), std::invalid_argument);
  std::vector<std::vector<double>> rows(10, std::vector<double>(robot.module_count(), 0.0));
  CHECK_THROWS_AS(fit_sines(robot, rows, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(fit_sines(robot, rows, std::numeric_limits<double>::quiet_NaN()),
                  std::invalid_argument);
  rows[3].pop_back();
  CHECK_THROWS_AS(fit_sines(robot, rows, kDt), std::invalid_argument);
  rows[3].push_back(std::numeric_limits<double>::infinity());
  CHECK_THROWS_AS(fit_sines(robot, rows, kDt), std::invalid_argument);
}

TEST_CASE("A fit of a shipped sequence has no amplitude beyond its data (no cancelling waves)",
          "[kinematics][fit]") {
  // With 8 modules per axis, still waves of close spatial frequencies are nearly dependent: the
  // least squares used to balance amplitudes of 1e12 degrees against each other.
  const std::string root = SNAKE_SOURCE_DIR;
  const Loaded<RobotModel> robot = load_robot_file(root + "/robots/snake16.toml");
  const Loaded<GaitLibrary> lib = load_gait_dir(root + "/gaits", 16);
  REQUIRE(robot.ok());
  REQUIRE(lib.ok());
  for (const char* name : {"head_camera_scan", "stairs", "gap_crossing"}) {
    INFO(name);
    const SequenceSpec* spec = lib.value->find_sequence(name);
    REQUIRE(spec != nullptr);
    const double dt = 0.02;
    const std::vector<std::vector<double>> rows = sample_sequence(*spec, *robot.value, dt);
    double peak = 0.0;
    for (const auto& r : rows) {
      for (double v : r) peak = std::max(peak, std::abs(v));
    }
    const SineFit fit = fit_sines(*robot.value, rows, dt);
    for (Axis axis : {Axis::Vertical, Axis::Lateral}) {
      const AxisWave& w = fit.gait.axis(axis);
      CHECK(std::abs(w.offset_deg) <= 2.0 * peak + 1.0);
      CHECK(w.base.amplitude_deg <= 2.0 * peak + 1.0);
      for (const SineComponent& c : w.extra) CHECK(c.amplitude_deg <= 2.0 * peak + 1.0);
    }
    CHECK(std::isfinite(fit.max_rms_error_deg));
  }
}
