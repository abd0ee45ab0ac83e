#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "snake/bus/servo_bus.hpp"
#include "snake/model/robot_model.hpp"

namespace snake {

/// How a MultiBus drives its parts.
struct MultiBusOptions {
  /// True: every part runs its cycle on its own worker thread, all started at once (the real
  /// serial path: each bus waits for its own replies). False: one part after another on the
  /// caller's thread, no threads at all (deterministic: the dry run on its virtual clock, tests).
  bool parallel = true;
  /// Parallel only: how long cycle(), read_feedback() and write_goals() wait for the slowest part,
  /// seconds of the steady clock. A backstop, never the normal end of a cycle: a part that has
  /// not finished by then counts as a silent bus for this cycle (its modules stale, last values
  /// kept, one timeout each) and its late result is thrown away. Size it with deadline_for()
  /// from the slowest bus's DynamixelBus::wire_time_per_cycle_s(); too short and a bus that is
  /// merely slow looks silent; too long and a stuck bus stalls the tick that long.
  double deadline_s = 0.05;
  /// Parallel only: how long the calls that are not per cycle (open, configure, set_torque,
  /// set_bus_watchdog, reboot) wait for a part still busy with a late cycle before refusing it.
  /// The per-tick single-servo calls (ping, set_led, steps) never wait: they refuse at once.
  double busy_wait_s = 1.0;

  /// A generous deadline for a robot whose slowest bus's write + read cycle occupies the wire
  /// `slowest_cycle_wire_s`: three times that (a lost FAST_SYNC_READ reply asked again by
  /// SYNC_READ takes about twice the wire time, plus the reply margins) and 20 ms for USB
  /// adapters' latency timers and the scheduler of a loaded machine.
  static double deadline_for(double slowest_cycle_wire_s) {
    return 3.0 * slowest_cycle_wire_s + 0.020;
  }
};

/// A robot whose modules are split over several serial buses (RobotModel::buses), behind the one
/// ServoBus interface the control loop knows. Each part is a whole ServoBus of its own (a
/// DynamixelBus on its port, a SimBus in the dry run) built on RobotModel::part_for_bus(); module
/// order everywhere is the whole robot's (index 0 = head) and MultiBus maps each module to its
/// part and its index there.
///
/// Per cycle every part writes its goals and reads its servos at once (MultiBusOptions::parallel)
/// and the feedback is merged into one vector; a part that misses the deadline is treated like a
/// silent servo. The robot counts as connected only while every part is: a fault on one bus stops
/// the whole robot (the control core sees a bus fault), goals are sent to no bus while one is
/// down, and when the last part comes back the parts that stayed up drop torque too, so that a
/// reconnected robot is limp everywhere, as one reconnected bus is. Arming is all-or-nothing.
///
/// Threads (parallel mode): one worker per part, created by the constructor, woken per cycle by a
/// condition variable and joined by the destructor. A part is only ever used by one thread at a
/// time: its worker between the start and the end of a cycle job, the caller's thread otherwise;
/// a part still busy with a late cycle is left alone (skipped by cycles, refused by other calls
/// after MultiBusOptions::busy_wait_s). The per-cycle path allocates nothing. Called from the
/// control thread only, as every ServoBus.
class MultiBus : public ServoBus {
 public:
  /// Builds one part: the robot seen from bus `bus_index` of RobotModel::bus_layout() (`part`
  /// outlives the bus built on it).
  using PartFactory =
      std::function<std::unique_ptr<ServoBus>(const RobotModel& part, std::size_t bus_index)>;

  /// `parts[i]` drives bus i of robot.bus_layout(), built on robot.part_for_bus() of it; the
  /// caller keeps those part models alive as long as the MultiBus. Throws std::invalid_argument
  /// when the parts do not match the layout (count, a null part) or the layout does not carry
  /// every module of the robot exactly once.
  MultiBus(const RobotModel& robot, std::vector<std::unique_ptr<ServoBus>> parts,
           MultiBusOptions options = {});
  /// The same, with the part models owned by the MultiBus: make_part is called once per bus of
  /// robot.bus_layout(), in order, on robot.part_for_bus() of it.
  MultiBus(const RobotModel& robot, const PartFactory& make_part, MultiBusOptions options = {});
  /// Waits for every worker to finish the cycle it is on (a part's cycle is bounded by its own
  /// reply timeouts) and joins them.
  ~MultiBus() override;
  MultiBus(const MultiBus&) = delete;
  MultiBus& operator=(const MultiBus&) = delete;

