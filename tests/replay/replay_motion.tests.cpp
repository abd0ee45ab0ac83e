// A recorded run as a motion source: what the factory refuses, the interpolation, the blend-in,
// the end; then in the real control loop on simulated servos (virtual time): nothing before
// arming, the goals follow the recording, the stop latches, nothing non-finite is sent.

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "../control/control_fixtures.hpp"
#include "snake/control/control_loop.hpp"
#include "snake/replay/replay_motion.hpp"
#include "snake/sim/sim_bus.hpp"

using namespace snake;
using Catch::Matchers::Contains;
using snake::test::command;

namespace {

constexpr std::size_t kModules = 8;
constexpr double kDt = 0.01;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;

/// Module m's recorded goal `t` seconds into the run: from straight out and back, starting and
/// ending at rest (as a real run's goals do), each module its own amplitude and sign.
double wave(std::size_t m, double t) {
  const double amplitude = (10.0 + 3.0 * static_cast<double>(m)) * (m % 2 == 0 ? 1.0 : -1.0);
  return amplitude * 0.5 * (1.0 - std::cos(2.0 * kPi * 0.5 * t));
}

/// `armed` rows holding straight, `running` rows of wave(), `after` rows armed again at the
/// last pose; at 100 Hz from t = 1 s, named run.csv.
Recording recording(std::size_t running = 200, std::size_t armed = 10, std::size_t after = 10,
                    std::size_t modules = kModules) {
  Recording r;
  r.path = "/tmp/some/folder/run.csv";
  r.modules = modules;
  const std::size_t total = armed + running + after;
  for (std::size_t i = 0; i < total; ++i) {
    TickRecord row;
    row.resize(modules, 0);
    row.t_s = 1.0 + static_cast<double>(i) * kDt;
    row.tick = 100 + i;
    const bool moving = i >= armed && i < armed + running;
    row.state = !moving                     ? MotionState::Armed
                : i + 20 >= armed + running ? MotionState::Stopping
                                            : MotionState::Running;
    const double t =
        static_cast<double>(std::min(std::max(i, armed), armed + running - 1) - armed) * kDt;
    for (std::size_t m = 0; m < modules; ++m) {
      row.goal_deg[m] = i < armed ? 0.0 : wave(m, t);
      row.desired_deg[m] = row.goal_deg[m];
    }
    r.rows.push_back(std::move(row));
  }
  return r;
}

std::unique_ptr<RecordingMotion> make(const Recording& r, const RobotModel& robot) {
  std::string error;
  std::unique_ptr<RecordingMotion> m = make_recording_motion(r, robot, error);
  INFO(error);
  REQUIRE(m != nullptr);
  CHECK(error.empty());
  return m;
}

std::string refusal(const Recording& r, const RobotModel& robot) {
  std::string error;
  const std::unique_ptr<RecordingMotion> m = make_recording_motion(r, robot, error);
  CHECK(m == nullptr);
  return error;
}

MotionStep tick_step(double dt = kDt, bool blending = false) {
  MotionStep s;
  s.wall_dt_s = kDt;
  s.source_dt_s = dt;
  s.joint_speed_limit_deg_s = 240.0;
  s.blending_in = blending;
  return s;
}

}  // namespace

TEST_CASE("A recording for another number of modules is refused, naming both", "[replay][motion]") {
  const RobotModel robot = test::small_robot(kModules);
  const std::string why = refusal(recording(200, 10, 10, 4), robot);
  CHECK_THAT(why, Contains("run.csv") && Contains("4 modules") && Contains("'test' has 8"));
}

TEST_CASE("A recording that never ran, or moved for one row, is refused", "[replay][motion]") {
  const RobotModel robot = test::small_robot(kModules);
  Recording idle = recording();
  for (TickRecord& row : idle.rows) row.state = MotionState::Armed;
  CHECK_THAT(refusal(idle, robot), Contains("run.csv") && Contains("never ran"));
  Recording disarmed = idle;
  for (TickRecord& row : disarmed.rows) row.state = MotionState::Disarmed;
  CHECK_THAT(refusal(disarmed, robot), Contains("never ran"));
  Recording empty = idle;
  empty.rows.clear();
  CHECK_THAT(refusal(empty, robot), Contains("never ran"));
  Recording one = idle;
  one.rows[5].state = MotionState::Running;
  CHECK_THAT(refusal(one, robot), Contains("one row only") && Contains("row 5"));
}

