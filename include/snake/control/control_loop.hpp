#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "snake/bus/servo_bus.hpp"
#include "snake/control/actions.hpp"
#include "snake/control/limiter.hpp"
#include "snake/control/tick_record.hpp"
#include "snake/core/latest_value.hpp"
#include "snake/core/spsc_queue.hpp"
#include "snake/gait/gait_clock.hpp"
#include "snake/gait/gait_params.hpp"
#include "snake/gait/gait_sampler.hpp"
#include "snake/gait/wave_phase.hpp"
#include "snake/model/robot_model.hpp"

namespace snake {

class Recorder;

/// The supervisor's limits. Defaults follow shared/reference/safety.md.
struct LoopConfig {
  double rate_hz = 100.0;
  /// A servo whose last good reading is older than this, while torque is on, is a fault.
  double stale_timeout_s = 0.1;
  /// No successful goal write for this long, while torque is on, is a fault.
  double write_timeout_s = 0.1;
  /// Motion started by a held binding continues only while held input keeps arriving.
  double input_lease_s = 0.3;
  /// How long motion.stop (and a lapsed lease, a thermal stop) takes to bring the gait to rest.
  double stop_ramp_s = 0.2;
  /// Blend time when a gait file does not say (starting, switching, homing, swapping axes).
  double default_transition_s = 1.0;
  /// Live parameter edits move toward their new value at this share of the range per second.
  double param_slew_ranges_per_s = 0.5;
  /// Speed multiplier steps and bounds for gait.faster / gait.slower.
  double speed_step = 1.25;
  double min_speed = 0.1;
  double max_speed = 3.0;
  /// Time constant of the current filter the current protection looks at (current is peaky).
  double current_filter_s = 0.5;
};

/// A command due at a time of the run (a script step).
struct TimedCommand {
  double at_s = 0.0;
  Command command;
};

/// What the UI sees of the loop: the newest complete tick. Sized once; copying allocates nothing.
struct LoopSnapshot {
  static constexpr std::size_t kEvents = 24;

  double t_s = 0.0;
  std::uint64_t tick = 0;
  MotionState state = MotionState::Disarmed;
  std::array<char, ControlEvent::kTextCapacity> reason{};  ///< why Fault/EStop/the last stop
  std::size_t gait = 0;
  double gait_time_s = 0.0;
  double gait_phase_deg = 0.0;  ///< vertical wave phase at the head, 0..360
  double speed = 1.0;
  int direction = 1;
  bool on_side = false;
  bool blending = false;

  std::vector<double> param_value;   ///< the selected gait's parameters in effect
  std::vector<double> param_target;  ///< where each is ramping to
  std::size_t param_count = 0;

  std::vector<double> desired_deg, goal_deg;
  std::vector<ServoFeedback> feedback;
  std::vector<std::uint8_t> clamp_bits;

  // Safety lamps.
  bool lease_required = false;
  double lease_left_s = 0.0;
  bool feedback_ok = true;
  bool torque_on = false;
  std::size_t clamp_count = 0;
  double derate = 1.0;  ///< amplitude factor from thermal / current protection (1 = none)
  bool thermal_warning = false;
  bool current_warning = false;

  // Timing and bus.
  double measured_rate_hz = 0.0;
  double jitter_p50_s = 0.0, jitter_p99_s = 0.0, jitter_max_s = 0.0;
  std::uint64_t overruns = 0;
  BusHealth bus;
  double bus_replies_per_s = 0.0;  ///< over the last second
  double bus_errors_per_s = 0.0;   ///< timeouts, CRC errors and faults over the last second

  /// The newest events, oldest first; event_count counts all since start.
  std::array<ControlEvent, kEvents> events{};
  std::uint64_t event_count = 0;
};

/// The control loop and its safety supervisor. Each tick: read feedback -> supervise (watchdogs,
/// thermal and current protection, operator commands) -> sample the gait (blended, ramped,
/// derated) -> limit -> write goals -> snapshot and record. tick() is a plain function of the
/// loop's state, the time and the period, which tests drive directly; run() calls it at a fixed
/// rate on its own thread.
///
/// Threads: submit(), request_estop(), request_quit() and snapshots() may be called from any one
/// other thread (the UI); everything else belongs to the control thread. A tick allocates
/// nothing, takes no lock and does no file I/O (the recorder writes on its own thread); the only
/// blocking calls are the bus transactions, and a servo reboot (an explicit, rare operation).
class ControlLoop {
 public:
  ControlLoop(const RobotModel& robot, std::vector<GaitSpec> gaits, ServoBus& bus,
              LoopConfig config = {});
  ~ControlLoop();

  /// Operator commands, from the UI thread. False when the queue is full (it holds 256).
  bool submit(const Command& command);
  /// The stop: an atomic flag checked first thing every tick, never queued, never lost.
  void request_estop() { estop_requested_.store(true, std::memory_order_release); }
  /// Ends run() after stopping per the robot's stop policy.
  void request_quit() { quit_requested_.store(true, std::memory_order_release); }
  bool quit_requested() const { return quit_requested_.load(std::memory_order_acquire); }

