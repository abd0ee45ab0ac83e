// The run without a terminal UI: ticks on a control thread, events printed from this one.
#include "headless_run.hpp"

#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <thread>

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
};

ControlThreadResult drive(ControlLoop& loop, LoopRunner& runner, double end_s,
                          const std::atomic<bool>& keep_going) {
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
  // The end of the run: ramp the gait to rest, then disarm.
  loop.submit(CommandSource::Script, simple_command(ActionId::MotionStop));
  const auto limit = static_cast<int>(5.0 * loop.rate_hz());
  for (int i = 0;
       i < limit && (loop.state() == MotionState::Running || loop.state() == MotionState::Stopping);
       ++i) {
    runner.step();
  }
  if (loop.state() != MotionState::Fault && loop.state() != MotionState::EStop) {
    loop.submit(CommandSource::Script, simple_command(ActionId::MotionDisarm));
    runner.step();
  }
  return result;
}

}  // namespace

int run_headless(const RobotModel& robot, std::vector<GaitSpec> gaits, ServoBus& bus,
                 const HeadlessRunConfig& config, const std::atomic<bool>& keep_going) {
  ControlLoop loop(robot, std::move(gaits), bus, config.loop);
  loop.enable_event_queue();

  const std::unique_ptr<Recorder> recorder =
      attach_recorder(loop, robot.module_count(), config.record, config.metadata);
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
    result = drive(loop, runner, end_s, keep_going);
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

  fmt::print(stderr, "{} ticks at {:g} Hz on {}; ended {}{}{}{}{}{}\n", loop.ticks(),
             config.loop.rate_hz, bus.describe(), motion_state_name(final_state),
             reason.empty() ? "" : fmt::format(" ({})", reason),
             result.interrupted ? " after a signal" : "",
             overruns ? fmt::format("; {} late ticks (overruns)", overruns) : "",
             config.record ? fmt::format("; {} ticks recorded to {}", written, *config.record) : "",
             lost ? fmt::format("; {} TICKS LOST", lost) : "");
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