TEST_CASE("A module whose goals are all NaN is refused, single NaNs hold the previous goal",
          "[replay][motion]") {
  const RobotModel robot = test::small_robot(kModules);
  Recording r = recording();
  for (TickRecord& row : r.rows) row.goal_deg[2] = kNaN;
  CHECK_THAT(refusal(r, robot), Contains("module 2 (servo id 3)") && Contains("no finite goal"));

  Recording gaps = recording();
  // Rows 10 and 11 are the first two played: module 1 has none there, then one at row 12;
  // module 4 loses rows 50..52 mid-run.
  gaps.rows[10].goal_deg[1] = kNaN;
  gaps.rows[11].goal_deg[1] = kNaN;
  for (std::size_t i = 50; i <= 52; ++i) gaps.rows[i].goal_deg[4] = kNaN;
  const std::unique_ptr<RecordingMotion> m = make(gaps, robot);
  std::vector<double> out(kModules);
  m->sample(0.0, out);
  CHECK(out[1] == gaps.rows[12].goal_deg[1]);  // the first finite one, before it
  for (std::size_t i = 50; i <= 52; ++i) {
    m->sample(static_cast<double>(i - 10) * kDt, out);
    CHECK(out[4] == Approx(gaps.rows[49].goal_deg[4]).margin(1e-9));  // held
    CHECK(out[3] == Approx(gaps.rows[i].goal_deg[3]).margin(1e-9));
  }
}

TEST_CASE("A goal outside the robot's joint limits is refused with its time and module",
          "[replay][motion]") {
  RobotModel robot = test::small_robot(kModules);
  Recording r = recording();
  r.rows[42].goal_deg[5] = 95.0;
  CHECK_THAT(refusal(r, robot), Contains("row 42") && Contains("t = 1.420 s") &&
                                    Contains("module 5 (servo id 6)") && Contains("95.000") &&
                                    Contains("outside its joint limits [-90, 90]"));
  // Tighter limits than the run needed: refused, not clamped.
  robot.modules[7].min_deg = -20.0;
  CHECK_THAT(refusal(recording(), robot), Contains("module 7") && Contains("[-20, 90]"));
  // The rows held before the run are not played, so they are not checked either.
  Recording before = recording();
  before.rows[3].goal_deg[0] = 120.0;
  CHECK(make(before, test::small_robot(kModules))->rows() == 200);
}

TEST_CASE("The rows played: the first run, from its first moving row to its last",
          "[replay][motion]") {
  const RobotModel robot = test::small_robot(kModules);
  Recording r = recording(200, 10, 10);
  // A second run after a fault: not played (the fault ends the first).
  r.rows[215].state = MotionState::Fault;
  r.rows[216].state = MotionState::Running;
  r.rows[217].state = MotionState::Running;
  const std::unique_ptr<RecordingMotion> m = make(r, robot);
  CHECK(m->rows() == 200);
  CHECK(m->first_row() == 10);
  CHECK(m->first_row_t_s() == Approx(1.10));
  CHECK(m->duration_s() == Approx(1.99));
  CHECK(m->name() == "replay:run.csv");
  CHECK(m->kind() == "replay");
  CHECK(m->param_count() == 0);
  CHECK_THAT(m->description(), Contains("rows 10 to 209") && Contains("after the fault"));
  // Holding armed between two moves is part of the run.
  Recording pause = recording(200, 10, 10);
  for (std::size_t i = 100; i < 120; ++i) pause.rows[i].state = MotionState::Armed;
  CHECK(make(pause, robot)->rows() == 200);
  // Time that does not increase is refused.
  Recording back = recording();
  back.rows[30].t_s = back.rows[29].t_s;
  CHECK_THAT(refusal(back, robot), Contains("row 30") && Contains("does not increase"));
}

