// MultiBus in parallel mode against a part that never finishes in time: the deadline makes it a
// silent bus, and its late result is never applied to a later cycle.

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "bus_wire.hpp"
#include "snake/bus/multi_bus.hpp"

using namespace snake;

namespace {

/// A bus of `n` servos whose read blocks while held: readings are position = 10 * now_s, stamped
/// now_s.
class LatchedPart : public ServoBus {
 public:
  explicit LatchedPart(std::size_t n) : feedback_(n) {}

  void hold() {
    std::lock_guard<std::mutex> lock(mutex_);
    held_ = true;
  }
  void release() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      held_ = false;
    }
    cv_.notify_all();
  }
  int reads() const { return reads_.load(); }
  /// The goals of the latest write (read once the part is idle).
  const std::vector<double>& written() const { return written_; }

  ScanReport open() override {
    health_.connected = true;
    return {};
  }
  BusResult configure() override { return {}; }
  BusResult set_torque(bool) override { return {}; }
  BusResult write_goals(std::span<const double> goal_deg) override {
    wait_while_held();
    // Read only now, as a SYNC_WRITE encodes them: the goals it was given must still be there.
    written_.assign(goal_deg.begin(), goal_deg.end());
    return {};
  }
  BusResult read_feedback(double now_s) override {
    wait_while_held();
    for (ServoFeedback& f : feedback_) {
      f.position_deg = 10.0 * now_s;
      f.last_ok_s = now_s;
      f.stale = false;
      f.ever_read = true;
    }
    ++health_.transactions;
    reads_.fetch_add(1);
    return {};
  }
  std::span<const ServoFeedback> feedback() const override { return feedback_; }
  BusResult reboot(std::size_t) override { return {}; }
  bool try_reconnect(double) override { return true; }
  void close() override {}
  BusHealth health() const override { return health_; }
  std::string describe() const override { return "latched"; }
  bool simulated() const override { return true; }

 private:
  void wait_while_held() {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [this] { return !held_; });
  }

  std::vector<ServoFeedback> feedback_;
  std::vector<double> written_;
  BusHealth health_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool held_ = false;
  std::atomic<int> reads_{0};
};

/// Lets a held part go when the test ends, before the MultiBus (declared earlier) joins it.
struct Release {
  LatchedPart* part;
  ~Release() { part->release(); }
};

}  // namespace

TEST_CASE("A bus that misses the deadline is a silent bus and its late reading is never fresh",
          "[bus][multi]") {
  RobotModel robot = bus_test::robot(4);
  BusSpec a, b;
  a.modules = {0, 1};
  b.modules = {2, 3};
  robot.buses = {a, b};
  auto pa = std::make_unique<LatchedPart>(2);
  auto pb = std::make_unique<LatchedPart>(2);
  LatchedPart* quick = pa.get();
  LatchedPart* late = pb.get();
  std::vector<std::unique_ptr<ServoBus>> parts;
  parts.push_back(std::move(pa));
  parts.push_back(std::move(pb));
  MultiBusOptions o;
  o.parallel = true;
  o.deadline_s = 2.0;  // generous: a part that is let go is never near it
  MultiBus bus(robot, std::move(parts), o);
  Release release_late{late};
  Release release_quick{quick};
  bus.open();

  REQUIRE(bus.read_feedback(1.0).ok());
  for (const ServoFeedback& f : bus.feedback()) CHECK(f.last_ok_s == 1.0);

  // The cycle of 2.0: bus B never answers in time.
  late->hold();
  const CycleResult second = bus.cycle(std::vector<double>(4, 2.0), 2.0);
  CHECK(second.read.status == BusStatus::Partial);
  REQUIRE(second.write);
  CHECK(second.write->ok());  // a late write is on its way, as one to a silent servo
  CHECK(bus.feedback()[0].last_ok_s == 2.0);
  CHECK(bus.feedback()[2].stale);

  // The cycle of 3.0: B is still on the cycle of 2.0 and ends it while the cycle of 3.0 waits
  // for bus A; that late reading must not count for 3.0.
  quick->hold();
  std::thread helper([&] {
    late->release();
    for (int i = 0; i < 1000 && late->reads() < 2; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // B's worker ends its job
    quick->release();
  });
  const CycleResult third = bus.cycle(std::vector<double>(4, 3.0), 3.0);
  helper.join();
  REQUIRE(late->reads() == 2);
  CHECK(third.read.status == BusStatus::Partial);
  // B wrote the goals of its own cycle: the next cycle's never touched them under it.
  CHECK(late->written() == std::vector<double>(2, 2.0));
  CHECK(quick->written() == std::vector<double>(2, 3.0));
  for (std::size_t m = 0; m < 2; ++m) {
    CHECK_FALSE(bus.feedback()[m].stale);
    CHECK(bus.feedback()[m].last_ok_s == 3.0);
  }
  for (std::size_t m = 2; m < 4; ++m) {
    const ServoFeedback& f = bus.feedback()[m];
    CHECK(f.stale);
    CHECK(f.last_ok_s == 1.0);  // the last good values, kept
    CHECK(f.position_deg == 10.0);
    CHECK(f.timeouts == 2);
  }
  CHECK(bus.deadline_misses() == 2);
  CHECK(bus.health().timeouts >= 2);
  CHECK(bus.health().connected);  // slow is not unplugged

  // From then on B is read in its own cycles again.
  bool fresh = false;
  for (int i = 4; i < 100 && !fresh; ++i) {
    const double now = static_cast<double>(i);
    bus.read_feedback(now);
    for (std::size_t m = 2; m < 4; ++m) {
      const ServoFeedback& f = bus.feedback()[m];
      // Either still stale, or this cycle's own reading: never the late one of 2.0 as fresh.
      if (!f.stale) {
        CHECK(f.last_ok_s == now);
        CHECK(f.position_deg == 10.0 * now);
        fresh = true;
      }
    }
  }
  CHECK(fresh);
  for (std::size_t m = 2; m < 4; ++m) CHECK(bus.feedback()[m].timeouts >= 2);
}
