// snake-servo-sim: simulated Dynamixel X-series servos behind a pseudo-terminal, so that
// snake-console (--port LINK), its tests and its benchmarks drive the real serial code path
// without hardware; any model of the servo-model table (--model), Bus Watchdog included, or
// servos speaking Protocol 1.0 (--protocol 1: AX, MX in 1.0). Parses the
// command line, builds the servo chain from the robot profile and hands it to the ServoEmulator
// loop.

#include <csignal>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <signal.h>
#include <sys/prctl.h>
#include <CLI/CLI.hpp>

#include "servo_emulator.hpp"
#include "snake/config/file_search.hpp"
#include "snake/config/robot_loader.hpp"
#include "snake/core/build_info.hpp"
#include "snake/model/servo_model.hpp"
#include "snake/sim/sim_bus.hpp"
#include "snake/sim/simulated_servo.hpp"

namespace {

using namespace snake;

constexpr int kUsageError = 2;

/// The one thing a signal handler may touch.
volatile std::sig_atomic_t g_stop = 0;

extern "C" void request_stop(int) {
  g_stop = 1;
}

struct Options {
  std::string link;
  std::string robot = "robots/snake16.toml";
  std::optional<int> baud;
  std::optional<std::string> model;
  std::optional<int> protocol;
  double drop = 0.0;
  double corrupt = 0.0;
  std::vector<int> silent;
  std::vector<int> mismapped;
  std::optional<std::size_t> bus;  ///< 1-based: serve only this bus of the profile
  std::optional<double> unplug_after_s;
  double unplug_for_s = 2.0;
  std::vector<int> overheat;
  int return_delay_us = 0;
  std::uint64_t seed = 1;
  std::string log_sync_writes;
  std::string log_torque;
};

/// A robot profile by name or path, found as snake-console finds it (config/file_search): the
/// current folder, the user's folder, the installed share folder or the source tree.
std::string locate_robot(const std::string& name_or_path) {
  const std::vector<SearchFolder> folders =
      search_folders(current_search_inputs(SNAKE_DATA_FROM_BIN, SNAKE_SOURCE_DIR));
  const std::string path = named_file(name_or_path, "robots");
  const std::optional<FoundFile> found = find_file(folders, path);
  return found ? found->path : path;
}

/// "1-16" or "1-4, 6, 9-12": runs of consecutive ids, in bus order.
std::string id_ranges(const std::vector<int>& ids) {
  std::string out;
  for (std::size_t i = 0; i < ids.size();) {
    std::size_t j = i;
    while (j + 1 < ids.size() && ids[j + 1] == ids[j] + 1) ++j;
    if (!out.empty()) out += ", ";
    out += std::to_string(ids[i]);
    if (j > i) out += "-" + std::to_string(ids[j]);
    i = j + 1;
  }
  return out;
}

std::string fault_summary(const Options& o) {
  std::string out;
  auto add = [&](const std::string& s) { out += (out.empty() ? "" : ", ") + s; };
  if (o.drop > 0.0) add(fmt::format("drop {:g}", o.drop));
  if (o.corrupt > 0.0) add(fmt::format("corrupt {:g}", o.corrupt));
  if (!o.silent.empty()) add("silent ids " + id_ranges(o.silent));
  if (!o.mismapped.empty()) add("mismapped ids " + id_ranges(o.mismapped));
  if (!o.overheat.empty()) add("overheating ids " + id_ranges(o.overheat));
  if (o.unplug_after_s) {
    add(fmt::format("unplugged at {:g} s for {:g} s", *o.unplug_after_s, o.unplug_for_s));
  }
  return out;
}

std::optional<int> parse(int argc, char** argv, Options& o) {
  CLI::App cli{
      "snake-servo-sim: simulated Dynamixel X-series servos on a pseudo-terminal, for "
      "snake-console --port LINK.",
      "snake-servo-sim"};
  cli.set_version_flag("--version", std::string("snake-servo-sim ") + std::string(build_version()) +
                                        " (revision " + std::string(source_revision()) + ")");
  cli.add_option("--link", o.link, "symbolic link to create to the pseudo-terminal")->required();
  cli.add_option("--robot", o.robot,
                 "robot profile: a name (snake16) or a TOML file; its servo ids, model and baud "
                 "rate")
      ->capture_default_str();
  cli.add_option("--baud", o.baud, "bus baud rate (default: the robot profile's)")
      ->check(CLI::IsMember({9600, 57600, 115200, 1000000, 2000000, 3000000, 4000000, 4500000}));
  std::vector<std::string> models;
  for (const ServoModelInfo& m : servo_models()) models.emplace_back(m.name);
  cli.add_option("--model", o.model,
                 "servo model to simulate, from the servo-model table (default: the robot "
                 "profile's)")
      ->check(CLI::IsMember(models));
  cli.add_option("--protocol", o.protocol,
                 "the protocol the servos speak: 2 (X-series) or 1 (Protocol 1.0: AX, MX; the "
                 "model, from --model or the profile, must be a Protocol 1.0 one); default: the "
                 "robot profile's")
      ->check(CLI::IsMember({1, 2}));
  cli.add_option("--drop", o.drop, "probability that a servo reply is lost")
      ->check(CLI::Range(0.0, 1.0));
  cli.add_option("--corrupt", o.corrupt, "probability that a servo reply arrives damaged")
      ->check(CLI::Range(0.0, 1.0));
  cli.add_option("--silent", o.silent, "servo ids that never answer (they still obey)")
      ->delimiter(',')
      ->check(CLI::Range(0, 252));
  cli.add_option("--mismap", o.mismapped,
                 "servo ids that store every Indirect Address written one byte further on")
      ->delimiter(',')
      ->check(CLI::Range(0, 252));
  CLI::Option* unplug = cli.add_option("--unplug-after", o.unplug_after_s,
                                       "unplug the adapter this many seconds after start")
                            ->check(CLI::PositiveNumber);
  cli.add_option("--unplug-for", o.unplug_for_s, "seconds the adapter stays unplugged")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->needs(unplug);
  cli.add_option("--overheat", o.overheat, "servo ids that overheat from the start")
      ->delimiter(',')
      ->check(CLI::Range(0, 252));
  cli.add_option("--return-delay-us", o.return_delay_us,
                 "the servos' Return Delay Time at power on, microseconds (2 us steps)")
      ->check(CLI::Range(0, 508))
      ->capture_default_str();
  cli.add_option("--seed", o.seed, "seed for the servos' noise and the faults")
      ->capture_default_str();
  cli.add_option("--log-sync-writes", o.log_sync_writes,
                 "benchmarks: log each Goal Position SYNC_WRITE to this file (CLOCK_MONOTONIC "
                 "ns when received, then the goal ticks)");
  cli.add_option("--bus", o.bus,
                 "serve only the servos of this bus of a profile with several [[bus]] (1 = the "
                 "first), at its baud rate: one snake-servo-sim per link")
      ->check(CLI::Range(1, 64));
  cli.add_option("--log-torque", o.log_torque,
                 "log each servo's Torque Enable to this file: one line per servo at start, "
                 "then one per change (seconds since start, id, 0 or 1)");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return cli.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return cli.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "snake-servo-sim: error: " << e.what() << "\n\n" << cli.help();
    return kUsageError;
  }
  return std::nullopt;
}

