// "A MultiBus cycle allocates nothing": its own code on the caller's thread and, in parallel mode,
// on its workers' threads (the parts' own cycles are the DynamixelBus tick test's business: the
// parts here are quiet fakes that allocate nothing).

#include <catch2/catch.hpp>

#include <atomic>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "counting_allocator.hpp"
#include "snake/bus/multi_bus.hpp"

using namespace snake;
using snake::testing::CountAllocations;

namespace {

/// A bus of `n` servos that allocates nothing per cycle. On a worker thread (count_worker) it
/// turns counting on for that thread for good at its first cycle, and notes at every cycle's
/// start how many allocations the thread has made since: MultiBus's worker code between two
/// cycles is then counted.
class QuietPart : public ServoBus {
 public:
  QuietPart(std::size_t n, bool count_worker)
      : feedback_(n), goals_(n, 0.0), count_worker_(count_worker) {}

  std::uint64_t worker_allocations() const { return worker_allocations_.load(); }
  std::span<const double> goals() const { return goals_; }

  ScanReport open() override {
    health_.connected = true;
    return {};
  }
  BusResult configure() override { return {}; }
  BusResult set_torque(bool) override { return {}; }
  BusResult write_goals(std::span<const double> goal_deg) override {
    note_worker();
    for (std::size_t i = 0; i < goals_.size() && i < goal_deg.size(); ++i) goals_[i] = goal_deg[i];
    ++health_.transactions;
    return {};
  }
  BusResult read_feedback(double now_s) override {
    note_worker();
    for (ServoFeedback& f : feedback_) {
      f.position_deg = now_s;
      f.last_ok_s = now_s;
      f.stale = false;
      f.ever_read = true;
    }
    ++health_.transactions;
    return {};
  }
  std::span<const ServoFeedback> feedback() const override { return feedback_; }
  BusResult reboot(std::size_t) override { return {}; }
  bool try_reconnect(double) override { return true; }
  void close() override {}
  BusHealth health() const override { return health_; }
  std::string describe() const override { return "quiet"; }
  bool simulated() const override { return true; }

 private:
  void note_worker() {
    if (!count_worker_) return;
    // Constructed once per thread (the worker's), counting from then on until the thread ends.
    thread_local CountAllocations counting;
    worker_allocations_.store(counting.count());
  }

  std::vector<ServoFeedback> feedback_;
  std::vector<double> goals_;
  BusHealth health_;
  bool count_worker_;
  std::atomic<std::uint64_t> worker_allocations_{0};
};

}  // namespace

TEST_CASE("A MultiBus cycle allocates nothing, on the caller's thread or on its workers",
          "[alloc][multi]") {
  const bool parallel = GENERATE(false, true);
  INFO("parallel " << parallel);
  RobotModel robot;
  robot.name = "two buses";
  for (int n = 0; n < 8; ++n) robot.modules.push_back(ModuleSpec{n % 4 + 1, 0.0, 1, -90.0, 90.0});
  BusSpec a, b;
  a.modules = {0, 1, 2, 3};
  b.modules = {4, 5, 6, 7};
  robot.buses = {a, b};
  std::vector<QuietPart*> quiet;
  std::vector<std::unique_ptr<ServoBus>> parts;
  for (int p = 0; p < 2; ++p) {
    auto part = std::make_unique<QuietPart>(4, parallel);
    quiet.push_back(part.get());
    parts.push_back(std::move(part));
  }
  MultiBusOptions options;
  options.parallel = parallel;
  options.deadline_s = 10.0;  // never reached: a miss is not what is measured here
  MultiBus bus(robot, std::move(parts), options);
  bus.open();

  std::vector<double> goals(8);
  double t = 0.0;
  const auto one_tick = [&] {
    t += 0.01;
    for (std::size_t m = 0; m < goals.size(); ++m) goals[m] = t + static_cast<double>(m);
    const CycleResult r = bus.cycle(goals, t);
    const BusResult read = bus.read_feedback(t);
    const BusResult write = bus.write_goals(goals);
    return r.read.ok() && r.write && r.write->ok() && read.ok() && write.ok();
  };
  for (int i = 0; i < 50; ++i) REQUIRE(one_tick());  // warm-up: first use may size things
  const std::uint64_t worker0 = quiet[0]->worker_allocations();
  const std::uint64_t worker1 = quiet[1]->worker_allocations();

  std::uint64_t caller = 0;
  bool all_ok = true;
  for (int i = 0; i < 500; ++i) {
    CountAllocations counting;
    all_ok = one_tick() && all_ok;
    caller += counting.count();
  }
  CHECK(all_ok);
  CHECK(caller == 0);
  CHECK(quiet[0]->worker_allocations() - worker0 == 0);
  CHECK(quiet[1]->worker_allocations() - worker1 == 0);
  // It really ran: the goals reached each part, the feedback is this tick's.
  CHECK(quiet[1]->goals()[3] == goals[7]);
  CHECK(quiet[0]->goals()[0] == goals[0]);
  for (const ServoFeedback& f : bus.feedback()) CHECK(f.last_ok_s == t);
}