  /// Commands to play at their times, measured from the first tick (a script).
  void set_script(std::vector<TimedCommand> steps);
  bool script_done() const { return next_step_ >= script_.size(); }
  double script_end_s() const { return script_.empty() ? 0.0 : script_.back().at_s; }

  /// Records every tick and event; a fault also dumps the flight recorder. Set before run().
  void set_recorder(Recorder* recorder) { recorder_ = recorder; }

  /// Opens the bus and reads it once: the start-up self-test. Observe-only afterwards.
  ScanReport start(double now_s);

  /// Adds a line to the log and the recording (start-up findings from outside the loop, such as
  /// the USB adapter's latency). Control thread only, or before run().
  void note(EventKind kind, std::string_view text, double now_s = 0.0);

  /// One control tick at time `now_s` (seconds, monotonic) with period `period_s`. `late_s` is
  /// how late the tick started (for the record).
  void tick(double now_s, double period_s, double late_s = 0.0);

  /// Runs ticks at config.rate_hz until quit is requested (then stops per the stop policy).
  /// `keep_going` is checked every tick too (signals). Returns the number of ticks run.
  std::uint64_t run(const std::atomic<bool>& keep_going);

  /// The newest snapshot, for the UI thread.
  LatestValue<LoopSnapshot>& snapshots() { return snapshots_; }

  // Control-thread views, for tests and the headless run.
  MotionState state() const { return state_; }
  std::uint64_t ticks() const { return tick_; }
  std::span<const double> goal_deg() const { return limiter_.goal_deg(); }
  const LoopSnapshot& last_snapshot() const { return snapshot_; }
  std::string_view reason() const;

  /// Immutable after construction: any thread.
  const std::vector<GaitSpec>& gaits() const { return file_gaits_; }
  const std::vector<std::string>& param_paths(std::size_t gait) const {
    return runtime_[gait].paths;
  }
  std::size_t gait_index(std::string_view name) const;  ///< gaits().size() when unknown

 private:
  struct GaitRuntime {
    GaitSpec working;  ///< values in effect (ramped toward targets)
    std::vector<ParamRef> params;
    std::vector<std::string> paths;
    std::vector<double> targets;
    WavePhase phase;  ///< the integrated wave phases of `working`
  };

  void handle(const Command& command, double now_s);
  void supervise(double now_s, double period_s);
  void compute_targets(double now_s, double period_s);
  void write_goals(double now_s);
  void publish(double now_s, double late_s);

  bool torque_on_state() const;
  void arm(double now_s);
  void disarm(double now_s);
  void begin_blend(double now_s, double duration_s);
  void begin_stop(double now_s, const char* why);
  void latch(MotionState state, double now_s, const char* why);
  void hold_here();
  void event(EventKind kind, double now_s, const char* format, ...)
      __attribute__((format(printf, 4, 5)));
  GaitRuntime& gait() { return runtime_[gait_]; }
  double transition_s() const;

  const RobotModel& robot_;
  std::vector<GaitSpec> file_gaits_;
  std::vector<GaitRuntime> runtime_;
  ServoBus& bus_;
  LoopConfig config_;
  GaitSampler sampler_;
  Limiter limiter_;
  Recorder* recorder_ = nullptr;

  SpscQueue<Command, 256> commands_;
  std::atomic<bool> estop_requested_{false};
  std::atomic<bool> quit_requested_{false};
  std::vector<TimedCommand> script_;
  std::size_t next_step_ = 0;

  MotionState state_ = MotionState::Disarmed;
  std::array<char, ControlEvent::kTextCapacity> reason_{};
  std::uint64_t tick_ = 0;
  double start_s_ = 0.0;
  bool started_ = false;
  std::size_t gait_ = 0;
  GaitClock clock_;
  double motion_scale_ = 0.0;  ///< 1 while running, ramping to 0 while stopping
  Orientation orientation_ = Orientation::Upright;
  bool lease_required_ = false;
  double last_input_s_ = -1e9;
  double last_write_ok_s_ = 0.0;
  bool limp_ = false;  ///< torque cut by a limp stop policy
  bool bus_fault_reported_ = false;

  // Blending from a captured pose toward the moving gait (or a pose: home).
  std::vector<double> blend_from_;
  double blend_start_s_ = 0.0;
  double blend_duration_s_ = 0.0;
  bool homing_ = false;
  std::vector<double> hold_pose_;

  GaitFrame frame_;
  std::vector<double> target_;
  std::vector<double> current_filtered_;
  double derate_ = 1.0;
  std::vector<std::uint8_t> hardware_reported_;  ///< per module: fault already raised
  bool thermal_warned_ = false;
  bool current_warned_ = false;

  LoopSnapshot snapshot_;
  LatestValue<LoopSnapshot> snapshots_;
  TickRecord record_;
  std::uint64_t overruns_ = 0;
  std::array<double, 512> late_history_{};
  std::size_t late_count_ = 0;
  double measured_rate_hz_ = 0.0;
  double mean_interval_s_ = 0.0;
  double bus_window_start_s_ = 0.0;
  std::uint64_t bus_replies_at_window_ = 0;
  std::uint64_t bus_errors_at_window_ = 0;
  double last_tick_s_ = -1.0;
};

}  // namespace snake
