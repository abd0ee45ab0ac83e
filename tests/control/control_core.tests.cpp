// The pure update (ControlCore) without any bus: the inputs of a tick in, the requests out.
// Ticks are driven with a virtual clock.

#include "snake/control/control_core.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "control_fixtures.hpp"
#include "snake/control/gait_motion.hpp"

using namespace snake;
using Catch::Matchers::Contains;
using snake::test::command;

namespace {

RobotModel robot8() {
  return test::small_robot(8);
}
GaitSpec wave(double amplitude = 20.0) {
  return test::sine_gait("sidewinding", amplitude);
}

/// A source that plays zeros, then a NaN from the given tick on: a broken source.
class BrokenSource final : public MotionSource {
 public:
  explicit BrokenSource(int nan_after) : nan_after_(nan_after) {}
  std::string_view name() const override { return "broken"; }
  std::string_view kind() const override { return "test"; }
  void restart() override { ticks_ = 0; }
  void step(const MotionStep&, std::span<double> out) override {
    const double v = ticks_++ >= nan_after_ ? std::numeric_limits<double>::quiet_NaN() : 1.0;
    for (double& d : out) d = v;
  }
  std::size_t param_count() const override { return 0; }
  MotionParam param(std::size_t) const override { return {}; }
  void param_values(std::span<double>, std::span<double>) const override {}
  std::size_t find_param(std::string_view) const override { return 0; }
  void set_param_target(std::size_t, double) override {}
  double file_value(std::size_t) const override { return 0.0; }
  double phase_deg() const override { return 0.0; }
  double time_s() const override { return 0.0; }
  double transition_s() const override { return 0.1; }
  double peak_joint_speed_deg_s() const override { return 0.0; }

 private:
  int nan_after_;
  int ticks_ = 0;
};

/// A core and the feedback it is fed: the servos are wherever the goals were last tick.
struct CoreRig {
  RobotModel model = robot8();
  LoopConfig config;
  ControlCore core;
  std::vector<ServoFeedback> feedback;
  ScanReport scan;
  double t = 0.0;
  static constexpr double kPeriod = 0.01;

  explicit CoreRig(std::unique_ptr<MotionSource> source = nullptr)
      : core(model, sources(model, std::move(source)), config), feedback(8) {
    for (std::size_t n = 0; n < 8; ++n) {
      feedback[n].position_deg = 3.0 * static_cast<double>(n);
      feedback[n].stale = false;
      feedback[n].ever_read = true;
      feedback[n].temperature_c = 30.0;
    }
    core.start(0.0);
  }

  static std::vector<std::unique_ptr<MotionSource>> sources(const RobotModel& m,
                                                            std::unique_ptr<MotionSource> s) {
    std::vector<std::unique_ptr<MotionSource>> v;
    if (s) {
      v.push_back(std::move(s));
    } else {
      v.push_back(std::make_unique<GaitMotion>(m, wave()));
    }
    return v;
  }

  BusRequests tick(std::initializer_list<Command> commands = {}) {
    t += kPeriod;
    for (std::size_t n = 0; n < 8; ++n) feedback[n].last_ok_s = t;
    const std::vector<Command> list(commands);
    TickInput in;
    in.now_s = t;
    in.period_s = kPeriod;
    in.commands = list;
    in.feedback = feedback;
    in.scan = &scan;
    const BusRequests r = core.update(in);
    if (r.torque) core.torque_result(*r.torque, BusResult::success(), t);
    if (r.write_goals) {
      core.write_result(BusResult::success(), t);
      for (std::size_t n = 0; n < 8; ++n) feedback[n].position_deg = core.goal_deg()[n];
    }
    return r;
  }

  bool logged(std::string_view text) const {
    for (const ControlEvent& e : core.events().events()) {
      if (e.text_view().find(text) != std::string_view::npos) return true;
    }
    return false;
  }
};

}  // namespace

