// The run without a terminal UI: ticks on a control thread, events printed from this one.
#include "headless_run.hpp"

#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "session.hpp"
#include "snake/control/loop_runner.hpp"
#include "snake/control/recorder.hpp"
#include "snake/core/process_clock.hpp"

namespace snake::app {
namespace {

void print_event(const ControlEvent& e) {
  fmt::print(stderr, "{:8.3f} {}: {}\n", e.t_s, event_kind_name(e.kind), e.text_view());
}

/// Prints what the control thread has emitted; printing (a terminal or a pipe that may block)
/// never runs on the control thread.
void print_events(ControlLoop& loop) {
  while (const std::optional<ControlEvent> e = loop.pop_event()) print_event(*e);
}

/// Everything the control thread does, from the first tick to the last.
struct ControlThreadResult {
  bool interrupted = false;
  /// Left armed with torque on at the end (--end hold): what turning the Bus Watchdog off gave.
  std::optional<BusResult> holding;
  std::vector<std::size_t> without_torque;  ///< modules left holding whose torque is off
};

/// The end of a run that was not interrupted: ramp the gait to rest, then hold or disarm.
/// Runs on the control thread, the only one that talks to the bus.
void end_run(ControlLoop& loop, LoopRunner& runner, ServoBus& bus, RunEnd end,
             ControlThreadResult& result) {
  loop.submit(CommandSource::Script, simple_command(ActionId::MotionStop));
  const auto limit = static_cast<int>(5.0 * loop.rate_hz());
  for (int i = 0;
       i < limit && (loop.state() == MotionState::Running || loop.state() == MotionState::Stopping);
       ++i) {
    runner.step();
  }
  // A latched stop stays as the stop policy left it (hold or limp), and a robot the script
  // disarmed stays disarmed. A ramp that has not settled within 5 s (still Stopping) ends as
  // asked all the same: torque on where the goals are, or off.
  const MotionState state = loop.state();
  if (state == MotionState::Fault || state == MotionState::EStop ||
      state == MotionState::Disarmed) {
    return;
  }
  if (end == RunEnd::Disarm) {
    loop.submit(CommandSource::Script, simple_command(ActionId::MotionDisarm));
    runner.step();
    return;
  }
  // Holding: the servos keep their last goal with torque on after we stop sending. The Bus
  // Watchdog, set while armed, would stop them once the bus goes quiet; off, they hold until
  // someone disarms them (or power goes).
  result.holding = bus.set_bus_watchdog(0.0);
  for (std::size_t m = 0; m < bus.feedback().size(); ++m) {
    if (!bus.feedback()[m].torque_enabled) result.without_torque.push_back(m);
  }
}

ControlThreadResult drive(ControlLoop& loop, LoopRunner& runner, ServoBus& bus, double end_s,
                          RunEnd end, const std::atomic<bool>& keep_going) {
  ControlThreadResult result;
  // The run's length is time on its clock, not a count of ticks: a run asked for more than the
  // bus can carry still lasts as long as asked, its late ticks counted as overruns.
  const double period_s = 1.0 / loop.rate_hz();
  while (runner.next_tick_s() + 0.5 * period_s < end_s && !loop.quit_requested()) {
    if (!keep_going.load(std::memory_order_acquire)) {
      result.interrupted = true;
      break;
    }
    runner.step();
  }
  if (result.interrupted) {
    // A signal: stop at once as the stop policy says, and record that last frame.
    loop.request_estop();
    runner.step();
    return result;
  }
  end_run(loop, runner, bus, end, result);
  return result;
}

/// What the summary line says about a robot left holding.
std::string holding_text(const ControlThreadResult& result, const RobotModel& robot) {
  if (!result.holding) return "";
  std::string text =
      "; left holding: torque on, the last pose, until disarmed (motion.disarm in the console; "
      "the next run's start-up keeps it holding; --end disarm ends runs limp)";
  if (!result.holding->ok()) {
    text += "; the Bus Watchdog could not be turned off (" + result.holding->message +
            "): the servos stop where they are when it trips";
  }
  if (!result.without_torque.empty()) {
    text += "; TORQUE OFF at servo id";
    for (std::size_t m : result.without_torque) {
      text.append(1, ' ').append(std::to_string(robot.modules[m].servo_id));
    }
  }
  return text;
}

}  // namespace

int run_headless(const RobotModel& robot, std::vector<GaitSpec> gaits, ServoBus& bus,
                 const HeadlessRunConfig& config, const std::atomic<bool>& keep_going) {
  ControlLoop loop(robot, std::move(gaits), config.sequences, bus, config.loop, false,
                   config.more_sources.build());
  loop.enable_event_queue();

  const std::unique_ptr<Recorder> recorder = attach_recorder(
      loop, robot.module_count(), config.record, config.metadata, bus.world() != nullptr);
  if (!recorder) return 1;

  // Simulated servos follow the ticks' own (virtual) clock, so a dry run gives the same result
  // whether it keeps real time or not; real servos run on the process clock.
  const LoopTime time = bus.simulated() ? LoopTime::Virtual : LoopTime::Real;
  LoopRunner runner(loop, time, !config.fast);
  const double start_s = time == LoopTime::Real ? process_seconds() : 0.0;

  for (const std::string& w : config.warnings) loop.note(EventKind::Warning, w, start_s);
  const ScanReport scan = loop.start(start_s);
  print_events(loop);
  if (!scan.all_found()) {
    fmt::print(stderr, "snake-console: error: {} of {} servos answered on {}; not moving\n",
               scan.servos_found, scan.servos_expected, bus.describe());
    recorder->close();
    return 1;
  }

  // Without a script, a headless run plays its gait: arm and start at once.
  std::vector<TimedCommand> script = config.script;
  if (script.empty()) {
    script.push_back({0.0, simple_command(ActionId::MotionArm)});
    script.push_back({0.0, simple_command(ActionId::MotionStart)});
  }
  loop.set_script(opening_commands(config.gait, config.orientation, script));
  const double end_s = config.duration_s.value_or(loop.script_end_s());
  // The run's time starts with its first tick, after the scan.
  const double first_tick_s = time == LoopTime::Real ? process_seconds() : 0.0;
  runner.set_start(first_tick_s);
  loop.set_run_start(first_tick_s);

  std::atomic<bool> finished{false};
  ControlThreadResult result;
  std::thread control([&] {
    result = drive(loop, runner, bus, end_s, config.end, keep_going);
    finished.store(true, std::memory_order_release);
  });
  while (!finished.load(std::memory_order_acquire)) {
    print_events(loop);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  control.join();
  print_events(loop);
  if (loop.events_not_queued() != 0) {
    fmt::print(stderr, "snake-console: {} log lines were not printed (the recording has them)\n",
               loop.events_not_queued());
  }

  const MotionState final_state = loop.state();
  // The reason matters when the run ended latched; otherwise it is only the last stop's.
  const bool latched = final_state == MotionState::Fault || final_state == MotionState::EStop;
  const std::string reason(latched ? loop.reason() : std::string_view());
  bus.close();
  const std::uint64_t written = recorder->close();
  const std::uint64_t lost = recorder->dropped();
  const std::uint64_t overruns = loop.overruns();

  fmt::print(stderr, "{} ticks at {:g} Hz on {}; ended {}{}{}{}{}{}{}\n", loop.ticks(),
             config.loop.rate_hz, bus.describe(), motion_state_name(final_state),
             reason.empty() ? "" : fmt::format(" ({})", reason),
             result.interrupted ? " after a signal" : "",
             overruns ? fmt::format("; {} late ticks (overruns)", overruns) : "",
             config.record ? fmt::format("; {} ticks recorded to {}", written, *config.record) : "",
             lost ? fmt::format("; {} TICKS LOST", lost) : "", holding_text(result, robot));
  if (recorder->flight_dumps() != 0) {
    // Where the last seconds before the fault went: the file an operator sends with a report.
    fmt::print(stderr, "snake-console: {} flight record{} of faults; the last: {}\n",
               recorder->flight_dumps(), recorder->flight_dumps() == 1 ? "" : "s",
               recorder->last_flight_path());
  }
  if (recorder->failed()) {
    fmt::print(stderr, "snake-console: error: the recording failed: {}\n", recorder->error());
    return 1;
  }
  if (lost != 0) return 1;
  // A latched stop is the run's news (exit 3), except the stop a signal asked for: a signal is
  // how an operator ends a run, and that ending is a success.
  if (latched) return result.interrupted ? 0 : kEndedInFault;
  return 0;
}

}  // namespace snake::app
