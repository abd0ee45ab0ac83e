// Bus cycles per second over the real serial path: snake-servo-sim on a pseudo-terminal, the
// DynamixelBus over open_transport as snake-console builds it, one cycle after another with no
// pause, in three loops per baud rate:
//   vendor      compact_feedback off, two writes: SYNC_WRITE of the goals, then FAST_SYNC_READ of
//               Present Current..Present Temperature (126..146), as a loop of the vendor SDK's
//               GroupSyncWrite::txPacket() and GroupFastSyncRead::txRxPacket() does;
//   ours        compact_feedback on, one write per cycle: DynamixelBus::cycle(goals, now), the
//               goals and the read request of the Indirect Data in one write to the port;
//   compact-2w  compact_feedback on but two writes (write_goals() then read_feedback()): what
//               each of the two changes gives on its own.
//
// Per loop it prints: cycles/s; fresh pos+current/s (cycles whose read was Ok and gave every
// servo's position and current stamped with that cycle); bytes sent + received per cycle (the
// BusHealth counters over the run, so retries and the slow items every 0.1 s are in); the wire
// limit of those bytes, 1 / (bytes x 10 bits / baud); cycles/s / that limit; CPU microseconds per
// cycle. Then, per baud, ours' fresh pos+current/s over the vendor loop's.
//
// CPU is this process's only (CLOCK_PROCESS_CPUTIME_ID over the measured cycles, divided by
// them): the emulator is another process and its CPU is not counted. It is the bus's own cost
// per cycle (encoding, the port's system calls, decoding), the same work snake-console's tick
// does in its cycle.
//
// The emulator times its replies by the wire, so limit ratios below 1 are what the host (pty,
// poll wake-ups, the bus's own work) costs on top of the wire. Wall-clock numbers: run on an
// otherwise idle machine; --runs 3 takes the median of three runs (each its own emulator), the
// loops interleaved run by run so that a busy moment of a shared machine is shared out.
//
// --buses instead: our loop on one bus of 16 (robots/snake16.toml) against the 32 modules
// of robots/snake32.toml on its two buses at once, a MultiBus (parallel: a worker thread per bus)
// of one DynamixelBus per bus against one snake-servo-sim --bus N per link; the limit is one
// bus's, as both carry their share of the bytes at the same time.
//
// Usage: bus_cycle_bench [--runs N] [--loops vendor,ours,compact-2w | --buses] [SECONDS [BAUD...]]
//        (default: 1 run of 3 s of every loop at 1000000 and 4000000 baud)

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "../emulator/emulator_process.hpp"
#include "snake/bus/dynamixel_bus.hpp"
#include "snake/bus/multi_bus.hpp"
#include "snake/config/robot_loader.hpp"
#include "snake/serial/open_transport.hpp"

using namespace snake;
using Clock = std::chrono::steady_clock;

