#pragma once

// Hand-made inputs for the view tests: a robot, two gaits, a keymap's help lines, and snapshots
// of a 16-module sidewinder, all built in code (no files) and fully deterministic.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "snake/bus/protocol.hpp"
#include "snake/gait/gait_params.hpp"
#include "snake/kinematics/backbone.hpp"
#include "snake/view/console_view.hpp"

namespace snake::testing {

inline RobotModel view_robot(std::size_t modules = 16) {
  RobotModel r;
  r.name = "test";
  for (std::size_t n = 0; n < modules; ++n) {
    r.modules.push_back(ModuleSpec{static_cast<int>(n + 1), 0.0, 1, -90.0, 90.0});
  }
  r.module_length_m = 0.057;
  r.temperature_limit_c = 70.0;
  r.current_limit_ma = 1500.0;
  return r;
}

inline GaitSpec sidewinding() {
  GaitSpec g;
  g.name = "sidewinding";
  g.description = "moves sideways: vertical and lateral waves a quarter-wave apart";
  g.axis(Axis::Vertical).base = {29.0, 45.0, 180.0, 0.0};
  g.axis(Axis::Lateral).base = {29.0, 45.0, 180.0, 45.0};
  g.tuning = {{"vertical.amplitude_deg", {0.0, 60.0, 1.0}},
              {"lateral.amplitude_deg", {0.0, 60.0, 1.0}},
              {"lateral.phase_deg", {-90.0, 90.0, 5.0}}};
  return g;
}

inline GaitSpec linear_progression() {
  GaitSpec g;
  g.name = "linear_progression";
  g.description = "inchworm: a vertical travelling wave, lateral modules straight";
  g.axis(Axis::Vertical).base = {30.0, 60.0, 150.0, 0.0};
  return g;
}

inline GaitSpec rolling() {
  GaitSpec g;
  g.name = "rolling";
  g.description = "rolls sideways about its own axis";
  g.axis(Axis::Vertical).base = {15.0, 0.0, 180.0, 0.0};
  g.axis(Axis::Lateral).base = {15.0, 0.0, 180.0, 90.0};
  return g;
}

/// A keymap like the shipped default, as the help overlay and the footer receive it.
inline std::vector<KeyHelp> view_keys() {
  return {
      {"?", "ui.help", "show or hide the keymap help", false},
      {"space", "motion.estop", "stop now per the robot's stop policy", false},
      {"a", "motion.arm", "torque on, holding the present pose", false},
      {"d", "motion.disarm", "torque off: the robot goes limp", false},
      {"s", "motion.start", "start the selected gait", false},
      {"w", "motion.start", "start the selected gait while held", true},
      {"x", "motion.stop", "ramp the gait to rest, then hold", false},
      {"c", "motion.clear_fault", "clear a latched stop or fault", false},
      {"h", "motion.home", "move to the straight pose and hold", false},
      {"g", "ui.gait_picker", "open the gait picker", false},
      {"up", "ui.param_prev", "move the parameter cursor up", false},
      {"down", "ui.param_next", "move the parameter cursor down", false},
      {"+", "ui.param_increase", "raise the parameter under the cursor", false},
      {"-", "ui.param_decrease", "lower the parameter under the cursor", false},
      {"r", "gait.reverse", "reverse the direction of travel", false},
      {"]", "gait.faster", "speed the gait up by a step", false},
      {"[", "gait.slower", "slow the gait down by a step", false},
      {"left", "steer.left", "steer left by a step", true},
      {"right", "steer.right", "steer right by a step", true},
      {"o", "body.swap_axes", "the robot has rolled onto its side", false},
      {"pgup", "ui.scroll_up", "scroll the servo table up", false},
      {"pgdn", "ui.scroll_down", "scroll the servo table down", false},
      {"m", "ui.mark", "type a mark for the recording and the log (enter drops it, esc cancels)",
       false},
      {"j", "ui.servo_next", "move the servo cursor down the table", false},
      {"k", "ui.servo_prev", "move the servo cursor up the table", false},
      {"i", "ui.servo_detail", "open or close the detail view of the servo under the cursor",
       false},
      {"I", "servo.inspect",
       "read one servo's control table (limits, modes, state) for the "
       "detail view",
       false},
      {"b", "servo.reboot", "reboot one servo (clears its hardware error; re-arm afterwards)",
       false},
      {"l", "servo.led", "switch one servo's LED on or off (find it on the robot)", false},
      {"t", "servo.torque", "switch one servo's torque on or off (only while nothing runs)", false},
      {"L", "ui.log", "open or close the full-screen log (scrollback of the whole run, filters)",
       false},
      {"S", "gait.save",
       "save the gait in effect as NAME-tuned.toml in its folder (press twice to overwrite)",
       false},
      {"q", "app.quit", "stop the robot and leave the console", false},
  };
}

/// The console's fixed inputs, owning what ConsoleInfo points to.
struct ViewRig {
  RobotModel robot;
  std::vector<GaitSpec> gaits;
  ConsoleInfo info;