TEST_CASE("Interpolation is exact at the rows and linear between them", "[replay][motion]") {
  const RobotModel robot = test::small_robot(kModules);
  const Recording r = recording();
  const std::unique_ptr<RecordingMotion> m = make(r, robot);
  std::vector<double> out(kModules);
  for (std::size_t k = 0; k < 200; k += 7) {
    m->sample(r.rows[10 + k].t_s - r.rows[10].t_s, out);
    for (std::size_t n = 0; n < kModules; ++n) CHECK(out[n] == Approx(r.rows[10 + k].goal_deg[n]));
  }
  // A quarter of the way from row 40 to row 41.
  m->sample(0.3025, out);
  for (std::size_t n = 0; n < kModules; ++n) {
    const double a = r.rows[40].goal_deg[n];
    const double b = r.rows[41].goal_deg[n];
    CHECK(out[n] == Approx(a + 0.25 * (b - a)).margin(1e-9));
  }
  // Stepping gives the same as sampling, tick after tick.
  std::vector<double> sampled(kModules);
  m->step(tick_step(0.0025), out);
  for (int i = 0; i < 150; ++i) {
    m->step(tick_step(0.0075), out);
    m->sample(m->time_s(), sampled);
    for (std::size_t n = 0; n < kModules; ++n) REQUIRE(out[n] == Approx(sampled[n]).margin(1e-9));
  }
  CHECK(m->time_s() == Approx(0.0025 + 150 * 0.0075));
  CHECK(m->phase_deg() == Approx(m->time_s() / m->duration_s() * 359.999));
}

TEST_CASE("The replay holds its first pose while the loop blends in", "[replay][motion]") {
  const RobotModel robot = test::small_robot(kModules);
  const Recording r = recording();
  const std::unique_ptr<RecordingMotion> m = make(r, robot);
  std::vector<double> out(kModules);
  for (int i = 0; i < 300; ++i) {
    m->step(tick_step(kDt, true), out);
    REQUIRE(m->time_s() == 0.0);
    for (std::size_t n = 0; n < kModules; ++n) REQUIRE(out[n] == r.rows[10].goal_deg[n]);
  }
  m->step(tick_step(kDt, false), out);
  CHECK(m->time_s() == Approx(kDt));
  // The blend is sized to the first pose: at least 3 s.
  CHECK(m->transition_s() == RecordingMotion::kMinTransitionS);
}

TEST_CASE("The replay finishes at its last row, restarts at its first", "[replay][motion]") {
  const RobotModel robot = test::small_robot(kModules);
  const Recording r = recording();
  const std::unique_ptr<RecordingMotion> m = make(r, robot);
  std::vector<double> out(kModules);
  int ticks = 0;
  while (!m->finished() && ticks < 1000) {
    m->step(tick_step(), out);
    ++ticks;
  }
  CHECK(m->finished());
  CHECK(ticks == Approx(199).margin(1));
  for (std::size_t n = 0; n < kModules; ++n) CHECK(out[n] == r.rows[209].goal_deg[n]);
  CHECK(m->phase_deg() < 360.0);
  m->step(tick_step(), out);  // past the end: holds the last pose
  for (std::size_t n = 0; n < kModules; ++n) CHECK(out[n] == r.rows[209].goal_deg[n]);
  m->restart();
  CHECK(m->time_s() == 0.0);
  CHECK_FALSE(m->finished());
  m->step(tick_step(0.0), out);
  for (std::size_t n = 0; n < kModules; ++n) CHECK(out[n] == r.rows[10].goal_deg[n]);
}

TEST_CASE("The replay plays no faster than recorded, backwards down to its start, and finite",
          "[replay][motion]") {
  const RobotModel robot = test::small_robot(kModules);
  const std::unique_ptr<RecordingMotion> m = make(recording(), robot);
  std::vector<double> out(kModules);
  m->step(tick_step(0.5), out);  // gait.faster: at most wall time
  CHECK(m->time_s() == Approx(kDt));
  m->step(tick_step(-0.004), out);  // gait.reverse
  CHECK(m->time_s() == Approx(0.006));
  for (int i = 0; i < 10; ++i) m->step(tick_step(-kDt), out);
  CHECK(m->time_s() == 0.0);
  CHECK_FALSE(m->finished());
  m->step(tick_step(kNaN), out);
  MotionStep odd = tick_step(kDt);
  odd.wall_dt_s = std::numeric_limits<double>::infinity();
  m->step(odd, out);
  CHECK(m->time_s() == 0.0);
  for (double v : out) CHECK(std::isfinite(v));
}

