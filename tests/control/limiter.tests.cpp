#include "snake/control/limiter.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace snake;

namespace {

RobotModel robot(std::size_t modules = 4) {
  RobotModel r;
  for (std::size_t n = 0; n < modules; ++n)
    r.modules.push_back({static_cast<int>(n + 1), 0, 1, -90, 90});
  r.max_joint_speed_deg_s = 200.0;
  r.max_joint_accel_deg_s2 = 2000.0;
  return r;
}

}  // namespace

TEST_CASE("A step in the target becomes a bounded ramp without overshoot", "[control]") {
  const RobotModel r = robot(1);
  Limiter limiter(r);
  const std::vector<double> start{0.0};
  limiter.reset(start);
  const std::vector<double> target{80.0};
  const double dt = 0.01;
  double previous = 0.0, previous_v = 0.0, peak_v = 0.0;
  int ticks_to_arrive = -1;
  for (int tick = 0; tick < 200; ++tick) {
    limiter.step(target, dt);
    const double goal = limiter.goal_deg()[0];
    const double v = (goal - previous) / dt;
    CHECK(std::abs(v) <= 200.0 + 1e-9);
    CHECK(std::abs(v - previous_v) <= 2000.0 * dt + 1e-6);
    CHECK(goal <= 80.0);
    peak_v = std::max(peak_v, v);
    if (goal == 80.0 && ticks_to_arrive < 0) ticks_to_arrive = tick;
    previous = goal;
    previous_v = v;
  }
  CHECK(peak_v == Approx(200.0));
  // 80 deg at 200 deg/s with 0.1 s ramps each end: about 0.5 s.
  CHECK(ticks_to_arrive > 40);
  CHECK(ticks_to_arrive < 70);
  CHECK(limiter.clamps()[0] == 0);  // at rest on the target nothing is clamped any more
}

TEST_CASE("Targets beyond the joint limits are clamped and flagged", "[control]") {
  const RobotModel r = robot(1);
  Limiter limiter(r);
  limiter.reset(std::vector<double>{89.0});
  limiter.step(std::vector<double>{120.0}, 0.01);
  CHECK(limiter.goal_deg()[0] <= 90.0);
  CHECK((limiter.clamps()[0] & clamp_bits::kPosition) != 0);
  CHECK(limiter.clamp_count() == 1);
}

TEST_CASE("A gait within the servo's abilities passes through unchanged", "[control]") {
  const RobotModel r = robot(1);
  Limiter limiter(r);
  const double dt = 0.01;
  auto gait = [](double t) { return 29.0 * std::sin(M_PI * t); };  // 0.5 Hz, 91 deg/s peak
  limiter.reset(std::vector<double>{gait(0.0)});
  double worst = 0.0;
  for (int tick = 1; tick <= 400; ++tick) {
    const double t = tick * dt;
    limiter.step(std::vector<double>{gait(t)}, dt);
    // From rest the goal needs a few ticks to reach the wave's speed; then it follows exactly.
    if (tick > 20) {
      worst = std::max(worst, std::abs(limiter.goal_deg()[0] - gait(t)));
      CHECK(limiter.clamp_count() == 0);
    }
  }
  CHECK(worst < 1e-9);
}

TEST_CASE("Reset holds the given pose at rest", "[control]") {
  const RobotModel r = robot(3);
  Limiter limiter(r);
  limiter.reset(std::vector<double>{10.0, -20.0, 30.0});
  limiter.step(std::vector<double>{10.0, -20.0, 30.0}, 0.01);
  CHECK(limiter.goal_deg()[1] == -20.0);
  CHECK(limiter.velocity_deg_s()[2] == 0.0);
}

TEST_CASE("Whatever the targets do no tick exceeds the speed and acceleration bounds",
          "[control]") {
  const RobotModel r = robot(8);
  Limiter limiter(r);
  limiter.reset(std::vector<double>(8, 0.0));
  const unsigned seed = GENERATE(1u, 42u, 7u, 2024u);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> any(-120.0, 120.0);
  std::vector<double> target(8), previous(8, 0.0), previous_v(8, 0.0);
  const double dt = GENERATE(0.001, 0.004, 0.01);
  for (int tick = 0; tick < 5000; ++tick) {
    // A new random target now and then: steps, reversals, out-of-range values.
    if (tick % 37 == 0) {
      for (double& t : target) t = any(rng);
    }
    limiter.step(target, dt);
    for (std::size_t n = 0; n < 8; ++n) {
      const double goal = limiter.goal_deg()[n];
      const double v = (goal - previous[n]) / dt;
      REQUIRE(std::abs(v) <= 200.0 + 1e-6);
      REQUIRE(std::abs(v - previous_v[n]) <= 2000.0 * dt + 1e-6);
      REQUIRE(goal >= -90.0);
      REQUIRE(goal <= 90.0);
      previous[n] = goal;
      previous_v[n] = v;
    }
  }
}
