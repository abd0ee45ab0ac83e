#pragma once

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "snake/bus/servo_bus.hpp"
#include "snake/control/actions.hpp"
#include "snake/control/command_queues.hpp"
#include "snake/control/control_core.hpp"
#include "snake/control/loop_config.hpp"
#include "snake/control/loop_snapshot.hpp"
#include "snake/control/telemetry.hpp"
#include "snake/control/tick_record.hpp"
#include "snake/core/latest_value.hpp"
#include "snake/core/spsc_queue.hpp"
#include "snake/gait/gait_spec.hpp"
#include "snake/gait/sequence_spec.hpp"
#include "snake/model/robot_model.hpp"

namespace snake {

class Recorder;

/// A command due at a time of the run (a script step).
struct TimedCommand {
  double at_s = 0.0;
  Command command;
};

/// The control loop: each tick reads the bus, runs the pure update (ControlCore), then carries
/// out what it asked of the bus (torque, Bus Watchdog, a reboot step, the goals) and publishes a
/// snapshot and a recording row. Slow bus work (reboots, reconnects) advances a bounded step per
/// tick: a tick never waits for it. tick() takes the time and the measured period as arguments,
/// which tests drive directly; LoopRunner calls it at a fixed rate.
///
/// Threads: submit(), request_estop(), request_quit(), snapshots(), heartbeat_s() and
/// pop_event() may be called from other threads (each producer of commands from one thread per
/// CommandSource, pop_event() from one consumer); everything else belongs to the control thread.
/// A tick allocates nothing, takes no lock and does no file I/O.
class ControlLoop {
 public:
  /// Throws std::invalid_argument when `config` has a problem (loop_config_problem()).
  ControlLoop(const RobotModel& robot, std::vector<GaitSpec> gaits, ServoBus& bus,
              LoopConfig config = {});
  /// The motion sources: the gaits, then the sequences, then (with `teach_slot`) the teach-in
  /// slot "teach-in", a sequence that load_teach_sequence() replaces while the console runs,
  /// then `more`: sources built elsewhere (a recording replayed on the robot), each with its own
  /// name and kind, kept as they are for the loop's life.
  ControlLoop(const RobotModel& robot, std::vector<GaitSpec> gaits,
              std::vector<SequenceSpec> sequences, ServoBus& bus, LoopConfig config = {},
              bool teach_slot = false, std::vector<std::unique_ptr<MotionSource>> more = {});
  ~ControlLoop();

  /// Operator commands. False (and counted in the snapshot) when that producer's queue is full.
  bool submit(const Command& command) { return submit(CommandSource::Keyboard, command); }
  bool submit(CommandSource source, const Command& command) {
    return commands_.push(source, command);
  }
  /// The stop: an atomic flag checked first thing every tick, never queued, never lost; it wakes
  /// a sleeping control thread so the stop frame leaves at once, not at the next deadline.
  void request_estop();
  /// Ends run() after stopping per the robot's stop policy.
  void request_quit() {
    quit_requested_.store(true, std::memory_order_release);
    wake();
  }
  bool quit_requested() const { return quit_requested_.load(std::memory_order_acquire); }

  /// Commands to play at their times, measured from the first tick (a script).
  void set_script(std::vector<TimedCommand> steps);
  bool script_done() const { return next_step_ >= script_.size(); }
  double script_end_s() const { return script_.empty() ? 0.0 : script_.back().at_s; }

  /// Records every tick and event. Set before the first tick.
  void set_recorder(Recorder* recorder) { recorder_ = recorder; }
  /// Also queue every event for one consumer thread (the headless printer): pop_event().
  void enable_event_queue() { event_queue_enabled_ = true; }
  std::optional<ControlEvent> pop_event() { return event_queue_.pop(); }
  std::uint64_t events_not_queued() const {
    return events_not_queued_.load(std::memory_order_relaxed);
  }

  /// Opens the bus and reads it once: the start-up self-test. Observe-only afterwards: nothing
  /// moves until the operator arms and starts a gait. Servos found holding with torque on keep
  /// it (ControlCore::adopt_holding): every one holding starts the loop Armed on their own goals,
  /// some of them leave it Disarmed with their torque shown as it is.
  ScanReport start(double now_s);
  /// Run time (event and recording times, script times) counts from `now_s`: the first tick,
  /// after a start-up scan that may take a while.
  void set_run_start(double now_s);

  /// Adds a line to the log and the recording (start-up findings from outside the loop, such as
  /// the USB adapter's latency). Control thread only, or before run().
  void note(EventKind kind, std::string_view text, double now_s = 0.0);

  /// One control tick at time `now_s` (seconds on the process clock, or a virtual one) with
  /// measured period `period_s`. `late_s` is how late the tick started (for the record).
  void tick(double now_s, double period_s, double late_s = 0.0);

  /// Runs ticks at config.rate_hz in real time until quit is requested (then stops per the stop
  /// policy) or `keep_going` turns false (signals). Returns the number of ticks run.
  std::uint64_t run(const std::atomic<bool>& keep_going);

