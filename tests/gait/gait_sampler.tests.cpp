#include "snake/gait/gait_sampler.hpp"

#include <catch2/catch.hpp>

#include <cmath>

#include "test_robot.hpp"

using namespace snake;
using Catch::Matchers::WithinAbs;
using snake::testing::test_robot;
using snake::testing::two_axis_gait;

namespace {

double angle(const GaitSpec& gait, std::size_t n, double t, Orientation o = Orientation::Upright,
             std::size_t modules = 16) {
  const RobotModel robot = test_robot(modules);
  return GaitSampler(robot).raw_angle(gait, n, snake::testing::phase_at(gait, t), o);
}

// offset_v 5, A_v 30, d theta/dn 45, d theta/dt 90; offset_l -10, A_l 20, delta 30.
GaitSpec hand_computed_gait() {
  return two_axis_gait({30, 45, 90, 0}, {20, 45, 90, 30}, 5, -10);
}

}  // namespace

TEST_CASE("The paper's equation matches hand-computed joint angles", "[gait]") {
  const GaitSpec gait = hand_computed_gait();
  // n even is vertical: 5 + 30 sin(45 n + 90 t)
  CHECK_THAT(angle(gait, 0, 0.0), WithinAbs(5.0, 1e-9));
  CHECK_THAT(angle(gait, 2, 0.0), WithinAbs(35.0, 1e-9));   // sin 90
  CHECK_THAT(angle(gait, 6, 0.0), WithinAbs(-25.0, 1e-9));  // sin 270
  CHECK_THAT(angle(gait, 2, 1.0), WithinAbs(5.0, 1e-9));    // sin 180
  // n odd is lateral: -10 + 20 sin(45 n + 90 t + 30)
  CHECK_THAT(angle(gait, 1, 0.0), WithinAbs(-10.0 + 20.0 * std::sin(75.0 * M_PI / 180.0), 1e-9));
  CHECK_THAT(angle(gait, 3, 0.5), WithinAbs(-20.0, 1e-9));  // sin 210 = -1/2
}

TEST_CASE("With positive frequencies a crest moves toward the head", "[gait]") {
  // A crest at module m satisfies 45 m + 90 t = 90 (mod 360): m falls as t grows.
  const GaitSpec gait = two_axis_gait({30, 45, 90, 0}, {0, 0, 0, 0});
  CHECK_THAT(angle(gait, 2, 0.0), WithinAbs(30.0, 1e-9));
  CHECK_THAT(angle(gait, 0, 1.0), WithinAbs(30.0, 1e-9));
}

TEST_CASE("Rolled onto its side, even modules take the lateral wave", "[gait]") {
  const GaitSpec gait = hand_computed_gait();
  CHECK_THAT(angle(gait, 0, 0.0, Orientation::OnSide),
             WithinAbs(-10.0 + 20.0 * std::sin(30.0 * M_PI / 180.0), 1e-9));
  CHECK_THAT(angle(gait, 1, 0.0, Orientation::OnSide),
             WithinAbs(5.0 + 30.0 * std::sin(45.0 * M_PI / 180.0), 1e-9));
}

TEST_CASE("Joint angles are clamped to each joint's limits and every clamp is reported", "[gait]") {
  RobotModel robot = test_robot(16);
  robot.modules[2].max_deg = 20.0;  // a narrowed joint
  const GaitSpec gait = two_axis_gait({120, 45, 0, 0}, {0, 0, 0, 0});
  GaitFrame frame(16);
  GaitSampler(robot).sample(gait, snake::testing::phase_at(gait, 0.0), Orientation::Upright, frame);
  // Vertical modules n = 0, 2, 4...: 120 sin(45 n): 0, 120, 0, -120, 0, 120, 0, -120.
  CHECK(frame.desired_deg[0] == 0.0);
  CHECK(frame.clamped[0] == 0);
  CHECK(frame.raw_deg[2] == Approx(120.0));
  CHECK(frame.desired_deg[2] == 20.0);
  CHECK(frame.clamped[2] == 1);
  CHECK(frame.desired_deg[6] == -90.0);
  CHECK(frame.desired_deg[10] == 90.0);
  CHECK(frame.clamp_count == 4);  // modules 2, 6, 10, 14
}

TEST_CASE("Each axis can have its own temporal frequency", "[gait]") {
  // Slithering's shape: the lateral wave at half the vertical frequency.
  const GaitSpec gait = two_axis_gait({10, 45, 180, 0}, {30, 22.5, 90, 0});
  const double vertical_period = 2.0;
  CHECK_THAT(angle(gait, 4, 0.3 + vertical_period), WithinAbs(angle(gait, 4, 0.3), 1e-9));
  CHECK(std::abs(angle(gait, 5, 0.3 + vertical_period) - angle(gait, 5, 0.3)) > 1.0);
  CHECK_THAT(angle(gait, 5, 0.3 + 2 * vertical_period), WithinAbs(angle(gait, 5, 0.3), 1e-9));
}

