// snake-console's composition root: parse the command line, load the files, run what was asked.

#include <fmt/core.h>

#include <charconv>
#include <chrono>
#include <cstdlib>
#include <memory>

#include "file_locator.hpp"
#include "headless_run.hpp"
#include "options.hpp"
#include "reports.hpp"
#include "snake/bus/dynamixel_bus.hpp"
#include "snake/bus/sim_bus.hpp"
#include "snake/config/gait_loader.hpp"
#include "snake/config/robot_loader.hpp"
#include "snake/gait/gait_params.hpp"
#include "snake/serial/latency_timer.hpp"
#include "snake/serial/open_transport.hpp"
#include "snake/serial/port_list.hpp"

namespace {

using namespace snake;

constexpr int kUsageError = 2;
constexpr const char* kDemoGait = "sidewinding";

/// Applies one `--set AXIS.KEY=VALUE`; prints why and returns false when it cannot.
bool apply_set(GaitSpec& gait, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos) {
    fmt::print(stderr, "snake-console: error: --set '{}': expected AXIS.KEY=VALUE\n", assignment);
    return false;
  }
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty()) {
    fmt::print(stderr, "snake-console: error: --set '{}': '{}' is not a number\n", assignment,
               text);
    return false;
  }
  auto param = find_gait_param(gait, path);
  if (!param) {
    fmt::print(stderr, "snake-console: error: --set '{}': gait '{}' has no parameter '{}'\n",
               assignment, gait.name, path);
    fmt::print(stderr, "  (snake-console --describe-gait {} lists them)\n", gait.name);
    return false;
  }
  if (value < param->range.min || value > param->range.max) {
    fmt::print(stderr, "snake-console: error: --set '{}': {} is outside [{:g}, {:g}]\n", assignment,
               value, param->range.min, param->range.max);
    return false;
  }
  *param->value = value;
  return true;
}

/// The servos the console drives: real ones (or the emulator) on --port, else simulated ones.
std::unique_ptr<ServoBus> make_bus(const RobotModel& robot, const app::Options& o) {
  if (o.port) {
    const std::string port = *o.port;
    const int baud = o.baud.value_or(robot.baud);
    if (auto warning = latency_warning(port)) fmt::print(stderr, "bus: warning: {}\n", *warning);
    DynamixelBusOptions options;
    options.fix_return_delay = o.fix_return_delay;
    const auto start = std::chrono::steady_clock::now();
    return std::make_unique<DynamixelBus>(
        robot,
        [port, baud](std::string& error) -> std::unique_ptr<Transport> {
          OpenResult<Transport> opened = open_transport(port, baud);
          if (!opened) error = opened.error.message;
          return std::move(opened.transport);
        },
        [start] {
          return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        },
        options);
  }
  SimBusOptions options;
  options.seed = o.seed;
  options.faults.drop_probability = o.sim_drop;
  options.faults.corrupt_probability = o.sim_corrupt;
  for (int id : o.sim_silent) options.faults.silent_ids.push_back(static_cast<std::uint8_t>(id));
  for (int id : o.sim_overheat) options.overheat_ids.push_back(static_cast<std::uint8_t>(id));
  return std::make_unique<SimBus>(robot, options);
}

int run(const app::Options& o) {
  if (!o.check.empty()) return app::check_files(o.check);
  if (o.list_ports) {
    for (const std::string& line : format_port_list(list_ports())) fmt::print("{}\n", line);
    return 0;
  }

  Loaded<RobotModel> robot = load_robot_file(app::locate(o.robot));
  const Loaded<GaitLibrary> gaits = load_gait_dir(app::locate(o.gaits));
  if (!robot.ok() || !gaits.ok()) {
    app::print_diagnostics(robot.diagnostics);
    app::print_diagnostics(gaits.diagnostics);
    return kUsageError;
  }
  if (o.list_gaits) {
    app::print_gait_list(*gaits.value);
    return 0;
  }

  const std::string gait_name = o.describe_gait.value_or(o.gait.value_or(kDemoGait));
  const GaitSpec* found = gaits.value->find(gait_name);
  if (found == nullptr) {
    fmt::print(stderr, "snake-console: error: no gait named '{}'; known gaits:", gait_name);
    for (const std::string& n : gaits.value->names()) fmt::print(stderr, " {}", n);
    fmt::print(stderr, "\n");
    return kUsageError;
  }
  GaitSpec gait = *found;
  for (const std::string& s : o.set) {
    if (!apply_set(gait, s)) return kUsageError;
  }
  if (o.describe_gait) {
    app::print_gait_description(gait, *robot.value);
    return 0;
  }

  if (o.baud) robot.value->baud = *o.baud;
  const std::unique_ptr<ServoBus> bus = make_bus(*robot.value, o);

  app::HeadlessRunConfig config;
  config.rate_hz = o.rate_hz;
  config.fast = o.fast;
  config.orientation = o.on_side ? Orientation::OnSide : Orientation::Upright;
  config.record = o.record;
  if (o.headless) {
    config.duration_s = o.duration_s.value_or(10.0);
  } else {
    // The interactive console is not built yet: show a short demo of the gait engine instead.
    fmt::print(
        "snake-console {}: {}, {} ({} modules). The interactive console is not built "
        "yet;\nshowing {} for 3 s (V = vertical, L = lateral joint angle in degrees).\n",
        SNAKE_VERSION, bus->describe(), robot.value->name, robot.value->module_count(), gait.name);
    config.duration_s = o.duration_s.value_or(3.0);
    config.print_every_s = 0.25;
  }
  return app::run_headless(*robot.value, gait, *bus, config);
}

}  // namespace

int main(int argc, char** argv) {
  const app::ParsedCommandLine parsed = app::parse_command_line(argc, argv);
  if (!parsed.options) return parsed.exit_status;
  try {
    return run(*parsed.options);
  } catch (const std::exception& e) {
    fmt::print(stderr, "snake-console: fatal: {}\n", e.what());
    return EXIT_FAILURE;
  }
}