  /// Every part's scan, one after another; findings prefixed "bus 2 (/dev/ttyUSB1): " (the
  /// module numbers in their text are the whole robot's), ScanReport::servos in the whole
  /// robot's module order, servos expected and found summed.
  ScanReport open() override;
  BusResult configure() override;
  /// On: refused (nothing sent) unless every part is connected and idle; then part by part,
  /// stopping at the first that fails. When one fails, every servo that took torque in this call
  /// is switched off again (the servos that held before the call keep holding, as
  /// ControlLoop::let_go_after_failed_arming does) and the failing part's result is returned.
  /// Off: sent to every part, even when one fails; the result is the worst.
  BusResult set_torque(bool on) override;
  /// Refuses (Fault, nothing sent to any bus) goals that are not one finite number per module,
  /// and goals while a part is not connected.
  BusResult write_goals(std::span<const double> goal_deg) override;
  BusResult read_feedback(double now_s) override;
  /// Every part's cycle at once. A refused write (see write_goals()) still reads every part.
  CycleResult cycle(std::span<const double> goal_deg, double now_s) override;
  std::span<const ServoFeedback> feedback() const override { return feedback_; }
  BusResult reboot(std::size_t module) override;
  /// One reboot at a time over the whole robot.
  bool start_reboot(std::size_t module, double now_s, std::string& why) override;
  std::optional<BusResult> step_reboot(double now_s) override;
  std::optional<std::size_t> rebooting() const override { return rebooting_; }
  BusResult ping(std::size_t module, PingReply& reply) override;
  BusResult set_led(std::size_t module, bool on) override;
  BusResult set_servo_torque(std::size_t module, bool on) override;
  bool start_inspect(std::size_t module, double now_s, std::string& why) override;
  /// ServoDetails::module is the whole robot's.
  std::optional<BusResult> step_inspect(double now_s, ServoDetails& details) override;
  /// Every part; the result is the worst.
  BusResult set_bus_watchdog(double timeout_s) override;
  /// One try_reconnect() of every part that is not connected (each bounded). True once every
  /// part is connected; after a part was down, the parts that stayed up are switched to torque
  /// off first (one set_torque(false) each) and last_scan() is every part's latest scan merged.
  bool try_reconnect(double now_s) override;
  const ScanReport& last_scan() const override { return scan_; }
  /// Every part (waiting for a worker still on a late cycle).
  void close() override;
  /// Counters summed (timeouts include the deadline misses); connected only while every part is.
  BusHealth health() const override;
  /// Every part's, joined: "/dev/ttyUSB0 + /dev/ttyUSB1".
  std::string describe() const override;
  /// Every part's, prefixed by its bus; a part busy with a late cycle says so.
  std::string feedback_plan() const override;
  /// True only when every part is simulated.
  bool simulated() const override { return simulated_; }
  /// nullptr: a part's world is the body of that part's modules only, never the robot's.
  const WorldSample* world() const override { return nullptr; }

  std::size_t part_count() const { return parts_.size(); }
  /// Part cycles that missed MultiBusOptions::deadline_s (or were skipped, still busy).
  std::uint64_t deadline_misses() const { return deadline_misses_; }

 private:
  struct Part {
    std::unique_ptr<ServoBus> bus;
    std::vector<std::size_t> modules;  ///< the whole robot's index of each of its modules
    std::string name;                  ///< describe(), refreshed on the caller's thread
    BusHealth health;                  ///< as of its last call that ended
    std::vector<double> goals;         ///< this cycle's goals: the worker's input
    /// Its last cycle missed the deadline: nothing it reports is fresh until a cycle ends in time.
    bool late = false;
    bool down = false;  ///< found not connected since the robot was last whole
  };
  struct Worker;  // multi_bus.cpp
  enum class Job : std::uint8_t { Cycle, Write };
  struct Slot {
    std::size_t part = 0;
    std::size_t index = 0;  ///< the module's index in its part
  };

  MultiBus(const RobotModel& robot, MultiBusOptions options);
  void start(std::vector<std::unique_ptr<ServoBus>> parts, const RobotModel& robot);
  void run_worker(std::size_t p);

  /// The cycle machinery of cycle(), read_feedback() and write_goals().
  CycleResult run(Job job, std::span<const double> goal_deg, double now_s);
  void run_sequential(Job job, std::span<const double> goal_deg, double now_s, CycleResult& out);
  void run_parallel(Job job, std::span<const double> goal_deg, double now_s, CycleResult& out);
  /// Part `p`'s share of the robot's goals into its buffer (only while no worker uses it).
  void split_goals(std::size_t p, std::span<const double> goal_deg);
  /// Why goals cannot go out ("" when they can; allocates only when they cannot).
  std::string refuse_goals(std::span<const double> goal_deg) const;
  void merge_part(std::size_t p, Job job, CycleResult&& r, CycleResult& out);

  /// Whether part `p` is free for the caller's thread, waiting up to `wait_s` for a late cycle
  /// to end (always true in sequential mode). A late cycle that ended is collected on the way.
  bool idle(std::size_t p, double wait_s);
  /// Collects the late cycles that have ended (their health; their feedback is never applied).
  void collect_late();
  /// After a call on the caller's thread: part `p`'s health, name and feedback taken in.
  void refresh(std::size_t p);
  void copy_feedback(std::size_t p);
  void mark_late(std::size_t p);
  bool locate(std::size_t module, std::size_t& p, std::size_t& index) const;
  /// The robot's module of part `p`'s module `index`.
  std::optional<std::size_t> robot_module(std::size_t p, std::optional<std::size_t> index) const;
  /// `r` with its message prefixed by the bus and its module numbers made the robot's.
  BusResult tagged(std::size_t p, BusResult r) const;
  std::string prefix(std::size_t p) const;
  std::string robot_modules(std::size_t p, const std::string& text) const;
  BusResult busy(std::size_t p) const;
  /// The failed arming's way back: every servo of parts [0, upto] that did not hold before.
  void let_go(std::size_t upto, const std::vector<std::uint8_t>& held);
  ScanReport merge_scans(const std::vector<const ScanReport*>& reports) const;

  MultiBusOptions options_;
  std::vector<std::unique_ptr<RobotModel>> part_models_;  // before parts_: outlives them
  std::vector<BusSpec> layout_;
  std::vector<Part> parts_;
  std::vector<Slot> slot_;  ///< per module of the robot
  std::vector<ServoFeedback> feedback_;
  std::vector<std::uint32_t> missed_;  ///< per module, cycles its part missed the deadline
  std::uint64_t deadline_misses_ = 0;
  ScanReport scan_;
  bool simulated_ = false;
  std::optional<std::size_t> reboot_part_;
  std::optional<std::size_t> rebooting_;
  std::optional<std::size_t> inspect_part_;

  // Parallel mode: guarded by mutex_ (the Worker fields), the caller waits on done_.
  mutable std::mutex mutex_;
  std::condition_variable done_;
  std::vector<std::unique_ptr<Worker>> workers_;
};

}  // namespace snake