  explicit ViewRig(std::size_t modules = 16)
      : robot(view_robot(modules)), gaits{sidewinding(), linear_progression(), rolling()} {
    info.robot = &robot;
    for (GaitSpec& g : gaits) {
      std::vector<std::string> paths;
      for (const ParamRef& p : gait_params(g)) paths.push_back(p.path);
      info.sources.push_back(gait_source(g, std::move(paths)));
    }
    info.bus = "DRY RUN: " + std::to_string(modules) + " simulated servos";
    info.dry_run = true;
    info.target_rate_hz = 100.0;
    info.keys = view_keys();
    info.footer =
        "? help  space STOP  a arm  s start  x stop  g gait  up/down param  +/- adjust  "
        "r reverse  left/right steer  m mark  q quit";
  }

  std::size_t param_count() const { return info.sources[0].param_paths.size(); }
};

/// A snapshot sized for `modules` modules and `params` parameters, as the loop sizes it.
inline LoopSnapshot sized_snapshot(std::size_t modules, std::size_t params) {
  LoopSnapshot s;
  s.param_value.assign(params, 0.0);
  s.param_target.assign(params, 0.0);
  s.desired_deg.assign(modules, 0.0);
  s.goal_deg.assign(modules, 0.0);
  s.feedback.assign(modules, ServoFeedback{});
  s.clamp_bits.assign(modules, 0);
  return s;
}

inline void add_event(LoopSnapshot& s, double t, EventKind kind, std::string_view text) {
  ControlEvent e;
  e.t_s = t;
  e.tick = static_cast<std::uint64_t>(t * 100.0);  // 100 Hz: only lines at 0 s are start-up's
  e.kind = kind;
  e.set_text(text);
  std::rotate(s.events.begin(), s.events.begin() + 1, s.events.end());
  s.events.back() = e;
  ++s.event_count;
}

/// One line for a LogBook, as the loop would emit it at `tick`.
inline ControlEvent log_event(double t, std::uint64_t tick, EventKind kind, std::string_view text) {
  ControlEvent e;
  e.t_s = t;
  e.tick = tick;
  e.kind = kind;
  e.set_text(text);
  return e;
}

/// The console's log of a snapshot's events (the UI keeps every event; a test's snapshot has
/// the newest ones).
inline LogBook log_of(const LoopSnapshot& s) {
  LogBook log;
  const auto valid =
      static_cast<std::size_t>(std::min<std::uint64_t>(s.event_count, LoopSnapshot::kEvents));
  for (std::size_t k = LoopSnapshot::kEvents - valid; k < LoopSnapshot::kEvents; ++k) {
    log.add(s.events[k]);
  }
  return log;
}

/// Sidewinding at gait time `t` on every module: desired = goal, actual lagging a little, all
/// servos read, the bus healthy, the loop on time. Disarmed until the test says otherwise.
inline LoopSnapshot sidewinding_snapshot(const ViewRig& rig, double t = 1.18) {
  const std::size_t modules = rig.robot.module_count();
  LoopSnapshot s = sized_snapshot(modules, rig.param_count());
  s.t_s = 12.34;
  s.tick = 1234;
  s.gait = 0;
  s.gait_time_s = t;
  s.gait_phase_deg = std::fmod(180.0 * t, 360.0);
  GaitSpec g = rig.gaits[0];
  const std::vector<ParamRef> params = gait_params(g);
  s.param_count = params.size();
  for (std::size_t i = 0; i < params.size(); ++i) {
    s.param_value[i] = *params[i].value;
    s.param_target[i] = *params[i].value;
  }
  for (std::size_t n = 0; n < modules; ++n) {
    const bool vertical = rig.robot.axis_of(n, Orientation::Upright) == Axis::Vertical;
    const double phase = vertical ? 0.0 : 45.0;
    const double arg =
        (45.0 * static_cast<double>(n) + 180.0 * t + phase) * std::numbers::pi / 180.0;
    const double lagged = arg - 180.0 * 0.02 * std::numbers::pi / 180.0;
    s.desired_deg[n] = 29.0 * std::sin(arg);
    s.goal_deg[n] = s.desired_deg[n];
    ServoFeedback& f = s.feedback[n];
    f.position_deg = 29.0 * std::sin(lagged);
    f.current_ma = 180.0 + 12.0 * static_cast<double>(n) + (vertical ? 150.0 : 0.0);
    f.temperature_c = 33.0 + 0.5 * static_cast<double>(n);
    f.voltage_v = 12.0 - 0.02 * static_cast<double>(n % 5);
    f.stale = false;
    f.ever_read = true;
    f.last_ok_s = s.t_s;
  }
  s.feedback_ok = true;
  s.measured_rate_hz = 100.0;
  s.jitter_p50_s = 0.00008;
  s.jitter_p99_s = 0.00021;
  s.jitter_max_s = 0.0009;
  s.bus.connected = true;
  s.bus.transactions = 2468;
  s.bus.replies = 19744;
  s.bus_replies_per_s = 1600.0;  // 16 servos at 100 Hz
  add_event(s, 0.0, EventKind::Info, "DRY RUN: 16 simulated servos: observing only until armed");
  add_event(s, 4.1, EventKind::Action, "armed: holding the present pose");
  add_event(s, 5.2, EventKind::Action, "start sidewinding (while held)");
  add_event(s, 9.8, EventKind::Action, "lateral.amplitude_deg 29 -> 35");
  return s;
}

/// Makes `s` a running snapshot: held start, some clamping, the amplitude ramping.
inline void make_running(LoopSnapshot& s) {
  s.state = MotionState::Running;
  s.torque_on = true;
  s.lease_required = true;
  s.lease_left_s = 0.24;
  s.clamp_count = 2;
  s.clamp_bits[4] = clamp_bits::kSpeed;
  s.clamp_bits[5] = clamp_bits::kAcceleration;
  s.goal_deg[4] -= 1.5;
  s.goal_deg[5] += 0.7;
  s.measured_rate_hz = 98.4;
  s.param_value[10] = 31.4;  // lateral.amplitude_deg
  s.param_target[10] = 35.0;
}

/// A history whose tracking errors wander between a fraction of a degree and about two.
inline ServoHistory filled_history(const LoopSnapshot& base, int samples = 64) {
  ServoHistory h(base.feedback.size());
  LoopSnapshot s = base;
  for (int k = 0; k < samples; ++k) {
    for (std::size_t n = 0; n < s.feedback.size(); ++n) {
      const double wobble = std::abs(std::sin(0.35 * k + 0.9 * static_cast<double>(n)));
      const double size = n == 14 ? 6.0 : 1.6;
      s.feedback[n].position_deg = s.goal_deg[n] - (0.1 + size * wobble);
    }
    h.add(s);
  }
  return h;
}

// ---- The dry run's world -----------------------------------------------------------------

inline constexpr double kRadius =
    0.025;  ///< the centreline's height of a module resting on the ground

/// The body for `angles` (backbone(), centred, tail to head along +x) laid on the ground (its
/// lowest point at the module radius), turned to `heading_deg` and moved to (x, y).
inline WorldSample world_at(const RobotModel& robot, std::span<const double> angles, double x,
                            double y, double heading_deg) {
  const std::vector<Point3> shape = backbone(robot, angles);
  WorldSample w;
  w.resize(robot.module_count());
  w.valid = true;
  w.x_m = x;
  w.y_m = y;
  w.heading_deg = heading_deg;
  double low = 1e9;
  for (const Point3& p : shape) low = std::min(low, p.z);
  const double a = heading_deg * std::numbers::pi / 180.0;
  for (std::size_t i = 0; i < shape.size(); ++i) {
    const Point3& p = shape[i];
    w.body[i] = Point3{x + std::cos(a) * p.x - std::sin(a) * p.y,
                       y + std::sin(a) * p.x + std::cos(a) * p.y, p.z - low + kRadius};
  }
  for (std::size_t n = 0; n < w.modules(); ++n) w.contact[n] = 1;
  return w;
}

inline WorldSample straight_at(const RobotModel& robot, double x, double y, double heading_deg) {
  const std::vector<double> zero(robot.module_count(), 0.0);
  return world_at(robot, zero, x, y, heading_deg);
}

// ---- Golden files --------------------------------------------------------------------------

inline std::string golden_path(const std::string& name) {
  return std::string(SNAKE_SOURCE_DIR) + "/tests/view/golden/" + name + ".txt";
}

inline bool updating_golden() {
  const char* v = std::getenv("SNAKE_UPDATE_GOLDEN");
  return v != nullptr && std::string(v) == "1";
}

/// Compares `text` with tests/view/golden/NAME.txt exactly (SNAKE_UPDATE_GOLDEN=1 rewrites it).
inline void check_golden(const std::string& name, const std::string& text) {
  const std::string path = golden_path(name);
  const std::string actual = text + "\n";
  if (updating_golden()) {
    std::ofstream(path, std::ios::binary) << actual;
    WARN("rewrote " << path);
    return;
  }
  std::ifstream in(path, std::ios::binary);
  INFO("golden file " << path << " (SNAKE_UPDATE_GOLDEN=1 rewrites it; check the result by eye)");
  REQUIRE(in.good());
  std::stringstream expected;
  expected << in.rdbuf();
  INFO("rendered:\n" << actual);
  CHECK(expected.str() == actual);
}

/// Every line of every row fits the canvas (cells counted as code points).
inline void check_fits(const TextCanvas& canvas) {
  std::stringstream lines(canvas.to_text());
  std::string line;
  int rows = 0;
  while (std::getline(lines, line)) {
    INFO("row " << rows << ": " << line);
    CHECK(text_width(line) <= canvas.width());
    ++rows;
  }
  CHECK(rows <= canvas.height());
}

}  // namespace snake::testing
