// "A tick allocates nothing" and "sampling allocates nothing" as assertions: this executable
// replaces the global allocator with a counting one (counting_allocator.cpp) and counts what the
// calling thread allocates inside the code under test. Ticks are driven with a virtual clock.

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <new>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <unistd.h>

#include "../temp_dir.hpp"
#include "counting_allocator.hpp"
#include "snake/bus/dynamixel_bus.hpp"
#include "snake/bus/transport.hpp"
#include "snake/config/gait_loader.hpp"
#include "snake/config/robot_loader.hpp"
#include "snake/control/control_loop.hpp"
#include "snake/control/recorder.hpp"
#include "snake/gait/gait_sampler.hpp"
#include "snake/gait/wave_phase.hpp"
#include "snake/sim/servo_chain.hpp"
#include "snake/sim/sim_bus.hpp"

using namespace snake;
using snake::testing::CountAllocations;
using test::TempDir;

namespace {

/// Keeps allocations observable: the compiler may not drop a new whose pointer lands here.
void* volatile g_sink = nullptr;

RobotModel snake16() {
  Loaded<RobotModel> loaded =
      load_robot_file(std::string(SNAKE_SOURCE_DIR) + "/robots/snake16.toml");
  REQUIRE(loaded.ok());
  return *loaded.value;
}

std::vector<GaitSpec> shipped_gaits() {
  Loaded<GaitLibrary> library = load_gait_dir(std::string(SNAKE_SOURCE_DIR) + "/gaits");
  REQUIRE(library.ok());
  REQUIRE_FALSE(library.value->gaits.empty());
  return library.value->gaits;
}

Command command(ActionId id, std::string_view text = {}, double value = 0.0) {
  Command c;
  c.action = id;
  c.set_text(text);
  c.value = value;
  return c;
}

/// A fresh directory for the flight recorder, removed afterwards.

/// The dry run's wire with the simulated servos taken out of the count: SimBus's loopback (bytes
/// to a SimulatedServoChain on a virtual clock), but every call into the chain runs with
/// counting paused. The simulator allocates as it likes (it stands in for hardware, which
/// the console does not run); everything on the console's side of the wire, the Dynamixel codec
/// included, is counted.
class UncountedServos : public Transport {
 public:
  UncountedServos(sim::SimulatedServoChain& chain, double& now_s) : chain_(chain), now_s_(now_s) {
    pending_.reserve(4096);
  }

  TransportStatus write(std::span<const std::uint8_t> bytes) override {
    snake::testing::PauseCounting paused;
    now_s_ += chain_.wire_time_s(bytes.size());
    chain_.feed(bytes, now_s_);
    return TransportStatus::Ok;
  }
  TransportStatus read(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout,
                       std::size_t& received) override {
    snake::testing::PauseCounting paused;
    received = 0;
    if (pending_.empty()) {
      const double deadline = now_s_ + static_cast<double>(timeout.count()) * 1e-6;
      const std::optional<double> next = chain_.next_ready_s();
      if (!next || *next > deadline) {
        now_s_ = deadline;
        return TransportStatus::Timeout;
      }
      now_s_ = std::max(now_s_, *next);
      chain_.pop_ready(now_s_, pending_);
    }
    received = std::min(buffer.size(), pending_.size());
    std::copy_n(pending_.begin(), received, buffer.begin());
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(received));
    return TransportStatus::Ok;
  }
  void discard_input() override {
    snake::testing::PauseCounting paused;
    pending_.clear();
    chain_.pop_ready(now_s_, pending_);
    pending_.clear();
  }
  int baud() const override { return chain_.baud_bps(); }
  std::string describe() const override { return "simulated bus, uncounted"; }

 private:
  sim::SimulatedServoChain& chain_;
  double& now_s_;
  std::vector<std::uint8_t> pending_;
};

