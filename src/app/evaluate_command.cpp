// --evaluate: each gait run headless on the dry run's locomotion model, a table of the results.
#include "evaluate_command.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "session.hpp"
#include "snake/control/control_loop.hpp"
#include "snake/control/loop_runner.hpp"

namespace snake::app {
namespace {

constexpr double kStartTimeoutS = 5.0;  // arming, homing and starting take ticks to seconds
constexpr double kSettleS = 0.5;        // at rest after homing this long before the start
constexpr double kMinDisplacementM = 0.01;
constexpr double kPi = 3.14159265358979323846;

std::string ended_text(MotionState state, std::string_view reason) {
  std::string text = motion_state_name(state);
  if (!reason.empty()) text += fmt::format(" ({})", reason);
  return text;
}

}  // namespace

GaitEvaluation evaluate_gait(const RobotModel& robot, const GaitSpec& gait,
                             const SimBusOptions& sim, const LoopConfig& loop_config,
                             double duration_s) {
  GaitEvaluation result;
  result.gait = gait.name;
  SimBusOptions options = sim;
  options.locomotion = true;
  SimBus bus(robot, options);
  ControlLoop loop(robot, {gait}, {}, bus, loop_config);
  LoopRunner runner(loop, LoopTime::Virtual, false);
  const ScanReport scan = loop.start(0.0);
  if (!scan.all_found()) {
    result.ended = fmt::format("{} of {} servos answered", scan.servos_found, scan.servos_expected);
    return result;
  }
  // Every gait starts from the straight pose, as an operator starts one after homing: the
  // simulated servos power on a few degrees from straight (seeded), and the table should say what
  // the gait does, not what that pose adds to it (a crooked start can even tip a planar wave).
  loop.set_script({{0.0, simple_command(ActionId::GaitSelect, gait.name)},
                   {0.0, simple_command(ActionId::MotionArm)},
                   {0.0, simple_command(ActionId::MotionHome)}});
  runner.set_start(0.0);
  loop.set_run_start(0.0);
  auto latched = [&loop] {
    return loop.state() == MotionState::Fault || loop.state() == MotionState::EStop;
  };
  double settled_s = 0.0;
  while (settled_s < kSettleS && runner.elapsed_s() < kStartTimeoutS && !latched()) {
    runner.step();
    const bool still = loop.state() == MotionState::Armed && !loop.last_snapshot().blending;
    settled_s = still ? settled_s + 1.0 / loop_config.rate_hz : 0.0;
  }
  loop.submit(CommandSource::Script, simple_command(ActionId::MotionStart));
  const double start_by = runner.elapsed_s() + kStartTimeoutS;
  while (loop.state() != MotionState::Running && runner.elapsed_s() < start_by && !latched()) {
    runner.step();
  }
  const WorldSample* world = bus.world();
  if (loop.state() != MotionState::Running || world == nullptr || !world->valid) {
    result.ended = ended_text(loop.state(), loop.reason());
    return result;
  }
  const double t0 = runner.elapsed_s();
  const double x0 = world->x_m, y0 = world->y_m, h0 = world->heading_deg;
  const double path0 = world->distance_m, energy0 = world->energy_j;
  const std::size_t modules = robot.module_count();
  std::vector<double> sum_sq(modules, 0.0);
  std::size_t steps = 0;
  double last_t = world->t_s;

  while (runner.elapsed_s() - t0 < duration_s - 0.5 / loop.rate_hz() &&
         loop.state() == MotionState::Running) {
    runner.step();
    if (world->t_s == last_t) continue;  // the model steps at its own rate: count each once
    last_t = world->t_s;
    ++steps;
    for (std::size_t n = 0; n < modules && n < world->joint_torque_nm.size(); ++n) {
      const double tau = std::abs(world->joint_torque_nm[n]);
      sum_sq[n] += tau * tau;
      if (tau > result.peak_torque_nm) {
        result.peak_torque_nm = tau;
        result.peak_torque_module = n;
      }
    }
  }
  result.duration_s = runner.elapsed_s() - t0;
  const double dx = world->x_m - x0, dy = world->y_m - y0;
  const double h = h0 * kPi / 180.0;
  result.along_m = dx * std::cos(h) + dy * std::sin(h);
  result.across_m = -dx * std::sin(h) + dy * std::cos(h);
  result.heading_change_deg = world->heading_deg - h0;
  const double displacement = std::hypot(dx, dy);
  result.mean_speed_m_s = result.duration_s > 0.0 ? displacement / result.duration_s : 0.0;
  result.path_m = world->distance_m - path0;
  const double mass = static_cast<double>(modules) * robot.module_mass_kg;
  result.cost_of_transport = displacement >= kMinDisplacementM
                                 ? (world->energy_j - energy0) / (mass * displacement)
                                 : std::numeric_limits<double>::quiet_NaN();
  for (std::size_t n = 0; n < modules; ++n) {
    const double rms = steps > 0 ? std::sqrt(sum_sq[n] / static_cast<double>(steps)) : 0.0;
    if (rms > result.rms_torque_nm) {
      result.rms_torque_nm = rms;
      result.rms_torque_module = n;
    }
  }
  const std::span<const ServoFeedback> feedback = bus.feedback();
  result.hottest_c = -std::numeric_limits<double>::infinity();
  for (std::size_t n = 0; n < feedback.size(); ++n) {
    if (feedback[n].temperature_c > result.hottest_c) {
      result.hottest_c = feedback[n].temperature_c;
      result.hottest_module = n;
    }
  }
  result.ended = ended_text(
      loop.state(), loop.state() == MotionState::Running ? std::string_view() : loop.reason());
  return result;
}

std::string evaluation_table(const std::vector<GaitEvaluation>& results, bool csv) {
  auto cot = [](double v) {
    return std::isfinite(v) ? fmt::format("{:.1f}", v) : std::string("-");
  };
  std::string out;
  if (csv) {
    out +=
        "gait,duration_s,along_m,across_m,heading_change_deg,mean_speed_m_s,path_m,"
        "cost_of_transport_j_per_kg_m,peak_torque_nm,peak_torque_module,rms_torque_nm,"
        "rms_torque_module,hottest_c,hottest_module,ended\n";
    for (const GaitEvaluation& r : results) {
      out += fmt::format(
          "{},{:.3f},{:.4f},{:.4f},{:.2f},{:.4f},{:.4f},{},{:.3f},{},{:.3f},{},{:.1f},"
          "{},{}\n",
          r.gait, r.duration_s, r.along_m, r.across_m, r.heading_change_deg, r.mean_speed_m_s,
          r.path_m,
          std::isfinite(r.cost_of_transport) ? fmt::format("{:.3f}", r.cost_of_transport)
                                             : std::string(),
          r.peak_torque_nm, r.peak_torque_module, r.rms_torque_nm, r.rms_torque_module, r.hottest_c,
          r.hottest_module, r.ended);
    }
    return out;
  }
  std::size_t name_w = 4;
  for (const GaitEvaluation& r : results) name_w = std::max(name_w, r.gait.size());
  out += fmt::format("{:<{}}  {:>8}  {:>8}  {:>8}  {:>10}  {:>10}  {:>12}  {:>12}  {:>12}  {}\n",
                     "gait", name_w, "along m", "across m", "turn deg", "speed cm/s", "CoT J/kg/m",
                     "peak N m", "rms N m", "hottest C", "ended");
  for (const GaitEvaluation& r : results) {
    const std::string peak = fmt::format("{:.2f} (m{})", r.peak_torque_nm, r.peak_torque_module);
    const std::string rms = fmt::format("{:.2f} (m{})", r.rms_torque_nm, r.rms_torque_module);
    const std::string hot = fmt::format("{:.1f} (m{})", r.hottest_c, r.hottest_module);
    out += fmt::format(
        "{:<{}}  {:>+8.3f}  {:>+8.3f}  {:>+8.1f}  {:>10.1f}  {:>10}  {:>12}  {:>12}  "
        "{:>12}  {}\n",
        r.gait, name_w, r.along_m, r.across_m, r.heading_change_deg, r.mean_speed_m_s * 100.0,
        cot(r.cost_of_transport), peak, rms, hot, r.ended);
  }
  return out;
}

int run_evaluate(const Options& o, const RobotModel& robot, const std::vector<GaitSpec>& gaits,
                 const SimBusOptions& sim) {
  LoopConfig loop;
  loop.rate_hz = o.rate_hz;
  loop.stale_timeout_s = o.stale_timeout_ms / 1e3;
  const double duration = o.duration_s.value_or(10.0);
  std::vector<GaitEvaluation> results;
  bool all_ran = true;
  for (const GaitSpec& gait : gaits) {
    results.push_back(evaluate_gait(robot, gait, sim, loop, duration));
    if (results.back().ended != "running") all_ran = false;
  }
  fmt::print("{}", evaluation_table(results, o.csv));
  if (!o.csv) {
    fmt::print(
        "(along/across: displacement of the centre of mass in the frame of the body's axis at the "
        "start, + toward the head / the robot's left; CoT: mechanical energy per kg and metre; "
        "(mN): module N, 0 = head; {:g} s each, seed {})\n",
        duration, o.seed);
  }
  return all_ran ? 0 : 3;
}

}  // namespace snake::app
