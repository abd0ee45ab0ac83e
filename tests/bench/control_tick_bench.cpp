// Cost of one control tick, and the rate and jitter the real loop achieves.
//
// Part 1, tick cost: robots of 16, 64 and 256 modules Running the shipped sidewinding gait (armed,
// started, blended in), ticked directly with a virtual clock at 100 Hz as the tests do, with a
// recorder attached as the console has (flight recorder, no CSV). Two buses: SimBus (the dry run:
// the whole Dynamixel codec plus the simulated servos, which is most of the cost) and NullBus, a
// trivial in-bench bus that returns fresh feedback at once, so that what remains is the tick's
// own work: supervisor, gait, limiter, snapshot and the recorder hand-off. Prints nanoseconds per
// tick (best of 5 runs) and the operator new calls the control thread made during the measured
// ticks (a tick should make none); SimBus's are attributed (simulator or not) from call stacks
// over a few more ticks. SimBus needs distinct ids (at most 253 servos) and goals that fit one
// SYNC_WRITE: larger robots print n/a with the reason. scripts/bench adds instructions per tick
// from callgrind (--callgrind mode).
//
// Part 2, real time: ControlLoop::run() on its own thread (sleep_until a fixed deadline) against
// a 16-module SimBus running sidewinding, at 100, 250 and 500 Hz for a few seconds each; prints
// the achieved rate (ticks / time between two snapshots read as the UI reads them), the loop's
// own measured_rate_hz, the lateness of tick starts after their deadlines (the snapshot's jitter
// p50/p99/max, over its last 512 ticks) and overruns (ticks starting more than a period late).
// SimBus never waits for its wire, so this is the host's timing, not the bus's.
//
// Usage: control_tick_bench [TICKS [SECONDS [MODULES...]]]
//          TICKS per run at most (default 2000), SECONDS per rate in part 2 (default 3; 0 skips)
//        control_tick_bench --callgrind sim|null MODULES TICKS
//          one run of TICKS ticks after the warm-up, single-threaded; scripts/bench takes the
//          difference of two tick counts, so that start-up and warm-up cancel.
// CONTROL_TICK_BENCH_TRACE=N prints the call stacks of the first N allocations made in a tick
// outside the simulator (names need the exported symbols this target is linked with).

#include <dlfcn.h>
#include <execinfo.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <new>
#include <string>
#include <thread>
#include <vector>

#include "snake/config/gait_loader.hpp"
#include "snake/control/control_loop.hpp"
#include "snake/control/recorder.hpp"
#include "snake/sim/sim_bus.hpp"

// ---- Counting allocator: counts operator new calls made by a thread that has counting on ----

