#include "snake/gait/wave_phase.hpp"

#include <catch2/catch.hpp>

#include <cmath>

#include "snake/gait/gait_sampler.hpp"
#include "test_robot.hpp"

using namespace snake;
using Catch::Matchers::WithinAbs;
using snake::testing::phase_at;
using snake::testing::test_robot;
using snake::testing::two_axis_gait;

namespace {

double max_difference(const GaitFrame& a, const GaitFrame& b) {
  double worst = 0.0;
  for (std::size_t n = 0; n < a.desired_deg.size(); ++n) {
    worst = std::max(worst, std::abs(a.desired_deg[n] - b.desired_deg[n]));
  }
  return worst;
}

/// A gait with everything that has a phase: two components on an axis, a segment with its own
/// temporal frequency, a negated one, and a corner bend.
GaitSpec everything() {
  GaitSpec gait = two_axis_gait({20, 45, 180, 0}, {25, 30, -120, 45}, 3, -4);
  gait.axis(Axis::Vertical).extra.push_back({6, 135, 540, 10});
  gait.axis(Axis::Lateral).extra.push_back({4, -20, 75, 0});
  Segment front;
  front.name = "front";
  front.to_fraction = 0.4;
  front.axes[static_cast<std::size_t>(Axis::Vertical)]
      .value[static_cast<std::size_t>(WaveKey::TemporalFreq)] = 90.0;
  Segment rear;
  rear.name = "rear";
  rear.from_fraction = 0.6;
  rear.axes[static_cast<std::size_t>(Axis::Lateral)]
      .negate[static_cast<std::size_t>(WaveKey::TemporalFreq)] = true;
  gait.segments = {front, rear};
  gait.corner_bend = CornerBend{40.0, 1.0, 1.25, true};
  return gait;
}

}  // namespace

TEST_CASE("A temporal frequency edit at t = 20 s keeps every joint continuous",
          "[gait][regression]") {
  // Defect 1: the time-based equation shifted every phase by d omega * t (here 20 deg/s * 20 s):
  // desired angles jumped ~20 degrees in one tick. With integrated phase the edit changes how fast
  // the wave travels from now on, not where it is.
  const RobotModel robot = test_robot(16);
  GaitSpec gait = two_axis_gait({30, 45, 180, 0}, {30, 45, 180, 45});
  const GaitSampler sampler(robot);
  const double dt = 0.01;
  const WavePhase at_20s = phase_at(gait, 20.0);
  GaitFrame before(16), plain(16), edited(16);
  sampler.sample(gait, at_20s, Orientation::Upright, before);

  WavePhase unedited = at_20s;
  unedited.advance(gait, dt);
  sampler.sample(gait, unedited, Orientation::Upright, plain);

  GaitSpec faster = gait;
  faster.axis(Axis::Lateral).base.temporal_freq_deg_s = 200.0;
  WavePhase edit = at_20s;
  edit.advance(faster, dt);
  sampler.sample(faster, edit, Orientation::Upright, edited);

  const double tick_motion = max_difference(plain, before);
  const double edit_jump = max_difference(edited, plain);
  INFO("tick motion " << tick_motion << " deg, edit jump " << edit_jump << " deg");
  CHECK(tick_motion > 0.1);
  CHECK(edit_jump <= tick_motion);
  // The wave does travel faster from then on: after 1 s the lateral phase is 20 deg further on.
  for (int i = 1; i < 100; ++i) {
    unedited.advance(gait, dt);
    edit.advance(faster, dt);
  }
  CHECK_THAT(
      std::remainder(edit.phase_deg(0, Axis::Lateral, 0) - unedited.phase_deg(0, Axis::Lateral, 0),
                     360.0),
      WithinAbs(20.0 * 1.0, 1e-6));
}

TEST_CASE("Many small steps at constant frequencies equal one reset at the same time", "[gait]") {
  const RobotModel robot = test_robot(16);
  const GaitSpec gait = everything();
  const GaitSampler sampler(robot);
  WavePhase stepped;
  stepped.reset(gait);
  const double dt = 0.01;
  for (int i = 1; i <= 10000; ++i) stepped.advance(gait, dt);  // 100 s: many wraps
  const WavePhase direct = phase_at(gait, 100.0);
  CHECK_THAT(stepped.time_s(), WithinAbs(100.0, 1e-9));
  for (std::size_t c = 0; c < 2; ++c)
    CHECK(std::abs(stepped.phase_deg(0, Axis::Vertical, c)) < 720.0);
  CHECK_THAT(stepped.corner_travel_modules(), WithinAbs(direct.corner_travel_modules(), 1e-9));
  for (Orientation o : {Orientation::Upright, Orientation::OnSide}) {
    for (std::size_t n = 0; n < 16; ++n) {
      INFO("module " << n);
      CHECK_THAT(sampler.raw_angle(gait, n, stepped, o),
                 WithinAbs(sampler.raw_angle(gait, n, direct, o), 1e-9));
    }
  }
  // On the circle: 100 s at 180 deg/s is whole turns, so either side of 0 is right.
  CHECK_THAT(std::remainder(stepped.head_phase_deg() - direct.head_phase_deg(), 360.0),
             WithinAbs(0.0, 1e-9));
}