TEST_CASE("The replay's peak joint speed is the recording's fastest step", "[replay][motion]") {
  const RobotModel robot = test::small_robot(kModules);
  const Recording r = recording();
  const std::unique_ptr<RecordingMotion> m = make(r, robot);
  double peak = 0.0;
  for (std::size_t i = 11; i < 210; ++i) {
    for (std::size_t n = 0; n < kModules; ++n) {
      peak = std::max(peak, std::fabs(r.rows[i].goal_deg[n] - r.rows[i - 1].goal_deg[n]) / kDt);
    }
  }
  CHECK(m->peak_joint_speed_deg_s() == Approx(peak));
  // Module 7 (amplitude 31 deg) at 0.5 Hz: 31 pi / 2 deg/s at most.
  CHECK(peak == Approx(31.0 * kPi / 2.0).epsilon(0.01));
  // A first pose far from straight takes longer to blend into.
  RobotModel slow = robot;
  slow.max_joint_speed_deg_s = 10.0;
  Recording bent = r;
  for (std::size_t i = 0; i < bent.rows.size(); ++i) bent.rows[i].goal_deg[0] = 60.0;
  CHECK(make(bent, slow)->transition_s() == Approx(3.0 * 60.0 / 10.0));
}

namespace {

/// The simulated servos, watched: every goal frame the loop sends.
class WatchedBus : public SimBus {
 public:
  using SimBus::SimBus;
  BusResult write_goals(std::span<const double> goal_deg) override {
    note(goal_deg);
    return SimBus::write_goals(goal_deg);
  }
  CycleResult cycle(std::span<const double> goal_deg, double now_s) override {
    note(goal_deg);
    return SimBus::cycle(goal_deg, now_s);
  }
  int frames = 0;
  int nonfinite = 0;

 private:
  void note(std::span<const double> goal_deg) {
    ++frames;
    for (double g : goal_deg) nonfinite += std::isfinite(g) ? 0 : 1;
  }
};

std::vector<std::unique_ptr<MotionSource>> replay_of(const Recording& r, const RobotModel& robot) {
  std::vector<std::unique_ptr<MotionSource>> more;
  more.push_back(make(r, robot));
  return more;
}

struct ReplayRig {
  RobotModel model = test::small_robot(kModules);
  Recording recorded;
  WatchedBus bus;
  ControlLoop loop;
  double t = 0.0;

  explicit ReplayRig(Recording r)
      : recorded(std::move(r)),
        bus(model),
        loop(model, {test::sine_gait("wave", 20.0)}, {}, bus, LoopConfig{}, false,
             replay_of(recorded, model)) {
    loop.start(t);
  }
  void tick(int n = 1) {
    for (int i = 0; i < n; ++i) {
      t += kDt;
      loop.tick(t, kDt);
    }
  }
  void send(const Command& c) { REQUIRE(loop.submit(c)); }
  std::vector<double> positions() {
    std::vector<double> p;
    for (const ServoFeedback& f : bus.feedback()) p.push_back(f.position_deg);
    return p;
  }
  std::size_t replay_index() const { return loop.gait_index("replay:run.csv"); }
};

}  // namespace

TEST_CASE("The loop lists the replay after the library's sources, kind replay", "[replay][loop]") {
  ReplayRig rig(recording());
  REQUIRE(rig.loop.source_count() == 2);
  CHECK(rig.replay_index() == 1);
  CHECK(rig.loop.source_name(1) == "replay:run.csv");
  CHECK(rig.loop.source_kind(1) == "replay");
  CHECK(rig.loop.source_kind(0) == "gait");
  CHECK(rig.loop.teach_slot() == rig.loop.source_count());
  CHECK(rig.loop.param_paths(1).empty());
}

