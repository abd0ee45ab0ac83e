// One control tick: read the bus -> update (ControlCore) -> write what it asked -> publish.
#include "snake/control/control_loop.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "snake/control/gait_motion.hpp"
#include "snake/control/recorder.hpp"
#include "snake/control/sequence_motion.hpp"
#include "snake/gait/gait_params.hpp"

namespace snake {
namespace {

constexpr std::string_view kTeachName = "teach-in";

/// What the teach-in slot plays before the console hands it a taught sequence: the straight
/// pose, held.
SequenceSpec straight_pose(const RobotModel& robot) {
  SequenceSpec spec;
  spec.name = kTeachName;
  spec.description = "poses taught in the console (ui.teach): capture, order, time, play";
  spec.module_count = robot.module_count();
  SequencePhase phase;
  phase.name = "straight";
  Keyframe k;
  k.name = "straight";
  k.angles_deg.resize(robot.module_count());
  phase.keyframes.push_back(std::move(k));
  spec.phases.push_back(std::move(phase));
  return spec;
}

std::vector<std::unique_ptr<MotionSource>> motion_sources(
    const RobotModel& robot, const std::vector<GaitSpec>& gaits,
    const std::vector<SequenceSpec>& sequences, bool teach_slot,
    std::vector<std::unique_ptr<MotionSource>> more) {
  std::vector<std::unique_ptr<MotionSource>> sources;
  for (const GaitSpec& g : gaits) sources.push_back(std::make_unique<GaitMotion>(robot, g));
  for (const SequenceSpec& q : sequences) {
    sources.push_back(std::make_unique<SequenceMotion>(robot, q));
  }
  if (teach_slot) sources.push_back(std::make_unique<SequenceMotion>(robot, straight_pose(robot)));
  for (std::unique_ptr<MotionSource>& m : more) {
    if (m) sources.push_back(std::move(m));
  }
  return sources;
}

const LoopConfig& checked(const LoopConfig& config) {
  const std::string problem = loop_config_problem(config);
  if (!problem.empty()) throw std::invalid_argument("loop settings: " + problem);
  return config;
}

std::size_t max_param_count(const std::vector<GaitSpec>& gaits,
                            const std::vector<SequenceSpec>& sequences,
                            const std::vector<std::unique_ptr<MotionSource>>& more = {}) {
  std::size_t n = 0;
  for (GaitSpec g : gaits) n = std::max(n, gait_params(g).size());
  for (const SequenceSpec& q : sequences) n = std::max(n, q.params.size());
  for (const std::unique_ptr<MotionSource>& m : more) {
    if (m) n = std::max(n, m->param_count());
  }
  return n;
}

}  // namespace

ControlLoop::ControlLoop(const RobotModel& robot, std::vector<GaitSpec> gaits, ServoBus& bus,
                         LoopConfig config)
    : ControlLoop(robot, std::move(gaits), {}, bus, config) {}

ControlLoop::ControlLoop(const RobotModel& robot, std::vector<GaitSpec> gaits,
                         std::vector<SequenceSpec> sequences, ServoBus& bus, LoopConfig config,
                         bool teach_slot, std::vector<std::unique_ptr<MotionSource>> more)
    : robot_(robot),
      file_gaits_(std::move(gaits)),
      file_sequences_(std::move(sequences)),
      more_params_(max_param_count({}, {}, more)),
      bus_(bus),
      config_(checked(config)),
      core_(robot, motion_sources(robot, file_gaits_, file_sequences_, teach_slot, std::move(more)),
            config_),
      telemetry_(robot.module_count(),
                 std::max(more_params_, max_param_count(file_gaits_, file_sequences_))),
      snapshots_(telemetry_.snapshot()) {
  for (std::size_t i = 0; i < core_.source_count(); ++i) {
    std::vector<std::string> paths;
    for (std::size_t p = 0; p < core_.source(i).param_count(); ++p) {
      paths.emplace_back(core_.source(i).param(p).path);
    }
    param_paths_.push_back(std::move(paths));
  }
  const std::size_t file_sources = file_gaits_.size() + file_sequences_.size();
  teach_slot_ = teach_slot ? file_sources : core_.source_count();
  record_.resize(robot.module_count(),
                 std::max(more_params_, max_param_count(file_gaits_, file_sequences_)));
}

ControlLoop::~ControlLoop() {
  delete pending_teach_.exchange(nullptr);
  delete retired_teach_.exchange(nullptr);
}

std::size_t ControlLoop::gait_index(std::string_view name) const {
  for (std::size_t i = 0; i < source_count(); ++i) {
    if (source_name(i) == name) return i;
  }
  return source_count();
}

std::string_view ControlLoop::source_name(std::size_t i) const {
  if (i < file_gaits_.size()) return file_gaits_[i].name;
  if (i - file_gaits_.size() < file_sequences_.size()) {
    return file_sequences_[i - file_gaits_.size()].name;
  }
  if (i == teach_slot_) return kTeachName;
  // The constructor's `more`: never replaced, so their names stay put for any thread.
  return i < source_count() ? core_.source(i).name() : std::string_view();
}

std::string_view ControlLoop::source_kind(std::size_t i) const {
  if (i < file_gaits_.size()) return "gait";
  if (i - file_gaits_.size() < file_sequences_.size() || i == teach_slot_) return "sequence";
  return i < source_count() ? core_.source(i).kind() : std::string_view();
}

std::string_view ControlLoop::source_description(std::size_t i) const {
  if (i < file_gaits_.size()) return file_gaits_[i].description;
  if (i - file_gaits_.size() < file_sequences_.size()) {
    return file_sequences_[i - file_gaits_.size()].description;
  }
  return i == teach_slot_ ? "poses taught in the console (ui.teach)" : "";
}

std::string_view ControlLoop::source_path(std::size_t i) const {
  if (i < file_gaits_.size()) return file_gaits_[i].source_path;
  if (i - file_gaits_.size() < file_sequences_.size()) {
    return file_sequences_[i - file_gaits_.size()].source_path;
  }
  return "";
}

std::string ControlLoop::load_teach_sequence(SequenceSpec spec) {
  if (teach_slot_ >= source_count()) return "this console has no teach-in slot";
  if (spec.module_count != robot_.module_count()) {
    return "the poses are for " + std::to_string(spec.module_count) + " modules, the robot has " +
           std::to_string(robot_.module_count());
  }
  bool any = false;
  for (const SequencePhase& phase : spec.phases) {
    if (phase.is_gait()) return "a taught sequence has keyframes only";
    for (const Keyframe& k : phase.keyframes) {
      any = true;
      const bool times_ok =
          std::isfinite(k.move_s) && k.move_s > 0.0 && std::isfinite(k.hold_s) && k.hold_s >= 0.0;
      if (!times_ok || k.angles_deg.size() != robot_.module_count()) {
        return "keyframe " + k.name + " has a time or an angle count that cannot be played";
      }
      for (const Expression& e : k.angles_deg) {
        if (!std::isfinite(e.evaluate({})))
          return "keyframe " + k.name + " has an angle that is not finite";
      }
    }
  }
  if (!any) return "nothing to play: capture a pose first";
  spec.name = kTeachName;
  delete retired_teach_.exchange(nullptr);  // the one the tick swapped out last time
  delete pending_teach_.exchange(new SequenceMotion(robot_, std::move(spec)));
  return "";
}

void ControlLoop::take_teach_sequence(double now_s) {
  if (pending_teach_.load(std::memory_order_acquire) == nullptr) return;
  const MotionState state = core_.state();
  const bool moving = state == MotionState::Running || state == MotionState::Stopping;
  if (moving && core_.selected() == teach_slot_) return;  // after it stops
  std::unique_ptr<MotionSource> next(pending_teach_.exchange(nullptr));
  if (!next) return;
  std::unique_ptr<MotionSource> old = core_.replace_source(teach_slot_, std::move(next));
  // The one replaced is deleted off the tick (load_teach_sequence() or the destructor); a
  // second swap before that deletes nothing here: it waits in the slot's place.
  MotionSource* previous = retired_teach_.exchange(old.release());
  if (previous != nullptr) {
    // Never happens while the console deletes each retired one before handing a new one; if
    // it did, keeping the pointer would leak and deleting here is a rare free, not a malloc.
    delete previous;
  }
  core_.note(EventKind::Info, "teach-in: the taught poses are loaded (select teach-in, start)",
             now_s);
}

void ControlLoop::set_script(std::vector<TimedCommand> steps) {
  script_ = std::move(steps);
  next_step_ = 0;
}

void ControlLoop::wake() {
  // The lock only orders the flag before a sleeper's check, so the wake is never lost.
  { std::lock_guard<std::mutex> lock(wake_mutex_); }
  wake_.notify_all();
}

void ControlLoop::request_estop() {
  estop_requested_.store(true, std::memory_order_release);
  wake();
}

void ControlLoop::note(EventKind kind, std::string_view text, double now_s) {
  core_.note(kind, text, now_s);
  drain_events();
}

ScanReport ControlLoop::start(double now_s) {
  start_s_ = now_s;
  started_ = true;
  core_.start(now_s);
  scan_ = bus_.open();
  scan_in_force_ = &scan_;
  for (const ScanReport::Finding& f : scan_.findings) {
    const EventKind kind = f.level == ScanReport::Finding::Level::Info      ? EventKind::Info
                           : f.level == ScanReport::Finding::Level::Warning ? EventKind::Warning
                                                                            : EventKind::Fault;
    core_.note(kind, f.message, now_s);
  }
  bool holding = false;
  if (bus_.health().connected) {
    const BusResult configured = bus_.configure();
    if (!configured.ok()) core_.note(EventKind::Warning, configured.message, now_s);
    const std::string plan = bus_.feedback_plan();
    if (!plan.empty()) core_.note(EventKind::Info, bus_.describe() + ": " + plan, now_s);
    layout_changes_ = bus_.health().layout_changes;
    last_read_ = bus_.read_feedback(now_s).status;
    holding = adopt_holding(now_s);
  }
  if (scan_.blocks_arming()) {
    core_.note(EventKind::Fault, "arming refused until the findings above are fixed", now_s);
  }
  if (!holding)
    core_.note(EventKind::Info, bus_.describe() + ": observing only until armed", now_s);
  drain_events();
  return scan_;
}

bool ControlLoop::adopt_holding(double now_s) {
  // Servos found with torque on that still have it after configure(): a previous run left the
  // robot holding (--end hold), and the console's state must say so, never claim them limp.
  const std::span<const ServoFeedback> fb = bus_.feedback();
  const std::size_t modules = robot_.module_count();
  std::vector<std::uint8_t> holding(modules, 0);
  std::vector<double> goal(modules, 0.0);
  for (std::size_t m = 0; m < modules && m < fb.size(); ++m) {
    holding[m] = scan_.holding(m) && fb[m].torque_enabled ? 1 : 0;
    // The servo's own goal, so the pose does not sag to where the load has pushed it.
    const std::optional<double> own =
        m < scan_.servos.size() ? scan_.servos[m].goal_deg : std::nullopt;
    goal[m] = own.value_or(fb[m].position_deg);
  }
  return core_.adopt_holding(holding, goal, fb, scan_, now_s);
}

void ControlLoop::set_run_start(double now_s) {
  start_s_ = now_s;
  started_ = true;
  core_.start(now_s);
}

void ControlLoop::tick(double now_s, double period_s, double late_s) {
  if (!started_) {
    start_s_ = now_s;
    started_ = true;
    core_.start(now_s);
  }
  TickInput in;
  in.now_s = now_s;
  in.period_s = period_s;
  // The stop comes before anything else: with it pending, this tick does not wait for a read
  // but decides on the last feedback and sends the frozen goals at once.
  in.estop = estop_requested_.exchange(false, std::memory_order_acq_rel);

  // Commands: the script's that are due, then every producer's, up to a tick's worth (the rest
  // wait in their queues for the next tick; nothing is dropped).
  std::size_t n = 0;
  const double run_s = now_s - start_s_;
  while (n < kCommandsPerTick && next_step_ < script_.size() &&
         script_[next_step_].at_s <= run_s + 1e-9) {
    tick_commands_[n++] = script_[next_step_++].command;
  }
  while (n < kCommandsPerTick) {
    const std::optional<Command> c = commands_.pop();
    if (!c) break;
    tick_commands_[n++] = *c;
  }
  in.commands = std::span<const Command>(tick_commands_.data(), n);
  take_teach_sequence(now_s);

  // The feedback is what the previous tick's cycle read, right after its goals went out (goals
  // and read request leave in one write: ServoBus::cycle). The tick decides at once, a stop
  // included, without waiting on the wire first.
  in.read = last_read_;
  in.connected = bus_.health().connected;
  if (in.read == BusStatus::Fault || !in.connected) {
    in.reconnected = bus_.try_reconnect(now_s);  // bounded work per call
    if (in.reconnected) {
      scan_in_force_ = &bus_.last_scan();
      in.connected = bus_.health().connected;
      last_read_ = bus_.read_feedback(now_s).status;
    }
  }
  in.feedback = bus_.feedback();
  in.scan = scan_in_force_;
  if (reboot_module_) {
    in.reboot_done = bus_.step_reboot(now_s);  // bounded work per call
    in.reboot_module = *reboot_module_;
    if (in.reboot_done) reboot_module_.reset();
  }
  in.rebooting = bus_.rebooting();
  if (inspecting_) {
    in.inspect_done = bus_.step_inspect(now_s, inspect_details_);  // one READ per tick
    if (in.inspect_done) {
      inspecting_ = false;
      in.inspected = &inspect_details_;
    }
  }
  in.recording_failed = recorder_ != nullptr && recorder_->failed();

  // Update, then write.
  const BusRequests& requests = core_.update(in);
  carry_out(requests, now_s);
  if (const std::uint64_t changes = bus_.health().layout_changes; changes != layout_changes_) {
    // Rare (a servo lost its feedback mapping): the message may allocate.
    layout_changes_ = changes;
    core_.note(EventKind::Warning, bus_.describe() + ": " + bus_.feedback_plan(), now_s);
  }
  if (core_.quit_requested()) quit_requested_.store(true, std::memory_order_release);
  publish(now_s, late_s);
  ++tick_;
}

void ControlLoop::carry_out(const BusRequests& r, double now_s) {
  if (r.torque && bus_.health().connected) {
    const BusResult result = bus_.set_torque(*r.torque);
    if (*r.torque && !result.ok()) let_go_after_failed_arming();
    core_.torque_result(*r.torque, result, now_s);
  }
  if (r.watchdog_s && bus_.health().connected) {
    core_.watchdog_result(*r.watchdog_s, bus_.set_bus_watchdog(*r.watchdog_s), now_s);
  }
  if (r.reboot) {
    std::string why;
    const bool ok = !reboot_module_ && bus_.start_reboot(*r.reboot, now_s, why);
    if (reboot_module_) why = "another servo is rebooting";
    core_.reboot_started(*r.reboot, ok, why, now_s);
    if (ok) reboot_module_ = *r.reboot;
  }
  for (std::size_t i = 0; i < r.servo_count; ++i) carry_out(r.servo[i], now_s);
  // The cycle: the goals, when asked for and still wanted after the torque result (a refused
  // arming takes them back), and the read the next tick decides on.
  if (!bus_.health().connected) {
    last_read_ = BusStatus::Fault;
    return;
  }
  const bool goals = r.write_goals && core_.torque_on();
  const CycleResult cycle = bus_.cycle(goals ? core_.goal_deg() : std::span<const double>(), now_s);
  if (cycle.write) core_.write_result(*cycle.write, now_s);
  last_read_ = cycle.read.status;
}

void ControlLoop::let_go_after_failed_arming() {
  // Some servos may have taken torque before one refused: none keeps it, except those that held
  // before the request (found holding at the start, switched on one by one): a failed arming
  // must not drop a robot that was holding.
  const std::span<const std::uint8_t> before = core_.torque_expected();
  if (std::none_of(before.begin(), before.end(), [](std::uint8_t t) { return t != 0; })) {
    bus_.set_torque(false);
    return;
  }
  for (std::size_t m = 0; m < before.size(); ++m) {
    if (before[m] == 0) bus_.set_servo_torque(m, false);
  }
}

void ControlLoop::carry_out(const ServoRequest& r, double now_s) {
  switch (r.action) {
    case ActionId::ServoPing: {
      PingReply reply;
      const BusResult result = bus_.ping(r.module, reply);
      core_.ping_result(r.module, result, reply, now_s);
      break;
    }
    case ActionId::ServoLed:
      core_.led_result(r.module, r.on, bus_.set_led(r.module, r.on), now_s);
      break;
    case ActionId::ServoTorque: {
      const BusResult result = bus_.set_servo_torque(r.module, r.on);
      const std::span<const ServoFeedback> fb = bus_.feedback();
      const bool now_on = r.module < fb.size() && fb[r.module].torque_enabled;
      core_.servo_torque_result(r.module, r.on, result, now_on, now_s);
      break;
    }
    case ActionId::ServoInspect: {
      std::string why;
      const bool ok = bus_.start_inspect(r.module, now_s, why);
      core_.inspect_started(r.module, ok, why, now_s);
      if (ok) inspecting_ = true;
      break;
    }
    default:
      break;
  }
}

void ControlLoop::drain_events() {
  for (const ControlEvent& e : core_.events().events()) {
    telemetry_.add_event(e);
    if (recorder_ != nullptr) recorder_->record_event(e);
    if (event_queue_enabled_ && !event_queue_.push(e)) {
      events_not_queued_.fetch_add(1, std::memory_order_relaxed);
    }
  }
  core_.events().clear();
}

void ControlLoop::publish(double now_s, double late_s) {
  drain_events();
  telemetry_.describe(core_, bus_, now_s - start_s_, now_s, late_s, tick_, overruns_,
                      commands_.refused());
  telemetry_.snapshot().copy_into(snapshots_.back());
  snapshots_.publish();
  published_state_.store(core_.state(), std::memory_order_release);
  if (recorder_ != nullptr) {
    const MotionState recorded_before = record_.state;
    telemetry_.fill_record(record_, late_s);
    if (!recorder_->record(record_) && recorder_->dropped() == 1) {
      core_.note(EventKind::Fault, "recorder cannot keep up: ticks are being lost", now_s);
      drain_events();
    }
    // A fault latching is an incident worth its last ticks; the operator's stop and a quit are
    // not. Asked after this tick's record, so the dump holds the tick of the fault.
    if (record_.state == MotionState::Fault && recorded_before != MotionState::Fault) {
      recorder_->request_flight_dump(core_.reason());
      std::array<char, ControlEvent::kTextCapacity> text{};  // the operator must find it
      std::snprintf(text.data(), text.size(),
                    "flight record of this fault: %s/flight-*-tick%llu.csv",
                    recorder_->flight_dir().c_str(), static_cast<unsigned long long>(record_.tick));
      note(EventKind::Info, text.data(), now_s);
    }
  }
}

}  // namespace snake