namespace {
thread_local bool t_counting = false;
std::atomic<std::uint64_t> g_allocations{0};
/// Attribution pass: allocations with a simulator frame (snake::sim, SimBus's loopback) on the
/// stack are the dry run's own, the others the console's (the Dynamixel codec included).
bool g_attribute = false;
std::uint64_t g_simulator_allocations = 0;
std::atomic<long> g_traces_left{0};

bool in_simulator(void* const* frames, int n) {
  for (int i = 0; i < n; ++i) {
    Dl_info info;
    if (dladdr(frames[i], &info) == 0 || info.dli_sname == nullptr) continue;
    if (std::strstr(info.dli_sname, "5snake3sim") != nullptr ||
        std::strstr(info.dli_sname, "SimBus8Loopback") != nullptr) {
      return true;
    }
  }
  return false;
}

void count_allocation() {
  if (!t_counting) return;
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (!g_attribute) return;
  t_counting = false;  // backtrace() itself may allocate the first time
  void* frames[48];
  const int n = backtrace(frames, 48);
  const bool simulator = in_simulator(frames, n);
  if (simulator) ++g_simulator_allocations;
  if (!simulator && g_traces_left.fetch_sub(1, std::memory_order_relaxed) > 0) {
    static const char kHeader[] = "-- allocation in a tick, outside the simulator:\n";
    (void)!write(2, kHeader, sizeof kHeader - 1);
    backtrace_symbols_fd(frames, n, 2);
  }
  t_counting = true;
}

void* allocate(std::size_t size) {
  count_allocation();
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

void* allocate_aligned(std::size_t size, std::align_val_t align) {
  count_allocation();
  const auto a = static_cast<std::size_t>(align);
  if (void* p = std::aligned_alloc(a, (std::max<std::size_t>(size, 1) + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t size) {
  return allocate(size);
}
void* operator new[](std::size_t size) {
  return allocate(size);
}
// The nothrow variants too: left to the runtime (ASan's, under -DSNAKE_SANITIZE=ON) they would
// hand out memory that the delete below frees with free(), which ASan reports as a mismatch.
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return allocate(size);
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return allocate(size);
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}
void* operator new(std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  try {
    return allocate_aligned(size, a);
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  try {
    return allocate_aligned(size, a);
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}
void* operator new(std::size_t size, std::align_val_t a) {
  return allocate_aligned(size, a);
}
void* operator new[](std::size_t size, std::align_val_t a) {
  return allocate_aligned(size, a);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}

using namespace snake;
using Clock = std::chrono::steady_clock;

namespace {

constexpr double kTickPeriodS = 0.01;  ///< virtual clock of part 1: LoopConfig's default 100 Hz
constexpr int kRuns = 5;
constexpr double kRunBudgetS = 0.1;  ///< a run is shortened to about this (large SimBus robots)
constexpr int kAttributedTicks = 20;
constexpr double kBlendS = 0.1;

/// Servos that follow their goals exactly and answer at once: no codec, no wire, no physics.
class NullBus : public ServoBus {
 public:
  explicit NullBus(std::size_t modules) : feedback_(modules) {
    for (ServoFeedback& f : feedback_) {
      f.voltage_v = 12.0;
      f.temperature_c = 35.0;
      f.current_ma = 100.0;
    }
  }
  ScanReport open() override {
    ScanReport r;
    r.servos_expected = r.servos_found = feedback_.size();
    health_.connected = true;
    return r;
  }
  BusResult configure() override { return BusResult::success(); }
  BusResult set_torque(bool) override { return BusResult::success(); }
  BusResult write_goals(std::span<const double> goal_deg) override {
    const std::size_t n = std::min(goal_deg.size(), feedback_.size());
    for (std::size_t m = 0; m < n; ++m) feedback_[m].position_deg = goal_deg[m];
    ++health_.transactions;
    return BusResult::success();
  }
  BusResult read_feedback(double now_s) override {
    for (ServoFeedback& f : feedback_) {
      f.stale = false;
      f.ever_read = true;
      f.last_ok_s = now_s;
    }
    ++health_.transactions;
    ++health_.replies;
    return BusResult::success();
  }
  std::span<const ServoFeedback> feedback() const override { return feedback_; }
  BusResult reboot(std::size_t) override { return BusResult::success(); }
  bool try_reconnect(double) override { return true; }
  void close() override { health_.connected = false; }
  BusHealth health() const override { return health_; }
  std::string describe() const override { return "null bus"; }
  bool simulated() const override { return true; }

 private:
  std::vector<ServoFeedback> feedback_;
  BusHealth health_;
};

RobotModel robot_of(std::size_t modules) {
  RobotModel robot;
  robot.name = "bench";
  for (std::size_t n = 0; n < modules; ++n) {
    // Servo ids 1..252; a robot beyond that repeats them (which only NullBus tolerates).
    robot.modules.push_back(ModuleSpec{static_cast<int>(n % 252) + 1, 0.0, 1, -90.0, 90.0});
  }
  return robot;
}

std::vector<GaitSpec> shipped_gaits() {
  const Loaded<GaitLibrary> library = load_gait_dir(SNAKE_SOURCE_DIR "/gaits");
  if (!library.ok()) {
    std::fprintf(stderr, "control_tick_bench: cannot load " SNAKE_SOURCE_DIR "/gaits\n");
    std::exit(1);
  }
  std::vector<GaitSpec> gaits = library.value->gaits;
  // A short blend into the gait (the file says 1.5 s) spares callgrind ~150 warm-up ticks; the
  // Running ticks measured afterwards are the same.
  for (GaitSpec& g : gaits) g.transition_s = kBlendS;
  return gaits;
}

Command command(ActionId id) {
  Command c;
  c.action = id;
  return c;
}

/// Where the flight recorder would write (only on a fault or a stop); removed at the end.
struct TempDir {
  std::string path;
  TempDir() {
    std::string pattern = std::filesystem::temp_directory_path() / "control_tick_bench.XXXXXX";
    if (mkdtemp(pattern.data()) == nullptr) {
      std::perror("control_tick_bench: mkdtemp");
      std::exit(1);
    }
    path = pattern;
  }
  ~TempDir() { remove(); }
  void remove() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

/// A loop wired as the console wires it: the shipped gaits and a recorder (flight recorder only,
/// no CSV). `capacity` is the recorder's hand-off ring; `writer` whether its thread runs.
struct Rig {
  RobotModel robot;
  std::unique_ptr<ServoBus> bus;
  std::unique_ptr<ControlLoop> loop;
  std::unique_ptr<Recorder> recorder;
  double t = 0.0;
  std::string failure;  ///< why run_sidewinding() did not get there

  Rig(std::size_t modules, bool sim, const std::vector<GaitSpec>& gaits, const TempDir& dir,
      std::size_t capacity, bool writer, LoopConfig config = {})
      : robot(robot_of(modules)) {
    if (sim) {
      bus = std::make_unique<SimBus>(robot);
    } else {
      bus = std::make_unique<NullBus>(modules);
    }
    loop = std::make_unique<ControlLoop>(robot, gaits, *bus, config);
    RecorderConfig rc;
    rc.modules = modules;
    rc.flight_dir = dir.path;
    rc.capacity_ticks = capacity;
    rc.start_writer = writer;
    for (std::size_t g = 0; g < loop->gaits().size(); ++g) {
      rc.gait_names.push_back(loop->gaits()[g].name);
      rc.param_names.push_back(loop->param_paths(g));
    }
    std::string error;
    recorder = Recorder::open(rc, error);
    if (!recorder) {
      std::fprintf(stderr, "control_tick_bench: %s\n", error.c_str());
      std::exit(1);
    }
    loop->set_recorder(recorder.get());
  }
  ~Rig() {
    if (recorder) recorder->close();
  }

  void tick() {
    t += kTickPeriodS;
    loop->tick(t, kTickPeriodS);
  }

  /// Arms, starts sidewinding and ticks until the blend into the gait is over; returns the mean
  /// seconds per tick of the blend, or a negative value when the robot did not get there.
  double run_sidewinding() {
    loop->start(t);
    loop->submit(command(ActionId::MotionArm));
    tick();
    if (loop->state() != MotionState::Armed) {
      failure = why_not();
      return -1.0;
    }
    loop->submit(command(ActionId::MotionStart));
    tick();
    const auto start = Clock::now();
    int ticks = 0;
    for (; ticks < 1000 && loop->last_snapshot().blending; ++ticks) tick();
    for (int i = 0; i < 10; ++i, ++ticks) tick();
    const double per_tick = std::chrono::duration<double>(Clock::now() - start).count() / ticks;
    if (!running()) failure = why_not();
    return running() ? per_tick : -1.0;
  }
  bool running() const {
    const LoopSnapshot& s = loop->last_snapshot();
    return loop->state() == MotionState::Running && !s.blending &&
           loop->gaits()[s.gait].name == "sidewinding";
  }
  /// The state and the newest warning or fault event.
  std::string why_not() const {
    std::string why = motion_state_name(loop->state());
    if (!loop->reason().empty()) why += " (" + std::string(loop->reason()) + ")";
    const LoopSnapshot& s = loop->last_snapshot();
    for (auto e = s.events.rbegin(); e != s.events.rend(); ++e) {
      if (e->kind == EventKind::Warning || e->kind == EventKind::Fault) {
        why += ": " + std::string(e->text_view());
        break;
      }
    }
    return why;
  }
  /// Lets the recorder's writer take every tick handed over so far (not timed).
  void drain() const {
    while (recorder->ticks_written() < loop->ticks()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
};

struct TickCost {
  bool ok = false;
  std::string why;
  double ns = 0.0;
  long ticks_per_run = 0;
  std::uint64_t allocations = 0;             ///< during all measured ticks
  double attributed_console_per_tick = 0.0;  ///< allocations outside the simulator, per tick
  double attributed_sim_per_tick = 0.0;
  // SimBus only: what each measured tick did on the (virtual) wire.
  double transactions_per_tick = 0.0, timeouts_per_tick = 0.0;
  double bus_ms_per_tick = 0.0;  ///< virtual wire time a tick spends in its transactions
  double wire_limit_ms = 0.0;
};

TickCost tick_cost(std::size_t modules, bool sim, long ticks, const std::vector<GaitSpec>& gaits,
                   const TempDir& dir) {
  TickCost cost;
  // The writer runs, as in the console; the ring holds a whole run, drained between runs.
  Rig rig(modules, sim, gaits, dir, static_cast<std::size_t>(ticks) + 1100, /*writer=*/true);
  const double warm_s = rig.run_sidewinding();
  if (warm_s < 0.0) {
    cost.why = rig.failure;
    return cost;
  }
  cost.ticks_per_run = std::clamp(static_cast<long>(kRunBudgetS / warm_s), 20L, ticks);
  const BusHealth health_before = rig.bus->health();
  double best = 1e300;
  const std::uint64_t before = g_allocations.load();
  for (int run = 0; run < kRuns; ++run) {
    rig.drain();
    t_counting = true;
    const auto start = Clock::now();
    for (long i = 0; i < cost.ticks_per_run; ++i) rig.tick();
    const auto end = Clock::now();
    t_counting = false;
    best = std::min(best, std::chrono::duration<double, std::nano>(end - start).count() /
                              static_cast<double>(cost.ticks_per_run));
  }
  cost.allocations = g_allocations.load() - before;
  cost.ns = best;
  const double measured = static_cast<double>(cost.ticks_per_run * kRuns);
  if (sim) {
    const BusHealth h = rig.bus->health();
    SimBus& bus = static_cast<SimBus&>(*rig.bus);
    cost.transactions_per_tick =
        static_cast<double>(h.transactions - health_before.transactions) / measured;
    cost.timeouts_per_tick = static_cast<double>(h.timeouts - health_before.timeouts) / measured;
    // Wire time in a tick: SimBus's virtual clock starts each tick at the tick's time (or where
    // the previous tick's wire time left it, when that is later) and adds the wire time.
    double wire_s = 0.0;
    for (int i = 0; i < kAttributedTicks; ++i) {
      const double from = std::max(bus.now_s(), rig.t + kTickPeriodS);
      rig.tick();
      wire_s += bus.now_s() - from;
    }
    cost.bus_ms_per_tick = wire_s * 1e3 / kAttributedTicks;
    cost.wire_limit_ms = bus.dynamixel().wire_time_per_cycle_s() * 1e3;
  }
  if (cost.allocations > 0) {
    // Where they come from: a few more ticks with a call stack per allocation.
    rig.drain();
    const std::uint64_t all_before = g_allocations.load();
    g_simulator_allocations = 0;
    g_attribute = t_counting = true;
    for (int i = 0; i < kAttributedTicks; ++i) rig.tick();
    g_attribute = t_counting = false;
    const auto all = static_cast<double>(g_allocations.load() - all_before);
    const auto simulator = static_cast<double>(g_simulator_allocations);
    cost.attributed_sim_per_tick = simulator / kAttributedTicks;
    cost.attributed_console_per_tick = (all - simulator) / kAttributedTicks;
  }
  rig.drain();
  cost.ok = rig.running() && rig.recorder->dropped() == 0;
  if (!cost.ok) cost.why = "not Running after the measurement: " + rig.why_not();
  return cost;
}

struct RealTime {
  double target_hz = 0.0;
  double achieved_hz = 0.0;
  double loop_rate_hz = 0.0;
  double p50_s = 0.0, p99_s = 0.0, max_s = 0.0;
  std::uint64_t overruns = 0;
  std::string state;
};

RealTime real_time(double rate_hz, double seconds, const std::vector<GaitSpec>& gaits,
                   const TempDir& dir) {
  LoopConfig config;
  config.rate_hz = rate_hz;
  Rig rig(16, /*sim=*/true, gaits, dir, 8192, /*writer=*/true, config);
  ControlLoop& loop = *rig.loop;
  loop.start(0.0);
  loop.set_script({{0.0, command(ActionId::MotionArm)}, {0.0, command(ActionId::MotionStart)}});
  std::atomic<bool> keep_going{true};
  std::thread control([&] { loop.run(keep_going); });

  // The UI side: the newest snapshot through the latest-value hand-off, as the console reads it.
  // The achieved rate counts ticks between a snapshot after the start and the last one.
  auto latest = [&](double after_s) {
    std::this_thread::sleep_for(std::chrono::duration<double>(after_s));
    LatestValue<LoopSnapshot>& snapshots = loop.snapshots();
    while (!snapshots.refresh()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return snapshots.front();
  };
  const double warm_s = std::min(1.0, seconds / 3.0);
  const LoopSnapshot first = latest(warm_s);
  const LoopSnapshot last = latest(seconds - warm_s);
  loop.request_quit();
  control.join();

  RealTime r;
  r.target_hz = rate_hz;
  r.achieved_hz = static_cast<double>(last.tick - first.tick) / (last.t_s - first.t_s);
  r.loop_rate_hz = last.measured_rate_hz;
  r.p50_s = last.jitter_p50_s;
  r.p99_s = last.jitter_p99_s;
  r.max_s = last.jitter_max_s;
  r.overruns = last.overruns;
  r.state = motion_state_name(last.state);
  return r;
}

/// One case, one run, nothing else running: the recorder's writer is not started (its ring
/// holds every tick) and the process ends without draining it, so that callgrind's total is
/// start-up + warm-up + TICKS ticks, and the difference of two TICKS is the ticks alone.
int callgrind_mode(int argc, char** argv, const std::vector<GaitSpec>& gaits, TempDir& dir) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: control_tick_bench --callgrind sim|null MODULES TICKS\n");
    return 2;
  }
  const bool sim = std::strcmp(argv[2], "sim") == 0;
  const auto modules = static_cast<std::size_t>(std::atol(argv[3]));
  const long ticks = std::atol(argv[4]);
  auto rig = std::make_unique<Rig>(modules, sim, gaits, dir, static_cast<std::size_t>(ticks) + 1100,
                                   /*writer=*/false);
  if (rig->run_sidewinding() < 0.0) {
    std::printf("n/a: %s\n", rig->failure.c_str());
    return 3;
  }
  for (long i = 0; i < ticks; ++i) rig->tick();
  const bool ok = rig->running() && rig->recorder->dropped() == 0;
  std::printf("%s\n", ok ? "ok" : ("not Running: " + rig->why_not()).c_str());
  std::fflush(stdout);
  dir.remove();
  std::_Exit(ok ? 0 : 3);
}

}  // namespace

int main(int argc, char** argv) {
  if (const char* trace = std::getenv("CONTROL_TICK_BENCH_TRACE")) {
    g_traces_left = std::atol(trace);
  }
  const std::vector<GaitSpec> gaits = shipped_gaits();
  TempDir dir;
  if (argc > 1 && std::strcmp(argv[1], "--callgrind") == 0) {
    return callgrind_mode(argc, argv, gaits, dir);
  }
  const long ticks = argc > 1 ? std::atol(argv[1]) : 2000;
  const double seconds = argc > 2 ? std::atof(argv[2]) : 3.0;
  std::vector<std::size_t> sizes;
  for (int i = 3; i < argc; ++i) sizes.push_back(static_cast<std::size_t>(std::atol(argv[i])));
  if (sizes.empty()) sizes = {16, 64, 256};

  std::printf(
      "tick cost: Running sidewinding, virtual clock at %.0f Hz; best of %d runs of up to "
      "%ld ticks (%.1f s)\n",
      1.0 / kTickPeriodS, kRuns, ticks, kRunBudgetS);
  std::printf("%8s %12s %12s %10s %10s %12s %12s\n", "modules", "SimBus ns", "NullBus ns",
              "own share", "own/module", "allocs null", "allocs sim");
  std::vector<std::string> notes;
  for (const std::size_t modules : sizes) {
    const TickCost sim = tick_cost(modules, true, ticks, gaits, dir);
    const TickCost null = tick_cost(modules, false, ticks, gaits, dir);
    char sim_ns[32] = "n/a", share[32] = "n/a", sim_allocs[48] = "-";
    if (sim.ok) {
      std::snprintf(sim_ns, sizeof sim_ns, "%.0f", sim.ns);
      std::snprintf(share, sizeof share, "%.1f %%", 100.0 * null.ns / sim.ns);
      std::snprintf(
          sim_allocs, sizeof sim_allocs, "%.1f/tick",
          static_cast<double>(sim.allocations) / static_cast<double>(sim.ticks_per_run * kRuns));
      char note[320];
      std::snprintf(note, sizeof note,
                    "SimBus %3zu: per tick %.2f transactions, %.2f timeouts, %.2f ms of (virtual) "
                    "bus time, wire limit %.2f ms; allocations per tick: %.1f in the simulator, "
                    "%.1f outside it",
                    modules, sim.transactions_per_tick, sim.timeouts_per_tick, sim.bus_ms_per_tick,
                    sim.wire_limit_ms, sim.attributed_sim_per_tick,
                    sim.attributed_console_per_tick);
      notes.emplace_back(note);
    } else {
      notes.push_back("SimBus " + std::to_string(modules) + ": n/a: " + sim.why);
    }
    if (!null.ok) notes.push_back("NullBus " + std::to_string(modules) + ": " + null.why);
    std::printf("%8zu %12s %12.0f %10s %10.1f %12llu %12s\n", modules, sim_ns, null.ns, share,
                null.ns / static_cast<double>(modules),
                static_cast<unsigned long long>(null.allocations), sim_allocs);
  }
  for (const std::string& note : notes) std::printf("  %s\n", note.c_str());
  std::printf(
      "  (allocs null: operator new calls by the control thread in all %d x %ld measured "
      "ticks; CONTROL_TICK_BENCH_TRACE=N prints the stacks of N outside the simulator)\n",
      kRuns, ticks);

  if (seconds <= 0.0) return 0;
  std::printf("\nreal time: run() on its own thread, 16-module SimBus, sidewinding, %.1f s each\n",
              seconds);
  std::printf("%8s %11s %7s %12s %10s %10s %10s %9s  %s\n", "target", "achieved", "ratio",
              "loop's rate", "late p50", "late p99", "late max", "overruns", "state");
  for (const double rate : {100.0, 250.0, 500.0}) {
    const RealTime r = real_time(rate, seconds, gaits, dir);
    std::printf("%5.0f Hz %8.1f Hz %7.4f %9.1f Hz %7.0f us %7.0f us %7.0f us %9llu  %s\n",
                r.target_hz, r.achieved_hz, r.achieved_hz / r.target_hz, r.loop_rate_hz,
                r.p50_s * 1e6, r.p99_s * 1e6, r.max_s * 1e6,
                static_cast<unsigned long long>(r.overruns), r.state.c_str());
  }
  std::printf(
      "  (late: how long after its deadline a tick started, over the loop's last 512 "
      "ticks; an overrun is a tick more than a period late)\n");
  return 0;
}