TEST_CASE("Constant-frequency playback equals the paper's omega * t equation", "[gait]") {
  const RobotModel robot = test_robot(16);
  const GaitSpec gait = two_axis_gait({30, 45, 90, 0}, {20, 45, 90, 30}, 5, -10);
  const GaitSampler sampler(robot);
  WavePhase phase;
  phase.reset(gait);
  for (int i = 0; i < 250; ++i) phase.advance(gait, 0.01);
  const double t = 2.5;
  CHECK_THAT(sampler.raw_angle(gait, 6, phase, Orientation::Upright),
             WithinAbs(5 + 30 * std::sin((45 * 6 + 90 * t) * M_PI / 180), 1e-9));
  CHECK_THAT(sampler.raw_angle(gait, 3, phase, Orientation::Upright),
             WithinAbs(-10 + 20 * std::sin((45 * 3 + 90 * t + 30) * M_PI / 180), 1e-9));
  // A reset at t is exactly the time-based equation, bit for bit.
  CHECK(sampler.raw_angle(gait, 3, phase_at(gait, t), Orientation::Upright) ==
        -10 + 20 * std::sin((45.0 * 3 + 90.0 * t + 30) * (M_PI / 180)));
}

TEST_CASE("Running the gait backward retraces it", "[gait]") {
  const RobotModel robot = test_robot(16);
  const GaitSpec gait = everything();
  const GaitSampler sampler(robot);
  WavePhase phase = phase_at(gait, 7.3);
  GaitFrame start(16), forward(16), back(16);
  sampler.sample(gait, phase, Orientation::Upright, start);
  for (int i = 0; i < 500; ++i) phase.advance(gait, 0.013);
  sampler.sample(gait, phase, Orientation::Upright, forward);
  CHECK(max_difference(forward, start) > 1.0);  // it did move
  for (int i = 0; i < 500; ++i) phase.advance(gait, -0.013);
  sampler.sample(gait, phase, Orientation::Upright, back);
  CHECK(max_difference(back, start) < 1e-9);
  CHECK_THAT(phase.corner_travel_modules(),
             WithinAbs(phase_at(gait, 7.3).corner_travel_modules(), 1e-9));
  // And past the start into negative gait time: the same as a reset there.
  for (int i = 0; i < 1000; ++i) phase.advance(gait, -0.013);
  GaitFrame negative(16), direct(16);
  sampler.sample(gait, phase, Orientation::Upright, negative);
  sampler.sample(gait, phase_at(gait, 7.3 - 13.0), Orientation::Upright, direct);
  CHECK(max_difference(negative, direct) < 1e-9);
  CHECK(phase.head_phase_deg() >= 0.0);
  CHECK(phase.head_phase_deg() < 360.0);
}

TEST_CASE("A segment's own temporal frequency has its own phase", "[gait]") {
  const RobotModel robot = test_robot(16);
  GaitSpec gait = everything();
  const GaitSampler sampler(robot);
  // Module 2 (centre 2.5/16) is in "front", whose vertical wave runs at 90 deg/s: its own phase.
  WavePhase phase;
  phase.reset(gait);
  for (int i = 0; i < 100; ++i) phase.advance(gait, 0.01);
  CHECK_THAT(phase.phase_deg(1, Axis::Vertical, 0), WithinAbs(90.0, 1e-9));
  CHECK_THAT(phase.phase_deg(0, Axis::Vertical, 0), WithinAbs(180.0, 1e-9));
  CHECK_THAT(phase.phase_deg(2, Axis::Lateral, 0), WithinAbs(120.0, 1e-9));  // rear negates -120
  CHECK_THAT(std::fmod(phase.phase_deg(1, Axis::Vertical, 1), 360.0),
             WithinAbs(180.0, 1e-9));  // extras: 540 deg, wrapped or not
  // Editing the base frequency leaves the segment's phase where it is, and the other way round.
  double& front_temporal = *gait.segments[0]
                                .axes[static_cast<std::size_t>(Axis::Vertical)]
                                .value[static_cast<std::size_t>(WaveKey::TemporalFreq)];
  gait.axis(Axis::Vertical).base.temporal_freq_deg_s = 360.0;
  front_temporal = 45.0;
  for (int i = 0; i < 100; ++i) phase.advance(gait, 0.01);
  CHECK_THAT(phase.phase_deg(1, Axis::Vertical, 0), WithinAbs(135.0, 1e-9));
  CHECK_THAT(phase.head_phase_deg(), WithinAbs(180.0, 1e-9));  // 180 + 360 deg

  // The module samples its segment's phase: 20 sin(45 * 2 + 135) + 6 sin(135 * 2 + phase + 10).
  const double extra_phase = phase.phase_deg(1, Axis::Vertical, 1);
  const double expected = 3 + 20 * std::sin((45.0 * 2 + 135.0) * M_PI / 180) +
                          6 * std::sin((135.0 * 2 + extra_phase + 10) * M_PI / 180);
  CHECK_THAT(sampler.raw_angle(gait, 2, phase, Orientation::Upright), WithinAbs(expected, 1e-9));
}