TEST_CASE("Nothing moves before arming, and once armed and started the goals follow the recording",
          "[replay][loop]") {
  ReplayRig rig(recording(300));
  rig.send(command(ActionId::GaitSelect, "replay:run.csv"));
  rig.tick();
  REQUIRE(rig.loop.last_snapshot().gait == rig.replay_index());
  const std::vector<double> at_rest = rig.positions();
  rig.send(command(ActionId::MotionStart));
  rig.tick(100);
  CHECK(rig.loop.state() == MotionState::Disarmed);
  const std::vector<double> still = rig.positions();
  for (std::size_t n = 0; n < kModules; ++n) CHECK(still[n] == Approx(at_rest[n]).margin(0.2));

  rig.send(command(ActionId::MotionArm));
  rig.tick();
  rig.send(command(ActionId::MotionStart));
  rig.tick();
  REQUIRE(rig.loop.state() == MotionState::Running);
  // The blend: the source holds its start, the body goes there.
  int ticks = 0;
  while (rig.loop.last_snapshot().blending && ticks < 1000) {
    REQUIRE(rig.loop.last_snapshot().gait_time_s == 0.0);
    rig.tick();
    ++ticks;
  }
  CHECK(ticks * kDt == Approx(RecordingMotion::kMinTransitionS).margin(0.05));
  // Then every goal sent is the recording's, tick for tick.
  double worst = 0.0;
  int compared = 0;
  while (rig.loop.state() == MotionState::Running && compared < 2000) {
    const LoopSnapshot& s = rig.loop.last_snapshot();
    const auto row = static_cast<std::size_t>(std::lround(s.gait_time_s / kDt)) + 10;
    REQUIRE(std::fabs(s.gait_time_s - static_cast<double>(row - 10) * kDt) < 1e-6);
    for (std::size_t n = 0; n < kModules; ++n) {
      worst =
          std::max(worst, std::fabs(rig.loop.goal_deg()[n] - rig.recorded.rows[row].goal_deg[n]));
    }
    ++compared;
    rig.tick();
  }
  INFO("ticks compared " << compared << ", worst " << worst << " deg, time "
                         << rig.loop.last_snapshot().gait_time_s << ", blend ticks " << ticks);
  CHECK(compared == Approx(299).margin(2));
  CHECK(worst < 1e-6);
  // At its end the loop ramps to rest and holds (the one-shot's ending).
  rig.tick(200);
  CHECK(rig.loop.state() == MotionState::Armed);
  for (std::size_t n = 0; n < kModules; ++n) {
    CHECK(rig.loop.goal_deg()[n] == Approx(rig.recorded.rows[309].goal_deg[n]).margin(1e-6));
  }
  CHECK(rig.bus.nonfinite == 0);
}

TEST_CASE("The stop key mid-replay latches and nothing moves further", "[replay][loop]") {
  ReplayRig rig(recording(300));
  rig.send(command(ActionId::GaitSelect, "replay:run.csv"));
  rig.send(command(ActionId::MotionArm));
  rig.tick();
  rig.send(command(ActionId::MotionStart));
  rig.tick(400);  // through the blend, 1 s into the run
  REQUIRE(rig.loop.state() == MotionState::Running);
  REQUIRE(rig.loop.last_snapshot().gait_time_s > 0.5);
  rig.send(command(ActionId::MotionEstop));
  rig.tick();
  REQUIRE(rig.loop.state() == MotionState::EStop);
  const std::vector<double> held(rig.loop.goal_deg().begin(), rig.loop.goal_deg().end());
  const double time = rig.loop.last_snapshot().gait_time_s;
  for (int i = 0; i < 300; ++i) {
    rig.tick();
    for (std::size_t n = 0; n < kModules; ++n) REQUIRE(rig.loop.goal_deg()[n] == held[n]);
  }
  CHECK(rig.loop.last_snapshot().gait_time_s == time);
  // A start while latched is refused.
  rig.send(command(ActionId::MotionStart));
  rig.tick(50);
  CHECK(rig.loop.state() == MotionState::EStop);
  for (std::size_t n = 0; n < kModules; ++n) CHECK(rig.loop.goal_deg()[n] == held[n]);
}

TEST_CASE("A recording with NaN goals sends only finite goals", "[replay][loop]") {
  Recording r = recording(300);
  for (std::size_t i = 10; i < 310; i += 3) r.rows[i].goal_deg[i % kModules] = kNaN;
  ReplayRig rig(std::move(r));
  rig.send(command(ActionId::GaitSelect, "replay:run.csv"));
  rig.send(command(ActionId::MotionArm));
  rig.tick();
  rig.send(command(ActionId::MotionStart));
  for (int i = 0; i < 800; ++i) {
    rig.tick();
    for (double g : rig.loop.goal_deg()) REQUIRE(std::isfinite(g));
  }
  CHECK(rig.bus.frames > 700);
  CHECK(rig.bus.nonfinite == 0);
  CHECK(rig.loop.state() == MotionState::Armed);  // played to its end and holding
}
