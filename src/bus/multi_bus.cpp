// MultiBus's parts and workers and its per-cycle path (goals split, cycles run, feedback merged);
// the whole-robot calls (scan, torque, routing, reconnect) are in multi_bus_ops.cpp.
#include "snake/bus/multi_bus.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>
#include <utility>

namespace snake {
namespace {

int severity(BusStatus s) {
  switch (s) {
    case BusStatus::Ok:
      return 0;
    case BusStatus::Partial:
      return 1;
    case BusStatus::Fault:
      return 2;
  }
  return 2;
}

std::chrono::steady_clock::time_point after(double seconds) {
  const auto span = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(std::clamp(seconds, 0.0, 1e6)));
  return std::chrono::steady_clock::now() + span;
}

}  // namespace

/// One part's worker thread and its job. Every field but `thread` is guarded by
/// MultiBus::mutex_; the part itself belongs to the worker while posted > finished.
struct MultiBus::Worker {
  std::thread thread;
  std::condition_variable wake;
  std::uint64_t posted = 0;    ///< jobs given (the caller)
  std::uint64_t finished = 0;  ///< jobs ended (the worker)
  bool in_flight = false;      ///< the caller has not yet collected the job it posted
  bool this_cycle = false;     ///< posted by the cycle under way (the caller's)
  bool quit = false;
  Job job = Job::Cycle;
  bool with_goals = false;
  double now_s = 0.0;
  CycleResult result;  ///< the job's result (only `write` for a Write job)
  BusHealth health;    ///< the part's health right after the job
};

MultiBus::MultiBus(const RobotModel& robot, MultiBusOptions options)
    : options_(options),
      layout_(robot.bus_layout()),
      slot_(robot.module_count()),
      feedback_(robot.module_count()),
      missed_(robot.module_count(), 0) {}

MultiBus::MultiBus(const RobotModel& robot, std::vector<std::unique_ptr<ServoBus>> parts,
                   MultiBusOptions options)
    : MultiBus(robot, options) {
  start(std::move(parts), robot);
}

MultiBus::MultiBus(const RobotModel& robot, const PartFactory& make_part, MultiBusOptions options)
    : MultiBus(robot, options) {
  std::vector<std::unique_ptr<ServoBus>> parts;
  for (std::size_t b = 0; b < layout_.size(); ++b) {
    part_models_.push_back(std::make_unique<RobotModel>(robot.part_for_bus(layout_[b])));
    parts.push_back(make_part(*part_models_.back(), b));
  }
  start(std::move(parts), robot);
}

void MultiBus::start(std::vector<std::unique_ptr<ServoBus>> parts, const RobotModel& robot) {
  if (parts.size() != layout_.size()) {
    throw std::invalid_argument("MultiBus: " + std::to_string(parts.size()) + " parts for " +
                                std::to_string(layout_.size()) + " buses of the robot profile");
  }
  std::vector<int> seen(robot.module_count(), 0);
  for (std::size_t b = 0; b < layout_.size(); ++b) {
    if (!parts[b])
      throw std::invalid_argument("MultiBus: bus " + std::to_string(b + 1) + " is null");
    for (std::size_t i = 0; i < layout_[b].modules.size(); ++i) {
      const std::size_t m = layout_[b].modules[i];
      if (m >= seen.size() || seen[m]++ != 0) {
        throw std::invalid_argument("MultiBus: module " + std::to_string(m) + " of bus " +
                                    std::to_string(b + 1) +
                                    " is not a module of the robot, or is on two buses");
      }
      slot_[m] = Slot{b, i};
    }
  }
  if (std::find(seen.begin(), seen.end(), 0) != seen.end()) {
    throw std::invalid_argument("MultiBus: a module of the robot is on no bus");
  }
  simulated_ = !parts.empty();
  for (std::size_t b = 0; b < parts.size(); ++b) {
    Part part;
    part.bus = std::move(parts[b]);
    part.modules = layout_[b].modules;
    part.goals.assign(part.modules.size(), 0.0);
    part.name = part.bus->describe();
    part.health = part.bus->health();
    simulated_ = simulated_ && part.bus->simulated();
    parts_.push_back(std::move(part));
  }
  if (!options_.parallel) return;
  for (std::size_t p = 0; p < parts_.size(); ++p) workers_.push_back(std::make_unique<Worker>());
  for (std::size_t p = 0; p < parts_.size(); ++p) {
    workers_[p]->thread = std::thread([this, p] { run_worker(p); });
  }
}

MultiBus::~MultiBus() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& w : workers_) w->quit = true;
  }
  for (auto& w : workers_) w->wake.notify_one();
  for (auto& w : workers_) {
    if (w->thread.joinable()) w->thread.join();
  }
}