int run(const Options& o) {
  Loaded<RobotModel> loaded = load_robot_file(locate_robot(o.robot));
  if (!loaded.ok()) {
    for (const Diagnostic& d : loaded.diagnostics) std::cerr << format_diagnostic(d) << "\n";
    return kUsageError;
  }
  RobotModel& robot = *loaded.value;
  const std::vector<BusSpec> layout = robot.bus_layout();
  if (layout.size() > 1 && !o.bus) {
    std::cerr << "snake-servo-sim: error: " << robot.source_path << " has " << layout.size()
              << " buses: serve each with its own snake-servo-sim and --bus N\n";
    return kUsageError;
  }
  if (o.bus) {
    if (*o.bus > layout.size()) {
      std::cerr << "snake-servo-sim: error: --bus " << *o.bus << ": " << robot.source_path
                << " has " << layout.size() << (layout.size() == 1 ? " bus\n" : " buses\n");
      return kUsageError;
    }
    robot = robot.part_for_bus(layout[*o.bus - 1]);
  }
  // A profile other than the console's is how a model mismatch is tested; the servos' Bus
  // Watchdog and REBOOT timing come with the model (sim/simulated_servo.hpp).
  if (o.model) robot.servo_model = *o.model;
  if (o.protocol) robot.protocol_version = *o.protocol == 1 ? 1.0 : 2.0;
  const ServoModelInfo* model = servo_model_named(robot.servo_model);
  if (model == nullptr || model->protocol_version != robot.protocol_version) {
    std::string known;
    for (const ServoModelInfo& m : servo_models()) {
      if (m.protocol_version == robot.protocol_version)
        known += (known.empty() ? "" : ", ") + std::string(m.name);
    }
    std::cerr << "snake-servo-sim: error: " << robot.source_path << ": servo model '"
              << robot.servo_model << "' does not speak protocol " << robot.protocol_version << ": "
              << known << " do\n";
    return kUsageError;
  }
  if (robot.protocol_version == 1.0 && !o.log_sync_writes.empty()) {
    std::cerr << "snake-servo-sim: error: --log-sync-writes logs Protocol 2.0 goals only\n";
    return kUsageError;
  }
  if (o.baud) robot.baud = *o.baud;

  SimBusOptions servos;
  servos.seed = o.seed;
  servos.return_delay_2us = static_cast<std::uint8_t>(o.return_delay_us / 2);
  servos.faults.drop_probability = o.drop;
  servos.faults.corrupt_probability = o.corrupt;
  for (int id : o.silent) servos.faults.silent_ids.push_back(static_cast<std::uint8_t>(id));
  for (int id : o.mismapped) {
    servos.faults.mismapped_ids.push_back(static_cast<std::uint8_t>(id));
  }
  sim::ChainConfig config = SimBus::chain_config(robot, servos);
  config.start_s = 0.0;  // the emulator's clock: seconds since it started
  sim::SimulatedServoChain chain(std::move(config));
  for (int id : o.overheat) {
    sim::SimulatedServo* servo = chain.servo(static_cast<std::uint8_t>(id));
    if (servo == nullptr) {
      std::cerr << "snake-servo-sim: error: --overheat " << id << ": no servo with this id in "
                << robot.source_path << "\n";
      return kUsageError;
    }
    servo->force_overheat();
  }

  // Signals arrive only inside the emulator's ppoll, so a stop is never missed between its check
  // and the wait.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  for (int s : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&stop_signals, s);
  sigset_t wait_mask;
  sigprocmask(SIG_BLOCK, &stop_signals, &wait_mask);
  for (int s : {SIGINT, SIGTERM, SIGHUP}) {
    sigdelset(&wait_mask, s);
    struct sigaction action {};
    action.sa_handler = request_stop;
    sigemptyset(&action.sa_mask);
    sigaction(s, &action, nullptr);
  }
  // Replies are due every few tens of microseconds at 4 Mbps: the default 50 us of timer slack
  // would be a large part of each reply's time.
  (void)::prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);

  servo_sim::EmulatorOptions options;
  options.link_path = o.link;
  options.unplug_after_s = o.unplug_after_s;
  options.unplug_for_s = o.unplug_for_s;
  options.sync_write_log = o.log_sync_writes;
  options.torque_log = o.log_torque;
  servo_sim::ServoEmulator emulator(chain, options);
  std::string error;
  if (!emulator.open_log(error) || !emulator.plug(error)) {
    std::cerr << "snake-servo-sim: error: " << error << "\n";
    return 1;
  }
  std::vector<int> ids;
  for (const ModuleSpec& m : robot.modules) ids.push_back(m.servo_id);
  const std::string faults = fault_summary(o);
  fmt::print("snake-servo-sim: {} servos (ids {}, {}{}) at {} baud on {}, linked at {}{}{}\n",
             ids.size(), id_ranges(ids), robot.servo_model,
             robot.protocol_version == 1.0 ? ", Protocol 1.0" : "", robot.baud,
             emulator.slave_path(), o.link, faults.empty() ? "" : "; faults: ", faults);
  std::fflush(stdout);

  const int status = emulator.serve(g_stop, wait_mask);
  const sim::ChainCounters& c = chain.counters();
  const servo_sim::EmulatorCounters& e = emulator.counters();
  fmt::print(
      "snake-servo-sim: stopped after {:.1f} s: {} requests, {} replies ({} lost, {} damaged), "
      "{} bytes in, {} out, {} never read\n",
      emulator.now_s(), c.requests, c.replies, c.dropped, c.corrupted, e.bytes_in, e.bytes_out,
      e.bytes_dropped);
  std::fflush(stdout);
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  if (const std::optional<int> exit_status = parse(argc, argv, options)) return *exit_status;
  try {
    return run(options);
  } catch (const std::exception& e) {
    std::cerr << "snake-servo-sim: fatal: " << e.what() << "\n";
    return 1;
  }
}