/// The dry run as the console wires it: snake16's servos simulated behind the real Dynamixel
/// code path (as SimBus builds it, with UncountedServos for its loopback), the shipped gaits and
/// a recorder (flight recorder, no CSV) with its writer thread running. A 100 Hz virtual clock.
struct DryRun {
  static constexpr double kPeriod = 0.01;
  RobotModel robot = snake16();
  double wire_now_s = 0.0;
  sim::SimulatedServoChain chain{SimBus::chain_config(robot, SimBusOptions{})};
  DynamixelBus bus{robot,
                   [this](std::string&) -> std::unique_ptr<Transport> {
                     return std::make_unique<UncountedServos>(chain, wire_now_s);
                   },
                   [this] { return wire_now_s; }};
  ControlLoop loop{robot, shipped_gaits(), bus};
  TempDir dir;
  std::unique_ptr<Recorder> recorder;
  double t = 0.0;
  std::uint64_t tick_allocations = 0;
  std::uint64_t submit_allocations = 0;

  DryRun() {
    RecorderConfig rc;
    rc.modules = robot.modules.size();
    rc.flight_dir = dir.path.string();
    for (std::size_t g = 0; g < loop.gaits().size(); ++g) {
      rc.gait_names.push_back(loop.gaits()[g].name);
      rc.param_names.push_back(loop.param_paths(g));
    }
    std::string error;
    recorder = Recorder::open(rc, error);
    INFO(error);
    REQUIRE(recorder);
    loop.set_recorder(recorder.get());
    loop.start(t);
  }
  ~DryRun() { recorder->close(); }

  void tick(int n = 1) {
    for (int i = 0; i < n; ++i) {
      t += kPeriod;
      // As SimBus does: the tick's time leads, the wire time of its transactions adds to it.
      wire_now_s = std::max(wire_now_s, t);
      CountAllocations counting;
      loop.tick(t, kPeriod);
      tick_allocations += counting.count();
    }
  }
  bool submit(const Command& c) {
    CountAllocations counting;
    const bool queued = loop.submit(c);
    submit_allocations += counting.count();
    return queued;
  }
};

/// Live edits an operator makes while a gait runs: every gait parameter nudged up and down and
/// set, speed, steering, reversing and a recording mark.
std::vector<Command> live_edits(const std::vector<std::string>& params) {
  std::vector<Command> edits;
  for (const std::string& p : params) {
    edits.push_back(command(ActionId::GaitIncrease, p));
    edits.push_back(command(ActionId::GaitDecrease, p));
  }
  edits.push_back(command(ActionId::GaitSet, "lateral.amplitude_deg", 30.0));
  edits.push_back(command(ActionId::GaitFaster));
  edits.push_back(command(ActionId::SteerLeft));
  edits.push_back(command(ActionId::GaitReverse));
  edits.push_back(command(ActionId::RecordMark, "alloc test"));
  edits.push_back(command(ActionId::SteerCenter));
  edits.push_back(command(ActionId::GaitSlower));
  edits.push_back(command(ActionId::GaitReverse));
  edits.push_back(command(ActionId::GaitSet, "lateral.amplitude_deg", 25.0));
  return edits;
}

/// Ticks `ticks` times, submitting the edits in turn every few ticks.
void run_with_edits(DryRun& run, const std::vector<Command>& edits, int ticks) {
  std::size_t next = 0;
  for (int i = 0; i < ticks; ++i) {
    if (i % 3 == 0) {
      REQUIRE(run.submit(edits[next]));
      next = (next + 1) % edits.size();
    }
    run.tick();
  }
}

}  // namespace

