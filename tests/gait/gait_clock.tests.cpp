#include "snake/gait/gait_clock.hpp"

#include <catch2/catch.hpp>

#include <cmath>

#include "snake/gait/gait_sampler.hpp"
#include "test_robot.hpp"

using namespace snake;

TEST_CASE("Gait time advances by wall time times speed and direction", "[gait]") {
  GaitClock clock;
  clock.advance(0.5);
  clock.set_speed(2.0);
  clock.advance(0.25);
  CHECK(clock.time_s() == Approx(1.0));
  clock.reverse();
  clock.advance(0.25);
  CHECK(clock.time_s() == Approx(0.5));
  CHECK(clock.advance(0.5) == Approx(-1.0));  // the signed step of gait time
  CHECK(clock.time_s() == Approx(-0.5));
  clock.reverse();
  clock.advance(0.5);
  clock.set_speed(-3.0);  // a negative speed is no speed: reversing is the direction's job
  clock.advance(1.0);
  CHECK(clock.time_s() == Approx(0.5));
}

TEST_CASE("Changing speed or direction mid-gait never makes the body jump", "[gait]") {
  const RobotModel robot = testing::test_robot(16);
  const GaitSpec gait = testing::two_axis_gait({30, 45, 180, 0}, {30, 45, 180, 45});
  const GaitSampler sampler(robot);
  GaitFrame frame(16);
  GaitFrame previous(16);
  GaitClock clock;
  WavePhase phase;
  phase.reset(gait);
  const double dt = 0.01;
  // The steepest a joint can move in one tick at speed <= 3: amplitude * omega * dt * speed.
  const double max_step = 30.0 * M_PI * dt * 3.0;
  sampler.sample(gait, phase, Orientation::Upright, previous);
  double worst = 0.0;
  for (int tick = 1; tick <= 600; ++tick) {
    if (tick == 100) clock.set_speed(3.0);
    if (tick == 200) clock.reverse();
    if (tick == 300) clock.set_speed(0.5);
    if (tick == 400) clock.set_speed(0.0);
    if (tick == 450) clock.set_speed(1.0);
    phase.advance(gait, clock.advance(dt));
    sampler.sample(gait, phase, Orientation::Upright, frame);
    for (std::size_t n = 0; n < 16; ++n) {
      worst = std::max(worst, std::abs(frame.desired_deg[n] - previous.desired_deg[n]));
    }
    std::swap(frame, previous);
  }
  CHECK(worst <= max_step);
  CHECK(worst > 0.5 * max_step);  // the test did drive the gait fast
}
