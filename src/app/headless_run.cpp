#include "headless_run.hpp"

#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "session.hpp"
#include "snake/control/recorder.hpp"

namespace snake::app {
namespace {

/// Prints events the loop emitted since `seen`, so a headless run tells what happened.
void print_new_events(const LoopSnapshot& s, std::uint64_t& seen) {
  const std::uint64_t total = s.event_count;
  const std::uint64_t available = std::min<std::uint64_t>(total - seen, LoopSnapshot::kEvents);
  for (std::uint64_t i = 0; i < available; ++i) {
    const ControlEvent& e = s.events[LoopSnapshot::kEvents - available + i];
    fmt::print(stderr, "{:8.3f} {}: {}\n", e.t_s, event_kind_name(e.kind), e.text_view());
  }
  seen = total;
}

}  // namespace

int run_headless(const RobotModel& robot, std::vector<GaitSpec> gaits, ServoBus& bus,
                 const HeadlessRunConfig& config, const std::atomic<bool>& keep_going) {
  ControlLoop loop(robot, std::move(gaits), bus, config.loop);

  const std::unique_ptr<Recorder> recorder =
      attach_recorder(loop, robot.module_count(), config.record);
  if (!recorder) return 1;

  std::uint64_t events_seen = 0;
  for (const std::string& w : config.warnings) loop.note(EventKind::Warning, w);
  const ScanReport scan = loop.start(0.0);
  print_new_events(loop.last_snapshot(), events_seen);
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

  const double period_s = 1.0 / config.loop.rate_hz;
  using Clock = std::chrono::steady_clock;
  const auto epoch = Clock::now();
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s));
  // Simulated servos follow the ticks' own clock, so a dry run gives the same result whether it
  // keeps real time or not; real servos are stamped with real elapsed time.
  std::uint64_t k = 0;
  auto step = [&] {
    if (!config.fast) std::this_thread::sleep_until(epoch + period * static_cast<long>(k));
    const double ideal = static_cast<double>(k) * period_s;
    const double now =
        bus.simulated() ? ideal : std::chrono::duration<double>(Clock::now() - epoch).count();
    loop.tick(now, period_s, bus.simulated() ? 0.0 : std::max(0.0, now - ideal));
    ++k;
    print_new_events(loop.last_snapshot(), events_seen);
  };

  const auto main_ticks = static_cast<std::uint64_t>(std::llround(end_s * config.loop.rate_hz));
  bool interrupted = false;
  while (k < main_ticks && !loop.quit_requested()) {
    if (!keep_going.load(std::memory_order_acquire)) {
      interrupted = true;
      break;
    }
    step();
  }
  if (interrupted) {
    // A signal: stop at once as the stop policy says, and record that last frame.
    loop.request_estop();
    step();
  } else {
    // The end of the run: ramp the gait to rest, then disarm.
    loop.submit(simple_command(ActionId::MotionStop));
    for (int i = 0; i < 5 * static_cast<int>(config.loop.rate_hz) &&
                    (loop.state() == MotionState::Running || loop.state() == MotionState::Stopping);
         ++i) {
      step();
    }
    if (loop.state() != MotionState::Fault && loop.state() != MotionState::EStop) {
      loop.submit(simple_command(ActionId::MotionDisarm));
      step();
    }
  }
  const MotionState final_state = loop.state();
  // The reason matters when the run ended latched; otherwise it is only the last stop's.
  const bool latched = final_state == MotionState::Fault || final_state == MotionState::EStop;
  const std::string reason(latched ? loop.reason() : std::string_view());
  bus.close();
  const std::uint64_t written = recorder->close();
  const std::uint64_t lost = recorder->dropped();

  fmt::print(stderr, "{} ticks at {:g} Hz on {}; ended {}{}{}{}{}\n", loop.ticks(),
             config.loop.rate_hz, bus.describe(), motion_state_name(final_state),
             reason.empty() ? "" : fmt::format(" ({})", reason),
             interrupted ? " after a signal" : "",
             config.record ? fmt::format("; {} ticks recorded to {}", written, *config.record) : "",
             lost ? fmt::format("; {} TICKS LOST", lost) : "");
  if (lost != 0) return 1;
  if (final_state == MotionState::Fault || final_state == MotionState::EStop) {
    return interrupted ? 0 : kEndedInFault;
  }
  return 0;
}

}  // namespace snake::app