TEST_CASE("Arming is refused while a start-up finding makes holding unsafe", "[control][core]") {
  CoreRig rig;
  rig.scan.error("servo id 3 is an XL430-W250 (model 1060), the profile says xm430-w350");
  rig.tick({command(ActionId::MotionArm)});
  CHECK(rig.core.state() == MotionState::Disarmed);
  CHECK_THAT(std::string(rig.core.arm_block()), Contains("servo id 3 is an XL430"));
  CHECK(rig.logged("cannot arm: servo id 3"));
  rig.scan.findings.clear();
  const BusRequests r = rig.tick({command(ActionId::MotionArm)});
  CHECK(rig.core.state() == MotionState::Armed);
  REQUIRE(r.torque);
  CHECK(*r.torque);
}

TEST_CASE("Arming is refused while a servo reports an impossible position", "[control][core]") {
  CoreRig rig;
  rig.feedback[5].implausible = true;
  rig.feedback[5].position_deg = 1e6;
  rig.tick({command(ActionId::MotionArm)});
  CHECK(rig.core.state() == MotionState::Disarmed);
  CHECK_THAT(std::string(rig.core.arm_block()), Contains("servo id 6"));
  // Observing: the goal follows the servos but never takes the impossible value.
  CHECK(std::abs(rig.core.goal_deg()[5]) <= 90.0);
}

TEST_CASE("Arming is refused while a servo has never answered", "[control][core]") {
  CoreRig rig;
  rig.feedback[2].ever_read = false;
  rig.feedback[2].stale = true;
  rig.tick({command(ActionId::MotionArm)});
  CHECK(rig.core.state() == MotionState::Disarmed);
  CHECK_THAT(std::string(rig.core.arm_block()), Contains("servo id 3 is not answering"));
}

TEST_CASE("Arming sets the Bus Watchdog and disarming clears it", "[control][core]") {
  CoreRig rig;
  BusRequests r = rig.tick({command(ActionId::MotionArm)});
  REQUIRE(r.watchdog_s);
  CHECK(*r.watchdog_s == Approx(rig.config.bus_watchdog_s));
  r = rig.tick({command(ActionId::MotionDisarm)});
  REQUIRE(r.watchdog_s);
  CHECK(*r.watchdog_s == 0.0);
  REQUIRE(r.torque);
  CHECK_FALSE(*r.torque);
}

TEST_CASE("A non-finite edit is refused and the value kept", "[control][core]") {
  CoreRig rig;
  const std::size_t amp = rig.core.source().find_param("lateral.amplitude_deg");
  const double before = rig.core.source().param(amp).target;
  for (double bad : {std::nan(""), HUGE_VAL, -HUGE_VAL}) {
    rig.tick({command(ActionId::GaitSet, "lateral.amplitude_deg", bad)});
    CHECK(rig.core.source().param(amp).target == before);
    CHECK(rig.logged("is not a number"));
  }
}

TEST_CASE("A source that produces a non-finite angle is a fault and never reaches a goal",
          "[control][core]") {
  CoreRig rig(std::make_unique<BrokenSource>(30));
  rig.tick({command(ActionId::MotionArm)});
  rig.tick({command(ActionId::MotionStart)});
  for (int i = 0; i < 60; ++i) {
    rig.tick();
    for (double g : rig.core.goal_deg()) REQUIRE(std::isfinite(g));
  }
  CHECK(rig.core.state() == MotionState::Fault);
  CHECK_THAT(std::string(rig.core.reason()), Contains("non-finite"));
}

TEST_CASE("A failed recording stops the gait and the robot holds", "[control][core]") {
  CoreRig rig;
  rig.tick({command(ActionId::MotionArm)});
  rig.tick({command(ActionId::MotionStart)});
  rig.tick();
  REQUIRE(rig.core.state() == MotionState::Running);
  rig.t += CoreRig::kPeriod;
  TickInput in;
  in.now_s = rig.t;
  in.period_s = CoreRig::kPeriod;
  in.feedback = rig.feedback;
  in.scan = &rig.scan;
  in.recording_failed = true;
  rig.core.update(in);
  CHECK(rig.core.state() == MotionState::Stopping);
  CHECK(rig.core.recording_failed());
  CHECK(rig.logged("recording cannot be written"));
  for (int i = 0; i < 200; ++i) rig.tick();
  CHECK(rig.core.state() == MotionState::Armed);
  CHECK(rig.core.torque_on());
}