TEST_CASE("The counting allocator counts every kind of operator new", "[alloc]") {
  // Without this the tests below could pass with a counter that counts nothing.
  CountAllocations counting;
  g_sink = new int(1);
  delete static_cast<int*>(g_sink);
  g_sink = new int[4];
  delete[] static_cast<int*>(g_sink);
  g_sink = new (std::nothrow) int(2);
  delete static_cast<int*>(g_sink);
  g_sink = new (std::nothrow) int[4];
  delete[] static_cast<int*>(g_sink);
  struct alignas(64) Wide {
    char bytes[64];
  };
  g_sink = new Wide;
  delete static_cast<Wide*>(g_sink);
  g_sink = new Wide[2];
  delete[] static_cast<Wide*>(g_sink);
  g_sink = new (std::nothrow) Wide;
  delete static_cast<Wide*>(g_sink);
  g_sink = new (std::nothrow) Wide[2];
  delete[] static_cast<Wide*>(g_sink);
  std::vector<double> v(100);
  g_sink = v.data();
  const std::uint64_t n = counting.count();
  CHECK(n == 9);
}

TEST_CASE("Only the counting thread's allocations inside the scope are counted", "[alloc]") {
  g_sink = new int(1);
  delete static_cast<int*>(g_sink);
  std::uint64_t inside = 0;
  {
    CountAllocations counting;
    inside = counting.count();
  }
  CHECK(inside == 0);
}

TEST_CASE("A control tick on the dry run allocates nothing, live edits included", "[alloc]") {
  DryRun run;
  const std::vector<Command> edits = live_edits(run.loop.param_paths(0));
  REQUIRE(run.submit(command(ActionId::MotionArm)));
  run.tick();
  REQUIRE(run.loop.state() == MotionState::Armed);
  REQUIRE(run.submit(command(ActionId::MotionStart)));
  run.tick();
  REQUIRE(run.loop.state() == MotionState::Running);
  // Warm-up: the blend into the gait and one round of every edit (first use may size things).
  run_with_edits(run, edits, 300);
  run.tick_allocations = run.submit_allocations = 0;

  run_with_edits(run, edits, 500);
  CHECK(run.tick_allocations == 0);
  CHECK(run.submit_allocations == 0);
  // It really ran the gait and took the edits: still Running, without a fault.
  CHECK(run.loop.state() == MotionState::Running);
  CHECK(run.loop.ticks() >= 802);
}

TEST_CASE("A stop and a restart on the dry run allocate nothing in the tick", "[alloc]") {
  DryRun run;
  REQUIRE(run.submit(command(ActionId::MotionArm)));
  REQUIRE(run.submit(command(ActionId::MotionStart)));
  run.tick(200);
  REQUIRE(run.loop.state() == MotionState::Running);
  // Warm-up round of the same sequence.
  for (int round = 0; round < 2; ++round) {
    run.tick_allocations = 0;
    REQUIRE(run.submit(command(ActionId::MotionStop)));
    run.tick(100);
    REQUIRE(run.loop.state() == MotionState::Armed);
    REQUIRE(run.submit(command(ActionId::MotionStart)));
    run.tick(100);
    REQUIRE(run.loop.state() == MotionState::Running);
  }
  CHECK(run.tick_allocations == 0);
}

TEST_CASE("Sampling every shipped gait allocates nothing", "[alloc][gait]") {
  const RobotModel robot = snake16();
  const std::vector<GaitSpec> gaits = shipped_gaits();
  const GaitSampler sampler(robot);
  GaitFrame frame(robot.modules.size());
  std::uint64_t allocations = 0;
  double sum = 0.0;
  for (const GaitSpec& gait : gaits) {
    WavePhase phase;
    phase.reset(gait);  // sizing the phases may allocate: outside the tick
    for (int i = 0; i < 200; ++i) {
      CountAllocations counting;
      phase.advance(gait, 0.013);
      sampler.sample(gait, phase, i % 2 == 0 ? Orientation::Upright : Orientation::OnSide, frame,
                     0.5 + 0.0025 * i);
      allocations += counting.count();
      sum += frame.desired_deg.front() + frame.desired_deg.back();
    }
  }
  CHECK(allocations == 0);
  // The frames were really computed (not all zero).
  CHECK(sum != 0.0);
}