TEST_CASE("An amplitude profile scales the wave linearly from head to tail", "[gait]") {
  GaitSpec gait = two_axis_gait({0, 0, 0, 0}, {40, 0, 0, 90});  // lateral: 40 everywhere
  gait.axis(Axis::Lateral).amplitude_scale_head = 0.0;
  gait.axis(Axis::Lateral).amplitude_scale_tail = 1.0;
  CHECK_THAT(angle(gait, 1, 0.0), WithinAbs(40.0 * 1.0 / 15.0, 1e-9));
  CHECK_THAT(angle(gait, 7, 0.0), WithinAbs(40.0 * 7.0 / 15.0, 1e-9));
  CHECK_THAT(angle(gait, 15, 0.0), WithinAbs(40.0, 1e-9));
}

TEST_CASE("An offset profile bends the head one way and the tail the other", "[gait]") {
  GaitSpec gait = two_axis_gait({0, 0, 0, 0}, {0, 0, 0, 0}, 0.0, 12.0);
  gait.axis(Axis::Lateral).offset_scale_tail = -1.0;
  CHECK_THAT(angle(gait, 1, 0.0), WithinAbs(12.0 * (1.0 - 2.0 / 15.0), 1e-9));
  CHECK_THAT(angle(gait, 15, 0.0), WithinAbs(-12.0, 1e-9));
}

TEST_CASE("Extra sine components add to the base wave", "[gait]") {
  GaitSpec gait = two_axis_gait({30, 45, 90, 0}, {0, 0, 0, 0});
  gait.axis(Axis::Vertical).extra.push_back({10, 135, 270, 0});  // third harmonic: square-ish
  const double n = 2, t = 0.25;
  const double expected = 30 * std::sin((45 * n + 90 * t) * M_PI / 180) +
                          10 * std::sin((135 * n + 270 * t) * M_PI / 180);
  CHECK_THAT(angle(gait, 2, t), WithinAbs(expected, 1e-9));
}

TEST_CASE("A segment negates or overrides the base wave on its part of the body", "[gait]") {
  GaitSpec gait = two_axis_gait({20, 45, 180, 0}, {20, 45, 180, 45});
  Segment rear;
  rear.name = "rear";
  rear.from_fraction = 0.5;
  rear.to_fraction = 1.0;
  rear.axes[static_cast<std::size_t>(Axis::Lateral)]
      .negate[static_cast<std::size_t>(WaveKey::Phase)] = true;
  rear.axes[static_cast<std::size_t>(Axis::Vertical)]
      .value[static_cast<std::size_t>(WaveKey::Amplitude)] = 5.0;
  gait.segments.push_back(rear);
  const double t = 0.1;
  // Module 7 is the last of the front half (centre 7.5/16 < 0.5), module 8 the first of the rear.
  CHECK_THAT(angle(gait, 7, t), WithinAbs(20 * std::sin((45 * 7 + 18 + 45) * M_PI / 180), 1e-9));
  CHECK_THAT(angle(gait, 9, t), WithinAbs(20 * std::sin((45 * 9 + 18 - 45) * M_PI / 180), 1e-9));
  CHECK_THAT(angle(gait, 6, t), WithinAbs(20 * std::sin((45 * 6 + 18) * M_PI / 180), 1e-9));
  CHECK_THAT(angle(gait, 8, t), WithinAbs(5 * std::sin((45 * 8 + 18) * M_PI / 180), 1e-9));
}

TEST_CASE("The corner bend passes gradually from one lateral module to the next", "[gait]") {
  GaitSpec gait = two_axis_gait({0, 45, 180, 0}, {0, 0, 0, 0});  // a clock, no wave
  gait.corner_bend = CornerBend{60.0, 1.0, 2.0, false};          // two modules per 2 s cycle
  CHECK_THAT(angle(gait, 1, 0.0), WithinAbs(60.0, 1e-9));
  CHECK_THAT(angle(gait, 3, 0.0), WithinAbs(0.0, 1e-9));
  CHECK_THAT(angle(gait, 0, 0.0), WithinAbs(0.0, 1e-9));  // vertical modules never bend
  // Half a cycle later the bend is one module on, shared by modules 1 and 3.
  CHECK_THAT(angle(gait, 1, 1.0), WithinAbs(30.0, 1e-9));
  CHECK_THAT(angle(gait, 3, 1.0), WithinAbs(30.0, 1e-9));
  CHECK_THAT(angle(gait, 3, 2.0), WithinAbs(60.0, 1e-9));
  // Running the gait backward brings it back; without repeat it leaves the tail for good.
  CHECK_THAT(angle(gait, 1, 0.0), WithinAbs(60.0, 1e-9));
  for (std::size_t n = 0; n < 16; ++n) CHECK_THAT(angle(gait, n, 40.0), WithinAbs(0.0, 1e-9));
  gait.corner_bend->repeat = true;
  // 18 modules of travel (16 + 2 to clear the tail) per repeat: at t = 18 s it is back at 1.
  CHECK_THAT(angle(gait, 1, 18.0), WithinAbs(60.0, 1e-9));
}

TEST_CASE("Sampling covers every module and matches raw_angle", "[gait]") {
  // That it allocates nothing is asserted with a counting allocator in gait_alloc_tests.
  const RobotModel robot = test_robot(64);
  const GaitSpec gait = hand_computed_gait();
  GaitFrame frame(64);
  GaitSampler(robot).sample(gait, snake::testing::phase_at(gait, 0.37), Orientation::Upright,
                            frame);
  for (std::size_t n = 0; n < 64; ++n) {
    CHECK_THAT(frame.desired_deg[n],
               WithinAbs(angle(gait, n, 0.37, Orientation::Upright, 64), 1e-9));
  }
}