TEST_CASE("A failed arming (torque refused) goes back to disarmed", "[control][core]") {
  CoreRig rig;
  rig.t += CoreRig::kPeriod;
  const Command arm = command(ActionId::MotionArm);
  TickInput in;
  in.now_s = rig.t;
  in.period_s = CoreRig::kPeriod;
  in.commands = std::span<const Command>(&arm, 1);
  in.feedback = rig.feedback;
  in.scan = &rig.scan;
  const BusRequests r = rig.core.update(in);
  REQUIRE(r.torque);
  rig.core.torque_result(true, {BusStatus::Partial, "id 4 did not acknowledge"}, rig.t);
  CHECK(rig.core.state() == MotionState::Disarmed);
  CHECK(rig.logged("cannot arm: id 4 did not acknowledge"));
}

TEST_CASE("The stop state has one name on screen and in files: STOP / stop", "[control][core]") {
  // The status bar shows the upper case of these; the CSV and the headless summary the words.
  CHECK(std::string(motion_state_name(MotionState::EStop)) == "stop");
  CHECK(std::string(motion_state_name(MotionState::Fault)) == "fault");
  CHECK(std::string(motion_state_name(MotionState::Stopping)) == "stopping");
  CHECK(std::string(motion_state_name(MotionState::Disarmed)) == "disarmed");
}

TEST_CASE("An operator's stop is logged as an action, a fault as a fault", "[control][core]") {
  auto kind_of = [](const ControlCore& core, std::string_view text) {
    for (const ControlEvent& e : core.events().events()) {
      if (e.text_view().find(text) != std::string_view::npos) return e.kind;
    }
    FAIL("no event with '" << text << "'");
    return EventKind::Info;
  };
  SECTION("the stop key") {
    CoreRig rig;
    rig.tick({command(ActionId::MotionArm)});
    rig.core.events().clear();
    rig.tick({command(ActionId::MotionEstop)});
    REQUIRE(rig.core.state() == MotionState::EStop);
    CHECK(kind_of(rig.core, "STOP: stop key") == EventKind::Action);
  }
  SECTION("the stop flag (a signal, the UI's stop)") {
    CoreRig rig;
    rig.tick({command(ActionId::MotionArm)});
    rig.core.events().clear();
    rig.t += CoreRig::kPeriod;
    TickInput in;
    in.now_s = rig.t;
    in.period_s = CoreRig::kPeriod;
    in.feedback = rig.feedback;
    in.scan = &rig.scan;
    in.estop = true;
    rig.core.update(in);
    REQUIRE(rig.core.state() == MotionState::EStop);
    CHECK(kind_of(rig.core, "STOP: stop requested") == EventKind::Action);
  }
  SECTION("a quit") {
    CoreRig rig;
    rig.tick({command(ActionId::MotionArm)});
    rig.core.events().clear();
    rig.core.latch_estop(rig.t, "quit");
    REQUIRE(rig.core.state() == MotionState::EStop);
    CHECK(kind_of(rig.core, "STOP: quit") == EventKind::Action);
  }
  SECTION("a fault stays a fault") {
    CoreRig rig(std::make_unique<BrokenSource>(5));
    rig.tick({command(ActionId::MotionArm)});
    rig.tick({command(ActionId::MotionStart)});
    rig.core.events().clear();
    for (int i = 0; i < 20 && rig.core.state() != MotionState::Fault; ++i) rig.tick();
    REQUIRE(rig.core.state() == MotionState::Fault);
    CHECK(kind_of(rig.core, "FAULT: the motion source") == EventKind::Fault);
  }
}