  /// Sleeps until `deadline_s` on the process clock, or less when a stop or quit is requested.
  void wait_until(double deadline_s);
  bool stop_pending() const { return estop_requested_.load(std::memory_order_acquire); }
  /// The runner's bookkeeping: a missed deadline, and the process time of the last tick's end.
  void count_overrun() { ++overruns_; }
  std::uint64_t overruns() const { return overruns_; }
  void set_heartbeat(double process_s) { heartbeat_s_.store(process_s, std::memory_order_release); }
  /// Process time of the end of the newest tick (any thread): the UI shows a stalled loop when
  /// it is old.
  double heartbeat_s() const { return heartbeat_s_.load(std::memory_order_acquire); }
  /// Latches the stop now (the quit path), before the tick that sends it.
  void latch_estop(double now_s, const char* why) { core_.latch_estop(now_s, why); }

  /// The state as of the newest published tick: any thread (the gamepad's poll thread reads it
  /// to know whether the motion it holds still runs).
  MotionState published_state() const { return published_state_.load(std::memory_order_acquire); }

  /// The newest snapshot, for the UI thread.
  LatestValue<LoopSnapshot>& snapshots() { return snapshots_; }

  // Control-thread views, for tests and the headless run.
  MotionState state() const { return core_.state(); }
  std::uint64_t ticks() const { return tick_; }
  std::span<const double> goal_deg() const { return core_.goal_deg(); }
  const LoopSnapshot& last_snapshot() const { return telemetry_.snapshot(); }
  std::string_view reason() const { return core_.reason(); }
  const ControlCore& core() const { return core_; }
  double rate_hz() const { return config_.rate_hz; }

  /// Immutable after construction: any thread. Source i is gait i for i < gaits().size(), then
  /// sequence i - gaits().size(), then the teach-in slot, then the constructor's `more`.
  const std::vector<GaitSpec>& gaits() const { return file_gaits_; }
  const std::vector<SequenceSpec>& sequences() const { return file_sequences_; }
  std::size_t source_count() const { return param_paths_.size(); }
  /// The teach-in slot's index, source_count() when there is none.
  std::size_t teach_slot() const { return teach_slot_; }
  std::string_view source_name(std::size_t i) const;
  std::string_view source_kind(std::size_t i) const;  ///< "gait", "sequence", "replay"
  std::string_view source_description(std::size_t i) const;
  std::string_view source_path(std::size_t i) const;  ///< the file, "" for the teach-in slot
  const std::vector<std::string>& param_paths(std::size_t source) const {
    return param_paths_[source];
  }
  std::size_t gait_index(std::string_view name) const;  ///< source_count() when unknown

  /// Any thread but the control thread (the console's): plays `spec` in the teach-in slot from
  /// the next tick at which that slot is not moving (a running teach-in finishes or is stopped
  /// first). Built here, so the tick only swaps a pointer. "" when handed over, else why not
  /// (no slot, keyframes for another robot, not finite).
  std::string load_teach_sequence(SequenceSpec spec);

 private:
  void carry_out(const BusRequests& requests, double now_s);
  void carry_out(const ServoRequest& request, double now_s);
  void publish(double now_s, double late_s);
  void drain_events();
  void wake();
  /// start(): hands the servos found holding to the core; true when it armed.
  bool adopt_holding(double now_s);
  /// After a refused torque on: off again every servo that had no torque before the request.
  void let_go_after_failed_arming();

  const RobotModel& robot_;
  std::vector<GaitSpec> file_gaits_;
  std::vector<SequenceSpec> file_sequences_;
  std::size_t more_params_ = 0;  ///< the most parameters of a source of the constructor's `more`
  std::vector<std::vector<std::string>> param_paths_;
  std::size_t teach_slot_ = 0;
  /// Hand-over of a teach-in source: the console's thread puts one in, the tick swaps it into
  /// the slot and puts the one it replaced into `retired_teach_`, deleted by the next caller of
  /// load_teach_sequence() or the destructor (never in the tick).
  std::atomic<MotionSource*> pending_teach_{nullptr};
  std::atomic<MotionSource*> retired_teach_{nullptr};
  void take_teach_sequence(double now_s);
  ServoBus& bus_;
  LoopConfig config_;
  ControlCore core_;
  Telemetry telemetry_;
  Recorder* recorder_ = nullptr;

  CommandQueues commands_;
  static constexpr std::size_t kCommandsPerTick = 32;  // each logs a line or two
  std::array<Command, kCommandsPerTick> tick_commands_{};
  std::atomic<bool> estop_requested_{false};
  std::atomic<bool> quit_requested_{false};
  std::mutex wake_mutex_;  // only for the sleep between ticks, never held in a tick
  std::condition_variable wake_;
  std::vector<TimedCommand> script_;
  std::size_t next_step_ = 0;

  ScanReport scan_;
  const ScanReport* scan_in_force_ = &scan_;
  std::optional<std::size_t> reboot_module_;
  bool inspecting_ = false;  ///< a servo.inspect read is under way on the bus
  ServoDetails inspect_details_;
  std::uint64_t tick_ = 0;
  double start_s_ = 0.0;
  bool started_ = false;
  /// The status of the read of the last cycle (the feedback the next tick decides on).
  BusStatus last_read_ = BusStatus::Ok;
  /// BusHealth::layout_changes when the feedback plan was last logged.
  std::uint64_t layout_changes_ = 0;
  std::uint64_t overruns_ = 0;
  std::atomic<double> heartbeat_s_{0.0};
  std::atomic<MotionState> published_state_{MotionState::Disarmed};

  LatestValue<LoopSnapshot> snapshots_;
  TickRecord record_;
  bool event_queue_enabled_ = false;
  SpscQueue<ControlEvent, 1024> event_queue_;
  std::atomic<std::uint64_t> events_not_queued_{0};
};

}  // namespace snake