TEST_CASE("The corner bend travels with integrated cycles", "[gait]") {
  const RobotModel robot = test_robot(16);
  GaitSpec gait = two_axis_gait({0, 45, 180, 0}, {0, 0, 0, 0});  // a 2 s cycle, no wave
  gait.corner_bend = CornerBend{60.0, 1.0, 2.0, false};
  const GaitSampler sampler(robot);
  WavePhase phase;
  phase.reset(gait);
  for (int i = 0; i < 50; ++i) phase.advance(gait, 0.01);  // a quarter cycle: half a module on
  CHECK_THAT(sampler.raw_angle(gait, 1, phase, Orientation::Upright), WithinAbs(45.0, 1e-9));
  // Doubling the vertical frequency moves the bend on twice as fast from here, without a jump.
  GaitFrame before(16), after(16);
  sampler.sample(gait, phase, Orientation::Upright, before);
  gait.axis(Axis::Vertical).base.temporal_freq_deg_s = 360.0;
  sampler.sample(gait, phase, Orientation::Upright, after);
  CHECK(max_difference(before, after) == 0.0);
  for (int i = 0; i < 50; ++i) phase.advance(gait, 0.01);  // another half cycle: 1 module
  CHECK_THAT(phase.corner_travel_modules(), WithinAbs(1.5, 1e-9));
  CHECK_THAT(sampler.raw_angle(gait, 3, phase, Orientation::Upright), WithinAbs(45.0, 1e-9));
  // The same for modules_per_cycle: the bend's speed, not its position.
  gait.corner_bend->modules_per_cycle = 4.0;
  CHECK_THAT(sampler.raw_angle(gait, 3, phase, Orientation::Upright), WithinAbs(45.0, 1e-9));
  for (int i = 0; i < 25; ++i) phase.advance(gait, 0.01);  // a quarter cycle at 4: 1 module
  CHECK_THAT(phase.corner_travel_modules(), WithinAbs(2.5, 1e-9));
  // Played back at constant settings it is where the time-based equation put it.
  CHECK_THAT(phase_at(gait, 1.25).corner_travel_modules(),
             WithinAbs(4.0 * 360.0 * 1.25 / 360.0, 1e-12));
}

TEST_CASE("The head phase is the vertical base wave's, in 0..360", "[gait]") {
  const GaitSpec gait = two_axis_gait({30, 45, 180, 0}, {30, 45, 90, 45});
  CHECK_THAT(phase_at(gait, 0.5).head_phase_deg(), WithinAbs(90.0, 1e-12));
  CHECK_THAT(phase_at(gait, 20.25).head_phase_deg(), WithinAbs(45.0, 1e-9));
  CHECK_THAT(phase_at(gait, -0.5).head_phase_deg(), WithinAbs(270.0, 1e-12));
  CHECK(phase_at(gait, 2.0).head_phase_deg() == 0.0);
}

TEST_CASE("A phase knows which gaits it fits and never reads past its state", "[gait]") {
  const RobotModel robot = test_robot(16);
  const GaitSpec big = everything();
  const GaitSpec small = two_axis_gait({30, 45, 180, 0}, {30, 45, 180, 45});
  WavePhase phase = phase_at(small, 1.0);
  CHECK(phase.fits(small));
  CHECK_FALSE(phase.fits(big));
  CHECK(phase.phase_deg(2, Axis::Vertical, 0) == 0.0);
  CHECK(phase.phase_deg(0, Axis::Vertical, 1) == 0.0);
  // Sampling a gait the phase does not fit gives finite angles (the missing phases read 0).
  phase.advance(big, 0.01);
  GaitFrame frame(16);
  GaitSampler(robot).sample(big, phase, Orientation::Upright, frame);
  for (double d : frame.desired_deg) CHECK(std::isfinite(d));
  // A non-finite time or step is ignored: a phase is never NaN.
  CHECK(phase_at(small, std::nan("")).head_phase_deg() == 0.0);
  WavePhase p = phase_at(small, 1.0);
  p.advance(small, std::nan(""));
  p.advance(small, INFINITY);
  CHECK(p.time_s() == 1.0);
  CHECK_THAT(p.head_phase_deg(), WithinAbs(180.0, 1e-12));
}