void MultiBus::run_worker(std::size_t p) {
  Worker& w = *workers_[p];
  Part& part = parts_[p];
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    w.wake.wait(lock, [&w] { return w.quit || w.posted > w.finished; });
    if (w.quit) return;
    const Job job = w.job;
    const bool with_goals = w.with_goals;
    const double now_s = w.now_s;
    lock.unlock();
    // The part is this thread's until `finished` says otherwise; its goals were copied in by
    // the caller before the job was posted (under the mutex, so they are visible here).
    const std::span<const double> goals =
        with_goals ? std::span<const double>(part.goals) : std::span<const double>();
    CycleResult r;
    if (job == Job::Write) {
      r.write = part.bus->write_goals(goals);
    } else {
      r = part.bus->cycle(goals, now_s);
    }
    const BusHealth health = part.bus->health();
    lock.lock();
    w.result = std::move(r);
    w.health = health;
    w.finished = w.posted;
    done_.notify_one();
  }
}

CycleResult MultiBus::cycle(std::span<const double> goal_deg, double now_s) {
  return run(Job::Cycle, goal_deg, now_s);
}

BusResult MultiBus::read_feedback(double now_s) {
  return run(Job::Cycle, {}, now_s).read;
}

BusResult MultiBus::write_goals(std::span<const double> goal_deg) {
  CycleResult r = run(Job::Write, goal_deg, 0.0);
  return r.write ? std::move(*r.write) : BusResult{BusStatus::Fault, "no goals given"};
}

std::string MultiBus::refuse_goals(std::span<const double> goal_deg) const {
  if (goal_deg.size() != feedback_.size()) {
    return std::to_string(goal_deg.size()) + " goals for " + std::to_string(feedback_.size()) +
           " modules: no goals sent";
  }
  for (std::size_t m = 0; m < goal_deg.size(); ++m) {
    // Defence in depth, as DynamixelBus: and checked here for the whole robot, so that no bus
    // moves while another refuses its share.
    if (!std::isfinite(goal_deg[m])) {
      return "goal of module " + std::to_string(m) +
             " is not a finite number: no goals sent to any bus";
    }
  }
  for (std::size_t p = 0; p < parts_.size(); ++p) {
    if (!parts_[p].health.connected) {
      return prefix(p) + "not connected: no goals sent to any bus";
    }
  }
  return {};
}

CycleResult MultiBus::run(Job job, std::span<const double> goal_deg, double now_s) {
  CycleResult out;
  collect_late();
  bool with_goals = !goal_deg.empty();
  if (with_goals || job == Job::Write) {
    std::string why = refuse_goals(goal_deg);
    if (!why.empty()) {
      out.write = BusResult{BusStatus::Fault, std::move(why)};
      if (job == Job::Write) return out;
      with_goals = false;  // a refused write still reads every part
    } else {
      out.write = BusResult::success();
    }
  }
  const std::span<const double> goals = with_goals ? goal_deg : std::span<const double>();
  if (options_.parallel) {
    run_parallel(job, goals, now_s, out);
  } else {
    run_sequential(job, goals, now_s, out);
  }
  return out;
}

void MultiBus::split_goals(std::size_t p, std::span<const double> goal_deg) {
  Part& part = parts_[p];
  for (std::size_t i = 0; i < part.modules.size(); ++i) part.goals[i] = goal_deg[part.modules[i]];
}

void MultiBus::run_sequential(Job job, std::span<const double> goal_deg, double now_s,
                              CycleResult& out) {
  const bool with_goals = !goal_deg.empty();
  for (std::size_t p = 0; p < parts_.size(); ++p) {
    Part& part = parts_[p];
    if (with_goals) split_goals(p, goal_deg);
    const std::span<const double> goals =
        with_goals ? std::span<const double>(part.goals) : std::span<const double>();
    CycleResult r;
    if (job == Job::Write) {
      r.write = part.bus->write_goals(goals);
    } else {
      r = part.bus->cycle(goals, now_s);
    }
    part.health = part.bus->health();
    merge_part(p, job, std::move(r), out);
  }
}

void MultiBus::run_parallel(Job job, std::span<const double> goal_deg, double now_s,
                            CycleResult& out) {
  const bool with_goals = !goal_deg.empty();
  const auto deadline = after(options_.deadline_s);
  std::unique_lock<std::mutex> lock(mutex_);
  for (std::size_t p = 0; p < parts_.size(); ++p) {
    Worker& w = *workers_[p];
    w.this_cycle = !w.in_flight;
    // Still on a late cycle: silent this cycle too, and its goals (which that cycle may still be
    // encoding) are left alone.
    if (w.in_flight) continue;
    if (with_goals) split_goals(p, goal_deg);
    w.job = job;
    w.with_goals = with_goals;
    w.now_s = now_s;
    ++w.posted;
    w.in_flight = true;
    w.wake.notify_one();
  }
  // Waits for this cycle's jobs only: a bus stuck on an earlier cycle costs the deadline once,
  // not every tick.
  const auto all_done = [this] {
    return std::all_of(workers_.begin(), workers_.end(),
                       [](const auto& w) { return !w->this_cycle || w->finished == w->posted; });
  };
  done_.wait_until(lock, deadline, all_done);
  for (std::size_t p = 0; p < parts_.size(); ++p) {
    Worker& w = *workers_[p];
    if (!w.this_cycle && w.finished == w.posted) {
      // An earlier cycle's job that ended meanwhile: collected, never taken for this cycle's.
      w.in_flight = false;
      parts_[p].health = w.health;
      w.result = CycleResult{};
    }
    if (!w.this_cycle || w.finished != w.posted) {
      // Like a silent servo: its modules stale for this cycle, the read Partial (a late write
      // changes nothing: it is out or on its way, as a SYNC_WRITE to a silent servo is).
      if (job != Job::Write) {
        mark_late(p);
        if (out.read.status == BusStatus::Ok) out.read.status = BusStatus::Partial;
      }
      continue;
    }
    // Ended in time: the part is the caller's again (the mutex orders its writes before ours).
    w.in_flight = false;
    parts_[p].health = w.health;
    merge_part(p, job, std::move(w.result), out);
    w.result = CycleResult{};
  }
}