namespace {

struct Loop {
  const char* name;
  bool compact;
  bool one_write;
};

constexpr Loop kLoops[] = {
    {"vendor", false, false},
    {"ours", true, true},
    {"compact-2w", true, false},
};

/// One run of one loop.
struct Run {
  double cycles_per_s = 0.0;
  double fresh_per_s = 0.0;
  double bytes_per_cycle = 0.0;
  double cpu_us_per_cycle = 0.0;
  long cycles = 0;
  long incomplete = 0;
  bool compact = false;  ///< what the bus actually read (compact feedback may be refused)
  bool fast = false;
  std::string plan;
};

double cpu_seconds() {
  timespec ts{};
  ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// The median of the figures that are numbers (NaN: not measured), NaN when none is.
double median(std::vector<double> v) {
  std::erase_if(v, [](double x) { return std::isnan(x); });
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Runs `bus` (open, configured, torque on) for `seconds` of cycles after a short warm-up: the
/// goals and the read in one cycle() when `one_write`, else write_goals() then read_feedback().
/// `bytes` says what the bus has sent + received so far (default: its health()).
std::optional<Run> measure(ServoBus& bus, const std::function<double()>& now_s, bool one_write,
                           double seconds, const char* what,
                           std::function<double()> bytes = nullptr) {
  if (!bytes) {
    bytes = [&bus] {
      const BusHealth h = bus.health();
      return static_cast<double>(h.bytes_sent + h.bytes_received);
    };
  }
  const ScanReport scan = bus.open();
  if (!scan.all_found()) {
    std::fprintf(stderr, "bus_cycle_bench: %zu of %zu servos found (%s)\n", scan.servos_found,
                 scan.servos_expected, what);
    return std::nullopt;
  }
  // On a loaded machine a reply may come too late; each step is asked for again.
  BusResult ready = bus.configure();
  for (int attempt = 0; attempt < 3 && !ready.ok(); ++attempt) ready = bus.configure();
  if (ready.ok()) ready = bus.set_torque(true);
  for (int attempt = 0; attempt < 3 && !ready.ok(); ++attempt) ready = bus.set_torque(true);
  if (!ready.ok()) {
    std::fprintf(stderr, "bus_cycle_bench: setting up the servos (%s): %s\n", what,
                 ready.message.c_str());
    return std::nullopt;
  }

  // The servos follow a slow wave, so the emulator's physics has work to do as on a robot.
  std::vector<double> goals(bus.feedback().size(), 0.0);
  auto cycle = [&](double t) {
    for (std::size_t n = 0; n < goals.size(); ++n) {
      goals[n] = 20.0 * std::sin(6.0 * t + 0.5 * static_cast<double>(n));
    }
    BusResult read;
    if (one_write) {
      read = bus.cycle(goals, t).read;
    } else {
      bus.write_goals(goals);
      read = bus.read_feedback(t);
    }
    if (!read.ok()) return false;
    // Fresh: every servo's position and current came in this cycle (stamped with its time).
    for (const ServoFeedback& f : bus.feedback()) {
      if (f.stale || f.last_ok_s != t) return false;
    }
    return true;
  };
  const double warm_up_until = now_s() + std::min(0.2, seconds);
  while (now_s() < warm_up_until) cycle(now_s());

  Run run;
  long fresh = 0;
  const double bytes0 = bytes();
  const double cpu0 = cpu_seconds();
  const double t0 = now_s();
  double t = t0;
  while (t - t0 < seconds) {
    if (cycle(t)) {
      ++fresh;
    } else {
      ++run.incomplete;
    }
    ++run.cycles;
    t = now_s();
  }
  const double cpu = cpu_seconds() - cpu0;
  const double bytes1 = bytes();
  run.plan = bus.feedback_plan();
  bus.set_torque(false);

  const double cycles = static_cast<double>(std::max(run.cycles, 1L));
  run.cycles_per_s = static_cast<double>(run.cycles) / (t - t0);
  run.fresh_per_s = static_cast<double>(fresh) / (t - t0);
  run.bytes_per_cycle = (bytes1 - bytes0) / cycles;
  run.cpu_us_per_cycle = cpu / cycles * 1e6;
  return run;
}

TransportOpener opener(const std::string& port, int baud) {
  return [port, baud](std::string& error) -> std::unique_ptr<Transport> {
    OpenResult<Transport> opened = open_transport(port, baud);
    if (!opened) error = opened.error.message;
    return std::move(opened.transport);
  };
}

std::function<double()> steady_seconds() {
  const auto start = Clock::now();
  return [start] { return std::chrono::duration<double>(Clock::now() - start).count(); };
}

/// One loop on one bus of `profile`'s servos against one emulator.
std::optional<Run> bench(const RobotModel& profile, int baud, const Loop& loop, double seconds) {
  testing::EmulatorProcess sim(SNAKE_SERVO_SIM, {"--baud", std::to_string(baud)});
  if (!sim.ok()) {
    std::fprintf(stderr, "bus_cycle_bench: %s\n", sim.error().c_str());
    return std::nullopt;
  }
  RobotModel robot = profile;
  robot.baud = baud;
  const std::function<double()> now_s = steady_seconds();
  DynamixelBusOptions options;
  options.compact_feedback = loop.compact;
  options.one_write_per_cycle = loop.one_write;
  DynamixelBus bus(robot, opener(sim.link(), baud), now_s, options);
  const std::string what = std::to_string(baud) + " baud, " + loop.name;
  std::optional<Run> run = measure(bus, now_s, loop.one_write, seconds, what.c_str());
  if (run) {
    run->compact = bus.using_compact_feedback();
    run->fast = bus.using_fast_sync_read();
  }
  return run;
}

/// Our loop on a robot over several buses (robots/snake32.toml: two of 16): a MultiBus of one
/// DynamixelBus per bus, each on its own worker thread, against one emulator per bus (--bus N).
std::optional<Run> bench_buses(const RobotModel& profile, int baud, double seconds,
                               std::uint64_t& deadline_misses) {
  RobotModel robot = profile;
  robot.baud = baud;
  for (BusSpec& b : robot.buses) b.baud = baud;
  const std::vector<BusSpec> layout = robot.bus_layout();
  std::vector<std::unique_ptr<testing::EmulatorProcess>> sims;
  std::vector<std::string> links;
  for (std::size_t k = 0; k < layout.size(); ++k) {
    sims.push_back(std::make_unique<testing::EmulatorProcess>(
        SNAKE_SERVO_SIM,
        std::vector<std::string>{"--robot", robot.source_path, "--bus", std::to_string(k + 1),
                                 "--baud", std::to_string(baud)}));
    if (!sims.back()->ok()) {
      std::fprintf(stderr, "bus_cycle_bench: bus %zu: %s\n", k + 1, sims.back()->error().c_str());
      return std::nullopt;
    }
    links.push_back(sims.back()->link());
  }
  const std::function<double()> now_s = steady_seconds();
  MultiBusOptions options;
  options.parallel = true;
  // As snake-console sizes it, from the longer (126..146) cycle of 16 servos: 14 + 5 x 16 bytes
  // of goals, 14 + 16 of request, 8 + 16 x 25 of reply.
  options.deadline_s = MultiBusOptions::deadline_for(532.0 * 10.0 / static_cast<double>(baud));
  std::vector<const DynamixelBus*> parts;
  MultiBus bus(
      robot,
      [&](const RobotModel& part, std::size_t k) -> std::unique_ptr<ServoBus> {
        auto made = std::make_unique<DynamixelBus>(part, opener(links.at(k), baud), now_s);
        parts.push_back(made.get());
        return made;
      },
      options);
  // The parts' own byte counters: MultiBus::health() does not sum bytes_sent and bytes_received.
  // Read between cycles, when no worker touches a part; a part that missed the deadline may
  // still be in its late cycle, so then the bytes are not read (NaN).
  auto bytes = [&] {
    if (bus.deadline_misses() != 0) return std::nan("");
    double sum = 0.0;
    for (const DynamixelBus* p : parts) {
      const BusHealth h = p->health();
      sum += static_cast<double>(h.bytes_sent + h.bytes_received);
    }
    return sum;
  };
  const std::string what =
      std::to_string(baud) + " baud, " + std::to_string(layout.size()) + " buses";
  std::optional<Run> run = measure(bus, now_s, true, seconds, what.c_str(), bytes);
  if (run) {
    run->compact = run->plan.find("Indirect") != std::string::npos;
    // Every part's plan, prefixed by its bus: "each cycle: FAST_SYNC_READ ..." or "...: SYNC_READ".
    run->fast = run->plan.find("FAST_SYNC_READ") != std::string::npos &&
                run->plan.find(" SYNC_READ") == std::string::npos;
    deadline_misses = bus.deadline_misses();
  }
  return run;
}

/// The median of each figure over the runs of one loop.
struct Summary {
  double cycles_per_s = 0.0;
  double fresh_per_s = 0.0;
  double bytes_per_cycle = 0.0;
  double cpu_us_per_cycle = 0.0;
  long incomplete = 0;  ///< summed
  bool compact = true;
  bool fast = true;
  std::string plan;
};

Summary summarize(const std::vector<Run>& runs) {
  Summary s;
  std::vector<double> c, f, b, u;
  for (const Run& r : runs) {
    c.push_back(r.cycles_per_s);
    f.push_back(r.fresh_per_s);
    b.push_back(r.bytes_per_cycle);
    u.push_back(r.cpu_us_per_cycle);
    s.incomplete += r.incomplete;
    s.compact = s.compact && r.compact;
    s.fast = s.fast && r.fast;
    s.plan = r.plan;
  }
  s.cycles_per_s = median(c);
  s.fresh_per_s = median(f);
  s.bytes_per_cycle = median(b);
  s.cpu_us_per_cycle = median(u);
  return s;
}

int usage() {
  std::fprintf(stderr,
               "usage: bus_cycle_bench [--runs N] [--loops vendor,ours,compact-2w | --buses] "
               "[SECONDS [BAUD...]]\n");
  return 2;
}

std::optional<Loaded<RobotModel>> load(const char* name) {
  Loaded<RobotModel> robot = load_robot_file(std::string(SNAKE_SOURCE_DIR) + "/robots/" + name);
  if (!robot.ok()) {
    std::fprintf(stderr, "bus_cycle_bench: cannot load robots/%s\n", name);
    return std::nullopt;
  }
  return robot;
}

/// The loops on one bus of 16 servos, a row each, per baud.
int loops_table(const std::vector<const Loop*>& loops, const std::vector<int>& bauds, int runs,
                double seconds) {
  const std::optional<Loaded<RobotModel>> robot = load("snake16.toml");
  if (!robot) return 1;
  std::printf("%d run%s of %g s per loop, %zu servos of robots/snake16.toml; %s\n", runs,
              runs == 1 ? "" : "s (median)", seconds, robot->value->module_count(),
              "CPU: this process only (the emulator's is separate)");
  std::printf("%-8s %-10s %-6s %10s %10s %8s %10s %6s %8s %10s\n", "baud", "loop", "read",
              "cycles/s", "fresh/s", "B/cycle", "limit/s", "ratio", "CPU us", "incomplete");
  std::vector<std::string> plans;
  for (int baud : bauds) {
    std::vector<std::vector<Run>> results(loops.size());
    for (int r = 0; r < runs; ++r) {
      for (std::size_t l = 0; l < loops.size(); ++l) {
        const std::optional<Run> run = bench(*robot->value, baud, *loops[l], seconds);
        if (!run) return 1;
        results[l].push_back(*run);
      }
    }
    std::optional<double> vendor_fresh;
    std::optional<double> ours_fresh;
    for (std::size_t l = 0; l < loops.size(); ++l) {
      const Summary s = summarize(results[l]);
      // The wire limit of the bytes this loop actually moved per cycle, 10 bits a byte.
      const double limit =
          s.bytes_per_cycle > 0.0 ? static_cast<double>(baud) / (10.0 * s.bytes_per_cycle) : 0.0;
      const std::string read = std::string(s.compact ? "ind" : "126") + (s.fast ? "/F" : "/S");
      std::printf("%-8d %-10s %-6s %10.1f %10.1f %8.1f %10.1f %6.3f %8.1f %10ld\n", baud,
                  loops[l]->name, read.c_str(), s.cycles_per_s, s.fresh_per_s, s.bytes_per_cycle,
                  limit, limit > 0.0 ? s.cycles_per_s / limit : 0.0, s.cpu_us_per_cycle,
                  s.incomplete);
      if (std::strcmp(loops[l]->name, "vendor") == 0) vendor_fresh = s.fresh_per_s;
      if (std::strcmp(loops[l]->name, "ours") == 0) ours_fresh = s.fresh_per_s;
      // What each loop reads, once (the wire figures in it are this first baud's).
      if (baud == bauds.front()) plans.push_back(std::string(loops[l]->name) + ": " + s.plan);
    }
    if (vendor_fresh && ours_fresh && *vendor_fresh > 0.0) {
      std::printf("%-8d fresh pos+current/s, ours / vendor: %.2fx\n", baud,
                  *ours_fresh / *vendor_fresh);
    }
    std::fflush(stdout);
  }
  std::printf(
      "  (read: ind = compact Indirect Data, 126 = Present Current..Present Temperature; F = "
      "FAST_SYNC_READ, S = SYNC_READ at the end of the run. fresh/s: cycles whose read was Ok with "
      "every servo's position and current of that cycle. B/cycle: bytes sent + received per "
      "cycle. limit/s: baud / (10 x B/cycle). ratio: cycles/s / limit/s. CPU us: this process's "
      "CPU time per cycle. incomplete: cycles not fresh, all runs)\n");
  for (const std::string& p : plans) std::printf("  %s\n", p.c_str());
  return 0;
}

/// Our loop on one bus of 16 (robots/snake16.toml) against two buses of 16 in parallel
/// (robots/snake32.toml, a MultiBus), per baud.
int buses_table(const std::vector<int>& bauds, int runs, double seconds) {
  const std::optional<Loaded<RobotModel>> one = load("snake16.toml");
  const std::optional<Loaded<RobotModel>> two = load("snake32.toml");
  if (!one || !two) return 1;
  const std::size_t bus_count = two->value->bus_layout().size();
  std::printf("%d run%s of %g s each, our loop (compact feedback, one write per cycle); %s\n", runs,
              runs == 1 ? "" : "s (median)", seconds,
              "CPU: this process only (the emulators' is separate)");
  std::printf("%-8s %-13s %5s %6s %10s %10s %8s %10s %6s %8s %7s\n", "baud", "robot", "buses",
              "servos", "cycles/s", "fresh/s", "B/cycle", "limit/s", "ratio", "CPU us", "missed");
  for (int baud : bauds) {
    std::vector<Run> single, multi;
    std::vector<double> misses;
    for (int r = 0; r < runs; ++r) {
      const std::optional<Run> a = bench(*one->value, baud, kLoops[1], seconds);
      std::uint64_t missed = 0;
      const std::optional<Run> b = bench_buses(*two->value, baud, seconds, missed);
      if (!a || !b) return 1;
      single.push_back(*a);
      multi.push_back(*b);
      misses.push_back(static_cast<double>(missed));
    }
    const Summary s1 = summarize(single), s2 = summarize(multi);
    auto row = [&](const char* name, std::size_t buses, std::size_t servos, const Summary& s,
                   double missed) {
      // Each bus carries its share of the bytes at the same time: the limit is one bus's.
      const double per_bus = s.bytes_per_cycle / static_cast<double>(buses);
      const double limit = per_bus > 0.0 ? static_cast<double>(baud) / (10.0 * per_bus) : 0.0;
      std::printf("%-8d %-13s %5zu %6zu %10.1f %10.1f %8.1f %10.1f %6.3f %8.1f %7.0f\n", baud, name,
                  buses, servos, s.cycles_per_s, s.fresh_per_s, s.bytes_per_cycle, limit,
                  limit > 0.0 ? s.cycles_per_s / limit : 0.0, s.cpu_us_per_cycle, missed);
    };
    row("snake16.toml", 1, one->value->module_count(), s1, 0.0);
    row("snake32.toml", bus_count, two->value->module_count(), s2, median(misses));
    if (s1.cycles_per_s > 0.0) {
      std::printf("%-8d %zu buses of %zu / 1 bus of %zu: cycles/s %.2fx, servo readings/s %.2fx\n",
                  baud, bus_count, two->value->module_count() / bus_count,
                  one->value->module_count(), s2.cycles_per_s / s1.cycles_per_s,
                  s2.fresh_per_s * static_cast<double>(two->value->module_count()) /
                      (s1.fresh_per_s * static_cast<double>(one->value->module_count())));
    }
    std::fflush(stdout);
  }
  std::printf(
      "  (snake32.toml: a MultiBus of one DynamixelBus per [[bus]], each cycling on its own "
      "worker thread, against one snake-servo-sim --bus N per link. fresh/s: cycles with every "
      "servo of the robot fresh. B/cycle: all buses together. limit/s: one bus's share of the "
      "bytes, as the buses run at once. missed: part cycles past the MultiBus deadline)\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 1;
  std::vector<const Loop*> loops;
  bool buses = false;
  double seconds = 3.0;
  bool have_seconds = false;
  std::vector<int> bauds;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--runs" && i + 1 < argc) {
      runs = std::atoi(argv[++i]);
      if (runs < 1) return usage();
    } else if (arg == "--buses") {
      buses = true;
    } else if (arg == "--loops" && i + 1 < argc) {
      std::istringstream names(argv[++i]);
      for (std::string name; std::getline(names, name, ',');) {
        const auto it = std::find_if(std::begin(kLoops), std::end(kLoops),
                                     [&](const Loop& l) { return name == l.name; });
        if (it == std::end(kLoops)) return usage();
        loops.push_back(it);
      }
    } else if (!have_seconds) {
      seconds = std::atof(arg.c_str());
      have_seconds = true;
    } else {
      bauds.push_back(std::atoi(arg.c_str()));
    }
  }
  if (!(seconds > 0.0) || (buses && !loops.empty())) return usage();
  if (bauds.empty()) bauds = {1000000, 4000000};
  if (buses) return buses_table(bauds, runs, seconds);
  if (loops.empty()) {
    for (const Loop& l : kLoops) loops.push_back(&l);
  }
  return loops_table(loops, bauds, runs, seconds);
}
