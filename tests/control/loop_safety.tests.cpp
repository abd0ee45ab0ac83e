// The loop's safety behaviour on simulated servos, one test per defect of the core rework
// (issue 8) that the loop owns. Virtual time unless the test is about real time, and then with
// margins a loaded 2-core machine keeps.

#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <random>
#include <thread>

#include "loop_rig.hpp"
#include "snake/control/control_loop.hpp"
#include "snake/control/loop_runner.hpp"
#include "snake/core/process_clock.hpp"
#include "snake/sim/sim_bus.hpp"

using namespace snake;
using Catch::Matchers::Contains;
using snake::test::command;

namespace {

RobotModel robot(int modules = 8) {
  return test::small_robot(modules);
}
GaitSpec wave(const char* name, double amplitude, double temporal = 180.0) {
  return test::sine_gait(name, amplitude, 45.0, temporal, 1.0);
}

struct Rig : test::LoopRig {
  explicit Rig(std::vector<GaitSpec> gaits = {wave("sidewinding", 30.0), wave("rolling", 15.0)},
               int modules = 8)
      : LoopRig(robot(modules), std::move(gaits)) {}
};

double max_abs_change(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

}  // namespace

TEST_CASE("A stop during the start blend holds still: the goal does not change at all",
          "[control][defect3]") {
  Rig rig;
  rig.arm_and_start();
  rig.tick(40);  // 0.4 s into a 1 s blend
  rig.send(command(ActionId::MotionStop));
  int guard = 0;
  while (rig.loop.state() != MotionState::Armed && guard++ < 300) rig.tick();
  REQUIRE(rig.loop.state() == MotionState::Armed);
  const std::vector<double> held = rig.goals();
  for (int i = 0; i < 200; ++i) {
    rig.tick();
    REQUIRE(rig.goals() == held);
  }
}

TEST_CASE("Recovery after a reboot in FAULT: every servo has torque and holds its pose",
          "[control][defect4]") {
  Rig rig;
  rig.arm_and_start();
  rig.tick(50);
  rig.bus.chain().servo(3)->set_temperature_c(85.0);  // over the firmware's limit
  rig.tick(3);
  REQUIRE(rig.loop.state() == MotionState::Fault);
  rig.bus.chain().servo(3)->set_temperature_c(40.0);
  Command reboot = command(ActionId::ServoReboot);
  reboot.servo_id = 3;
  rig.send(reboot);
  int guard = 0;
  rig.tick();
  while (rig.bus.rebooting() && guard++ < 500) rig.tick();
  rig.tick(3);
  REQUIRE(rig.bus.feedback()[2].hardware_error == 0);
  rig.send(command(ActionId::MotionClearFault));
  rig.tick(2);
  REQUIRE(rig.loop.state() == MotionState::Armed);
  for (std::uint8_t id = 1; id <= 8; ++id) {
    INFO("servo " << int(id));
    CHECK(rig.bus.chain().servo(id)->torque_enabled());
    CHECK(rig.loop.last_snapshot().torque_expected[id - 1u] == 1);
  }
  for (std::size_t n = 0; n < 8; ++n) {
    CHECK(rig.loop.goal_deg()[n] == Approx(rig.bus.feedback()[n].position_deg).margin(0.5));
  }
  // And starting drives servos that all have torque.
  rig.send(command(ActionId::MotionStart));
  rig.tick(100);
  CHECK(rig.loop.state() == MotionState::Running);
  CHECK(std::abs(rig.bus.feedback()[2].position_deg - rig.loop.goal_deg()[2]) < 10.0);
}

TEST_CASE("A latched STOP survives unplugging and re-plugging the adapter", "[control][defect12]") {
  Rig rig;
  rig.arm_and_start();
  rig.tick(20);
  rig.loop.request_estop();
  rig.tick();
  REQUIRE(rig.loop.state() == MotionState::EStop);
  rig.bus.set_plugged_in(false);
  rig.tick(20);
  rig.bus.set_plugged_in(true);
  // The reconnect is one transaction per tick (each servo scanned, configured, its feedback
  // mapping checked): wait for it rather than for a number of ticks, then some more.
  for (int k = 0; k < 400 && !rig.bus.health().connected; ++k) rig.tick();
  REQUIRE(rig.bus.health().connected);
  rig.tick(10);
  CHECK(rig.loop.state() == MotionState::EStop);
  rig.send(command(ActionId::MotionArm));
  rig.send(command(ActionId::MotionStart));
  rig.tick(5);
  CHECK(rig.loop.state() == MotionState::EStop);
  rig.send(command(ActionId::MotionClearFault));
  rig.tick();
  CHECK(rig.loop.state() == MotionState::Disarmed);
  rig.send(command(ActionId::MotionArm));
  rig.tick();
  CHECK(rig.loop.state() == MotionState::Armed);
}

TEST_CASE("A live edit of a temporal frequency keeps the wave continuous", "[control][defect1]") {
  Rig rig({wave("sidewinding", 20.0)});
  rig.arm_and_start();
  rig.tick(2000);  // t = 20 s
  // The largest per-tick change of the desired angles without an edit...
  double plain = 0.0;
  std::vector<double> before = rig.desired();
  for (int i = 0; i < 100; ++i) {
    rig.tick();
    const std::vector<double> now = rig.desired();
    plain = std::max(plain, max_abs_change(before, now));
    before = now;
  }
  // ...and with the edit: no jump, only a slightly faster wave.
  rig.send(command(ActionId::GaitSet, "lateral.temporal_freq_deg_s", 200.0));
  double edited = 0.0;
  for (int i = 0; i < 300; ++i) {
    rig.tick();
    const std::vector<double> now = rig.desired();
    edited = std::max(edited, max_abs_change(before, now));
    before = now;
  }
  CHECK(edited <= plain * 1.2 + 1e-9);
}

TEST_CASE("No edit makes the desired trajectory faster than the robot's joint speed",
          "[control][defect1]") {
  // A slow gait (own peak joint speed well below the robot's 240 deg/s), then edits of every
  // parameter to random values in range, several at once, at random times.
  Rig rig({wave("sidewinding", 15.0, 60.0)}, 16);
  rig.arm_and_start();
  rig.tick(150);  // past the blend
  const std::vector<std::string>& paths = rig.loop.param_paths(0);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> before = rig.desired();
  double fastest = 0.0;
  for (int round = 0; round < 60; ++round) {
    for (int k = 0; k < 3; ++k) {
      const std::string& path = paths[rng() % paths.size()];
      if (path.find("temporal") != std::string::npos) continue;  // keeps the gait itself slow
      if (path.find("amplitude_deg") != std::string::npos) {
        rig.send(command(ActionId::GaitSet, path, 5.0 + 25.0 * unit(rng)));
        continue;
      }
      const std::size_t i = static_cast<std::size_t>(&path - paths.data());
      const double lo = rig.loop.last_snapshot().param_value[i];
      rig.send(command(ActionId::GaitSet, path, lo + (unit(rng) - 0.5) * 200.0));  // clamped
    }
    for (int i = 0; i < 30; ++i) {
      rig.tick();
      const std::vector<double> now = rig.desired();
      fastest = std::max(fastest, max_abs_change(before, now) / Rig::kPeriod);
      before = now;
    }
  }
  CHECK(fastest <= rig.model.max_joint_speed_deg_s * 1.02);
}

TEST_CASE(
    "Random operator commands never step a goal beyond the limiter, never go non-finite, "
    "and a stop holds within one tick",
    "[control][property]") {
  const RobotModel model = robot(8);
  const double v_max = model.max_joint_speed_deg_s;
  const double a_max = model.max_joint_accel_deg_s2;
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    Rig rig;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const std::vector<std::string>& paths = rig.loop.param_paths(0);
    rig.tick();  // the first tick seeds the goals from the servos
    std::vector<double> previous = rig.goals();
    std::vector<double> previous_v(8, 0.0);
    bool stop_pending = false;
    bool sent_before = false;
    std::vector<double> stopped_at;
    for (int tick = 0; tick < 3000; ++tick) {
      if (unit(rng) < 0.06) {
        const int pick = static_cast<int>(rng() % 22);
        Command c;
        switch (pick) {
          case 0:
            c = command(ActionId::MotionArm);
            break;
          case 1:
            c = command(ActionId::MotionStart);
            break;
          case 2:
            c = command(ActionId::MotionStop);
            break;
          case 3:
            c = command(ActionId::MotionClearFault);
            break;
          case 4:
            c = command(ActionId::MotionHome);
            break;
          case 5:
            c = command(ActionId::MotionDisarm);
            break;
          case 6:
            c = command(ActionId::GaitNext);
            break;
          case 7:
            c = command(ActionId::GaitPrev);
            break;
          case 8:
            c = command(ActionId::GaitReverse);
            break;
          case 9:
            c = command(ActionId::GaitFaster);
            break;
          case 10:
            c = command(ActionId::GaitSlower);
            break;
          case 11:
            c = command(ActionId::SteerLeft);
            break;
          case 12:
            c = command(ActionId::SteerRight);
            break;
          case 13:
            c = command(ActionId::SteerCenter);
            break;
          case 14:
            c = command(ActionId::BodySwapAxes);
            break;
          case 15:
            c = command(ActionId::ServoReboot);
            c.servo_id = 1 + static_cast<int>(rng() % 8);
            break;
          case 16:
            c = command(ActionId::GaitSelect, "rolling");
            break;
          case 17:
            c = command(ActionId::GaitIncrease, paths[rng() % paths.size()]);
            break;
          case 18:
            c = command(ActionId::GaitDecrease, paths[rng() % paths.size()]);
            break;
          case 19: {
            const double v = unit(rng) < 0.1 ? std::nan("") : (unit(rng) - 0.3) * 500.0;
            c = command(ActionId::GaitSet, paths[rng() % paths.size()], v);
            break;
          }
          default:
            rig.loop.request_estop();
            stop_pending = true;
            c = command(ActionId::RecordMark, "stop");
            break;
        }
        rig.send(c);
      }
      rig.tick();
      const std::vector<double> goal = rig.goals();
      // Only goals that are sent count: without torque the goal just follows the limp servos.
      const bool sent = rig.loop.last_snapshot().torque_on;
      const bool was_sent = sent_before;
      sent_before = sent;
      // Held: latched with torque on (a disarm while latched lets go, and the goal then follows
      // the limp servos).
      const bool held =
          rig.loop.state() == MotionState::EStop && rig.loop.last_snapshot().torque_on;
      for (std::size_t n = 0; n < 8; ++n) {
        REQUIRE(std::isfinite(goal[n]));
        const double v = sent && was_sent ? (goal[n] - previous[n]) / Rig::kPeriod : 0.0;
        INFO("seed " << seed << " tick " << tick << " module " << n);
        REQUIRE(std::abs(v) <= v_max + 1e-6);
        // A stop freezes the goal (the servos' profiles take the last degrees): the one
        // deliberate change of speed beyond the bound, to zero.
        if (sent && !(stop_pending && v == 0.0)) {
          REQUIRE(std::abs(v - previous_v[n]) <= a_max * Rig::kPeriod + 1e-6);
        }
        previous_v[n] = v;
      }
      if (stop_pending) {
        // Within one tick of the request the robot is stopped, and holds still while latched.
        REQUIRE(rig.loop.state() == MotionState::EStop);
        stopped_at = goal;
        stop_pending = false;
      } else if (held && !stopped_at.empty()) {
        REQUIRE(goal == stopped_at);
      } else {
        stopped_at.clear();
      }
      previous = goal;
    }
  }
}