void MultiBus::merge_part(std::size_t p, Job job, CycleResult&& r, CycleResult& out) {
  const auto worse = [this, p](BusResult& into, BusResult&& from) {
    if (severity(from.status) <= severity(into.status)) return;
    into.status = from.status;
    // Partial reads carry no message (the feedback says which): nothing to allocate per cycle.
    into.message =
        from.message.empty() ? std::string() : prefix(p) + robot_modules(p, from.message);
  };
  if (r.write && out.write) worse(*out.write, std::move(*r.write));
  if (job == Job::Write) return;
  worse(out.read, std::move(r.read));
  parts_[p].late = false;
  copy_feedback(p);
}

void MultiBus::collect_late() {
  if (!options_.parallel) return;
  std::lock_guard<std::mutex> lock(mutex_);
  for (std::size_t p = 0; p < parts_.size(); ++p) {
    Worker& w = *workers_[p];
    if (!w.in_flight || w.finished != w.posted) continue;
    // Its counters and connection are real; its readings are of a cycle that is over and are
    // never taken for this one's (the part stays late until a cycle of its own ends in time).
    w.in_flight = false;
    parts_[p].health = w.health;
    w.result = CycleResult{};
  }
}

bool MultiBus::idle(std::size_t p, double wait_s) {
  if (!options_.parallel) return true;
  std::unique_lock<std::mutex> lock(mutex_);
  Worker& w = *workers_[p];
  if (w.in_flight) {
    const auto ended = [&w] { return w.finished == w.posted; };
    if (std::isinf(wait_s) && wait_s > 0.0) {
      done_.wait(lock, ended);
    } else if (wait_s > 0.0) {
      done_.wait_until(lock, after(wait_s), ended);
    }
    if (w.finished != w.posted) return false;
    w.in_flight = false;
    parts_[p].health = w.health;
    w.result = CycleResult{};
  }
  return true;
}

void MultiBus::copy_feedback(std::size_t p) {
  const Part& part = parts_[p];
  const std::span<const ServoFeedback> fb = part.bus->feedback();
  for (std::size_t i = 0; i < part.modules.size(); ++i) {
    const std::size_t m = part.modules[i];
    if (i < fb.size()) {
      feedback_[m] = fb[i];
      feedback_[m].timeouts += missed_[m];
    }
    if (i >= fb.size() || part.late) feedback_[m].stale = true;
  }
}

void MultiBus::mark_late(std::size_t p) {
  Part& part = parts_[p];
  part.late = true;
  ++deadline_misses_;
  for (const std::size_t m : part.modules) {
    // As a silent servo: the last values kept, marked stale, one timeout more.
    feedback_[m].stale = true;
    ++feedback_[m].timeouts;
    ++missed_[m];
  }
}

void MultiBus::refresh(std::size_t p) {
  Part& part = parts_[p];
  part.health = part.bus->health();
  part.name = part.bus->describe();
  copy_feedback(p);
}

BusHealth MultiBus::health() const {
  BusHealth h;
  h.connected = !parts_.empty();
  for (const Part& part : parts_) {
    const BusHealth& ph = part.health;
    h.transactions += ph.transactions;
    h.replies += ph.replies;
    h.timeouts += ph.timeouts;
    h.crc_errors += ph.crc_errors;
    h.stray_replies += ph.stray_replies;
    h.faults += ph.faults;
    h.reconnects += ph.reconnects;
    h.bytes_sent += ph.bytes_sent;
    h.bytes_received += ph.bytes_received;
    h.layout_changes += ph.layout_changes;
    h.connected = h.connected && ph.connected;
  }
  h.timeouts += deadline_misses_;
  return h;
}

std::string MultiBus::describe() const {
  std::string all;
  for (const Part& part : parts_) {
    if (!all.empty()) all += " + ";
    all += part.name;
  }
  return all;
}

std::string MultiBus::feedback_plan() const {
  std::string all;
  for (std::size_t p = 0; p < parts_.size(); ++p) {
    bool in_flight = false;
    if (options_.parallel) {
      std::lock_guard<std::mutex> lock(mutex_);
      in_flight = workers_[p]->in_flight;
    }
    // A part is touched by its worker only while a job is in flight.
    const std::string plan = in_flight ? "busy with a late cycle" : parts_[p].bus->feedback_plan();
    if (plan.empty()) continue;
    all += (all.empty() ? "" : "; ") + prefix(p) + plan;
  }
  return all;
}

}  // namespace snake
