// Bus cycles per second over the real serial path: snake-servo-sim on a pseudo-terminal, the
// DynamixelBus over open_transport as snake-console builds it, one write_goals + read_feedback
// cycle after another with no pause. Prints, per baud rate: the cycles per second achieved, the
// wire-time limit (1 / DynamixelBus::wire_time_per_cycle_s(): bytes x 10 bits / baud) and their
// ratio. The emulator times its replies by the wire, so the ratio is what the host (pty, poll
// wake-ups, the bus's own work) costs on top of the wire.
//
// Usage: bus_cycle_bench [SECONDS [BAUD...]]   (default: 3 s at 1000000 and 4000000 baud)

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "../emulator/emulator_process.hpp"
#include "snake/bus/dynamixel_bus.hpp"
#include "snake/config/robot_loader.hpp"
#include "snake/serial/open_transport.hpp"

using namespace snake;
using Clock = std::chrono::steady_clock;

namespace {

struct Result {
  int baud = 0;
  std::size_t servos = 0;
  bool fast = false;
  double cycles_per_s = 0.0;
  double limit_per_s = 0.0;
  long incomplete = 0;
};

bool bench(const RobotModel& profile, int baud, double seconds, Result& result) {
  testing::EmulatorProcess sim(SNAKE_SERVO_SIM, {"--baud", std::to_string(baud)});
  if (!sim.ok()) {
    std::fprintf(stderr, "bus_cycle_bench: %s\n", sim.error().c_str());
    return false;
  }
  RobotModel robot = profile;
  robot.baud = baud;
  const std::string port = sim.link();
  const auto start = Clock::now();
  auto now_s = [start] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  DynamixelBus bus(
      robot,
      [port, baud](std::string& error) -> std::unique_ptr<Transport> {
        OpenResult<Transport> opened = open_transport(port, baud);
        if (!opened) error = opened.error.message;
        return std::move(opened.transport);
      },
      now_s);
  const ScanReport scan = bus.open();
  if (!scan.all_found()) {
    std::fprintf(stderr, "bus_cycle_bench: %zu of %zu servos found at %d baud\n", scan.servos_found,
                 scan.servos_expected, baud);
    return false;
  }
  // On a loaded machine a reply may come too late; each step is asked for again.
  BusResult ready = bus.configure();
  for (int attempt = 0; attempt < 3 && !ready.ok(); ++attempt) ready = bus.configure();
  if (ready.ok()) ready = bus.set_torque(true);
  for (int attempt = 0; attempt < 3 && !ready.ok(); ++attempt) ready = bus.set_torque(true);
  if (!ready.ok()) {
    std::fprintf(stderr, "bus_cycle_bench: setting up the servos at %d baud: %s\n", baud,
                 ready.message.c_str());
    return false;
  }

  // The servos follow a slow wave, so the emulator's physics has work to do as on a robot.
  std::vector<double> goals(robot.module_count(), 0.0);
  auto cycle = [&](double t) {
    for (std::size_t n = 0; n < goals.size(); ++n) {
      goals[n] = 20.0 * std::sin(6.0 * t + 0.5 * static_cast<double>(n));
    }
    bus.write_goals(goals);
    return bus.read_feedback(now_s()).ok();
  };
  const double warm_up_until = now_s() + std::min(0.2, seconds);
  while (now_s() < warm_up_until) cycle(now_s());

  long cycles = 0;
  const double t0 = now_s();
  double t = t0;
  while (t - t0 < seconds) {
    result.incomplete += cycle(t) ? 0 : 1;
    ++cycles;
    t = now_s();
  }
  bus.set_torque(false);
  result.baud = baud;
  result.servos = robot.module_count();
  result.fast = bus.using_fast_sync_read();
  result.cycles_per_s = static_cast<double>(cycles) / (t - t0);
  result.limit_per_s = 1.0 / bus.wire_time_per_cycle_s();
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 3.0;
  std::vector<int> bauds;
  for (int i = 2; i < argc; ++i) bauds.push_back(std::atoi(argv[i]));
  if (bauds.empty()) bauds = {1000000, 4000000};
  if (!(seconds > 0.0)) {
    std::fprintf(stderr, "usage: bus_cycle_bench [SECONDS [BAUD...]]\n");
    return 2;
  }
  const Loaded<RobotModel> robot =
      load_robot_file(std::string(SNAKE_SOURCE_DIR) + "/robots/snake16.toml");
  if (!robot.ok()) {
    std::fprintf(stderr, "bus_cycle_bench: cannot load robots/snake16.toml\n");
    return 1;
  }

  std::printf("%-8s %6s %-14s %10s %10s %6s %10s\n", "baud", "servos", "read", "cycles/s",
              "limit/s", "ratio", "incomplete");
  for (int baud : bauds) {
    Result r;
    if (!bench(*robot.value, baud, seconds, r)) return 1;
    std::printf("%-8d %6zu %-14s %10.1f %10.1f %6.3f %10ld\n", r.baud, r.servos,
                r.fast ? "FAST_SYNC_READ" : "SYNC_READ", r.cycles_per_s, r.limit_per_s,
                r.cycles_per_s / r.limit_per_s, r.incomplete);
    std::fflush(stdout);
  }
  return 0;
}