TEST_CASE("Several producers submit concurrently and no command is lost unseen", "[control]") {
  Rig rig;
  constexpr int kEach = 3000;
  std::atomic<int> refused{0};
  auto produce = [&](CommandSource source) {
    for (int i = 0; i < kEach; ++i) {
      if (!rig.loop.submit(source, command(ActionId::GaitFaster))) refused.fetch_add(1);
    }
  };
  std::thread keyboard(produce, CommandSource::Keyboard);
  std::thread gamepad(produce, CommandSource::Gamepad);
  std::thread script(produce, CommandSource::Script);
  for (int i = 0; i < 400; ++i) rig.tick();
  keyboard.join();
  gamepad.join();
  script.join();
  for (int i = 0; i < 400; ++i) rig.tick();
  // Every command was either handled (each logs "speed x...") or refused and counted.
  const std::uint64_t handled = rig.loop.last_snapshot().event_count;
  CHECK(rig.loop.last_snapshot().commands_refused == static_cast<std::uint64_t>(refused.load()));
  CHECK(handled >= static_cast<std::uint64_t>(3 * kEach - refused.load()));
}

TEST_CASE("The stop wakes a sleeping control thread at once", "[control][realtime]") {
  // At 0.5 Hz the next deadline is 2 s away: a stop that waited for it would take that long.
  RobotModel model = robot(8);
  SimBus bus(model);
  LoopConfig config;
  config.rate_hz = 0.5;
  config.stale_timeout_s = 10.0;
  config.write_timeout_s = 10.0;
  ControlLoop loop(model, {wave("sidewinding", 20.0)}, bus, config);
  loop.start(process_seconds());
  loop.submit(command(ActionId::MotionArm));
  std::atomic<bool> keep_going{true};
  std::thread control([&] { loop.run(keep_going); });
  while (loop.last_snapshot().tick < 1) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const double asked = process_seconds();
  loop.request_estop();
  while (loop.heartbeat_s() < asked && process_seconds() - asked < 5.0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const double took = process_seconds() - asked;
  keep_going = false;
  control.join();
  CHECK(took < 1.0);  // generous: the bound without the wake is 1.9 s
}

namespace {

/// A bus that takes `cycle_s` of real time per read: slower than the rate asked of it.
class SlowBus final : public ServoBus {
 public:
  SlowBus(const RobotModel& robot, double cycle_s) : inner_(robot), cycle_s_(cycle_s) {}
  ScanReport open() override { return inner_.open(); }
  BusResult configure() override { return inner_.configure(); }
  BusResult set_torque(bool on) override { return inner_.set_torque(on); }
  BusResult write_goals(std::span<const double> g) override { return inner_.write_goals(g); }
  BusResult read_feedback(double now_s) override {
    std::this_thread::sleep_for(std::chrono::duration<double>(cycle_s_));
    return inner_.read_feedback(now_s);
  }
  std::span<const ServoFeedback> feedback() const override { return inner_.feedback(); }
  BusResult reboot(std::size_t m) override { return inner_.reboot(m); }
  bool try_reconnect(double now_s) override { return inner_.try_reconnect(now_s); }
  void close() override { inner_.close(); }
  BusHealth health() const override { return inner_.health(); }
  std::string describe() const override { return "slow bus"; }
  bool simulated() const override { return false; }

 private:
  SimBus inner_;
  double cycle_s_;
};

}  // namespace

TEST_CASE("A rate the bus cannot carry: the run keeps clock time, counts overruns, warns once",
          "[control][realtime][defect9]") {
  RobotModel model = robot(8);
  SlowBus bus(model, 0.004);  // at most ~250 cycles per second
  LoopConfig config;
  config.rate_hz = 1000.0;
  config.stale_timeout_s = 10.0;
  config.write_timeout_s = 10.0;
  ControlLoop loop(model, {wave("sidewinding", 20.0)}, bus, config);
  loop.enable_event_queue();
  LoopRunner runner(loop, LoopTime::Real);
  loop.start(process_seconds());
  runner.set_start(process_seconds());
  loop.submit(command(ActionId::MotionArm));
  loop.submit(command(ActionId::MotionStart));
  const double begun = process_seconds();
  while (runner.elapsed_s() < 1.5) runner.step();
  const double took = process_seconds() - begun;
  // 1.5 s of run time took about 1.5 s, not the 6 s that 1500 ticks of 4 ms would.
  CHECK(took < 3.0);
  CHECK(loop.overruns() > 0);
  // The gait's own time is the clock's.
  CHECK(loop.last_snapshot().gait_time_s > 1.0);
  int warnings = 0;
  while (const std::optional<ControlEvent> e = loop.pop_event()) {
    if (e->text_view().find("cannot hold 1000 Hz") != std::string_view::npos) {
      ++warnings;
      CHECK_THAT(std::string(e->text_view()), Contains("Hz is sustainable"));
    }
  }
  CHECK(warnings == 1);
}

TEST_CASE("A stop pressed while disarmed, then cleared, leaves the robot disarmed: it never arms",
          "[control][safety]") {
  // Nothing moves until the operator arms: clearing a stop must not arm a robot that was never
  // armed (with the hold policy the latch used to count as holding, and the clear re-armed).
  Rig rig;
  rig.tick(5);
  REQUIRE(rig.loop.state() == MotionState::Disarmed);
  rig.loop.request_estop();
  rig.tick();
  REQUIRE(rig.loop.state() == MotionState::EStop);
  CHECK_FALSE(rig.loop.last_snapshot().torque_on);
  rig.send(command(ActionId::MotionClearFault));
  rig.tick(5);
  CHECK(rig.loop.state() == MotionState::Disarmed);
  CHECK_FALSE(rig.loop.last_snapshot().torque_on);
  for (std::uint8_t id = 1; id <= 8; ++id) {
    INFO("servo id " << int(id));
    CHECK_FALSE(rig.servo(id).torque_enabled());
  }
  for (const std::uint8_t expected : rig.loop.core().torque_expected()) CHECK(expected == 0);
}
