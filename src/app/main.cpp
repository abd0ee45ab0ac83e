// snake-console's composition root: parse the command line, load the files, run what was asked.

#include <fmt/core.h>

#include <unistd.h>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <memory>

#include "bus_factory.hpp"
#include "console_run.hpp"
#include "evaluate_command.hpp"
#include "file_lookup.hpp"
#include "fit_command.hpp"
#include "headless_run.hpp"
#include "options.hpp"
#include "play_recording.hpp"
#include "replay_command.hpp"
#include "report_command.hpp"
#include "reports.hpp"
#include "session.hpp"
#include "settings_command.hpp"
#include "snake/bus/dynamixel_bus.hpp"
#include "snake/config/gait_loader.hpp"
#include "snake/config/keymap_loader.hpp"
#include "snake/config/robot_loader.hpp"
#include "snake/config/script_loader.hpp"
#include "snake/config/terrain_loader.hpp"
#include "snake/config/user_config.hpp"
#include "snake/control/actions.hpp"
#include "snake/core/process_clock.hpp"
#include "snake/gait/gait_params.hpp"
#include "snake/gamepad/gamepad_service.hpp"
#include "snake/serial/latency_timer.hpp"
#include "snake/serial/open_transport.hpp"
#include "snake/serial/port_list.hpp"
#include "snake/sim/sim_bus.hpp"

namespace {

using namespace snake;

constexpr int kUsageError = 2;

/// Cleared by SIGINT, SIGTERM and SIGHUP: the run stops (per the stop policy), flushes its
/// recording and restores the terminal. A lock-free atomic is what a handler may touch.
std::atomic<bool> g_keep_going{true};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void on_signal(int) {
  g_keep_going.store(false);
}

void install_signal_handlers() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaction(sig, &action, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
}

void print_action_list() {
  std::size_t width = 0;
  for (const ActionInfo& a : action_table()) width = std::max(width, a.usage.size());
  for (const ActionInfo& a : action_table())
    fmt::print("{:<{}}  {}\n", a.usage, width, a.description);
}

/// Loads --script and checks what the loader cannot: gait names, parameter paths and servo ids.
std::optional<std::vector<TimedCommand>> load_script(
    const std::string& path, const RunTarget& target,
    const std::vector<std::string>& more_sources = {}) {
  Loaded<Script> script = load_script_file(path);
  Diagnostics problems = script.diagnostics;
  std::vector<TimedCommand> steps;
  if (script.value) {
    // Every gait, parameter, value and servo the script names must exist in this run and be in
    // range, reported at its line:col, before anything moves.
    const Diagnostics against = check_script_against(*script.value, target, path, more_sources);
    problems.insert(problems.end(), against.begin(), against.end());
    for (const Script::Step& step : script.value->steps) steps.push_back({step.at_s, step.command});
  }
  if (!problems.empty()) {
    app::print_diagnostics(problems);
    return std::nullopt;
  }
  return steps;
}
constexpr const char* kDemoGait = "sidewinding";

void print_unknown_gait(const std::string& name, const GaitLibrary& gaits) {
  fmt::print(stderr, "snake-console: error: no gait named '{}'; known gaits:", name);
  for (const std::string& n : gaits.names()) fmt::print(stderr, " {}", n);
  fmt::print(stderr, "\n");
}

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
  if (!(std::isfinite(value) && value >= param->range.min && value <= param->range.max)) {
    fmt::print(stderr, "snake-console: error: --set '{}': {} is outside [{:g}, {:g}]\n", assignment,
               value, param->range.min, param->range.max);
    return false;
  }
  *param->value = value;
  return true;
}

/// --set NAME=VALUE on a sequence: one of its named parameters, within its range.
bool apply_sequence_set(SequenceSpec& sequence, const std::string& assignment) {
  const auto eq = assignment.find('=');
  const std::string name = assignment.substr(0, eq);
  const std::string text = eq == std::string::npos ? std::string() : assignment.substr(eq + 1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (eq == std::string::npos || ec != std::errc() || end != text.data() + text.size() ||
      text.empty()) {
    fmt::print(stderr, "snake-console: error: --set '{}': expected NAME=VALUE with a number\n",
               assignment);
    return false;
  }
  for (SequenceParam& p : sequence.params) {
    if (p.name != name) continue;
    if (!(std::isfinite(value) && value >= p.range.min && value <= p.range.max)) {
      fmt::print(stderr, "snake-console: error: --set '{}': {} is outside [{:g}, {:g}]\n",
                 assignment, value, p.range.min, p.range.max);
      return false;
    }
    p.value = value;
    return true;
  }
  fmt::print(stderr, "snake-console: error: --set '{}': sequence '{}' has no parameter '{}'\n",
             assignment, sequence.name, name);
  fmt::print(stderr, "  (snake-console --describe-gait {} lists them)\n", sequence.name);
  return false;
}

/// The dry run as the command line sets it up: seed, faults, the body's ground, the heat.
SimBusOptions sim_bus_options(const app::Options& o, const std::optional<Terrain>& terrain) {
  SimBusOptions options;
  options.seed = o.seed;
  options.faults.drop_probability = o.sim_drop;
  options.faults.corrupt_probability = o.sim_corrupt;
  for (int id : o.sim_silent) options.faults.silent_ids.push_back(static_cast<std::uint8_t>(id));
  for (int id : o.sim_overheat) options.overheat_ids.push_back(static_cast<std::uint8_t>(id));
  options.locomotion = !o.sim_no_locomotion;
  if (terrain) {
    options.friction_along = terrain->friction_along;
    options.friction_across = terrain->friction_across;
  }
  options.heat_scale = o.sim_heat_scale;
  options.ambient_c = o.sim_ambient_c;
  return options;
}

/// --evaluate: the gaits named (none: every gait of the library), each with --set applied.
int evaluate(const app::Options& o, const RobotModel& robot, const GaitLibrary& library,
             const SimBusOptions& sim) {
  std::vector<GaitSpec> gaits;
  if (o.evaluate_gaits.empty()) {
    gaits = library.gaits;
  } else {
    for (const std::string& name : o.evaluate_gaits) {
      const GaitSpec* gait = library.find(name);
      if (gait == nullptr) {
        if (library.find_sequence(name) != nullptr) {
          fmt::print(stderr,
                     "snake-console: error: --evaluate {}: a sequence waits for its operator "
                     "at gates; --evaluate runs gaits\n",
                     name);
        } else {
          print_unknown_gait(name, library);
        }
        return kUsageError;
      }
      gaits.push_back(*gait);
    }
  }
  for (GaitSpec& gait : gaits) {
    for (const std::string& s : o.set) {
      if (!apply_set(gait, s)) return kUsageError;
    }
  }
  return app::run_evaluate(o, robot, gaits, sim);
}

int run(const app::Options& o, const app::FileLookup& lookup,
        const std::vector<std::string>& argv) {
  if (o.report) return app::run_report(o);
  if (!o.check.empty()) {
    // Scripts and keymaps are checked against the run they would drive: the gait folder, the
    // robot and the first gait this command line gives.
    const Loaded<RobotModel> robot = load_robot_file(o.robot);
    const Loaded<GaitLibrary> library = load_gait_folders(
        lookup.gait_folders(o.gaits), robot.value ? robot.value->module_count() : 16,
        robot.value ? robot.value->even_module_axis : Axis::Vertical);
    if (o.gait && library.value && library.value->find(*o.gait) == nullptr &&
        library.value->find_sequence(*o.gait) == nullptr) {
      print_unknown_gait(*o.gait, *library.value);
      return kUsageError;
    }
    return app::check_files(o.check, {library.value ? &*library.value : nullptr,
                                      robot.value ? &*robot.value : nullptr, o.gait.value_or("")});
  }
  if (o.list_actions) {
    print_action_list();
    return 0;
  }
  if (o.list_ports) {
    for (const std::string& line : format_port_list(list_ports())) fmt::print("{}\n", line);
    return 0;
  }
  if (o.list_joysticks) {
    GamepadOptions pad_options;
    pad_options.controller_db = o.controller_db.value_or("");
    GamepadOpenResult pads = GamepadService::open(pad_options);
    for (const Diagnostic& d : pads.diagnostics) fmt::print(stderr, "{}\n", format_diagnostic(d));
    if (!pads.service) {
      fmt::print(stderr, "snake-console: error: {}\n", pads.error);
      return 1;
    }
    fmt::print("{}", pads.service->list_joysticks());
    return pads.diagnostics.empty() ? 0 : 2;
  }

  Loaded<RobotModel> robot = load_robot_file(o.robot);
  const Loaded<GaitLibrary> gaits = load_gait_folders(
      lookup.gait_folders(o.gaits), robot.value ? robot.value->module_count() : 16,
      robot.value ? robot.value->even_module_axis : Axis::Vertical);
  if (!robot.ok() || !gaits.ok()) {
    app::print_diagnostics(robot.diagnostics);
    app::print_diagnostics(gaits.diagnostics);
    return kUsageError;
  }
  // --- replay to the robot (issue 14): checked before anything else uses it ---
  std::optional<app::PlayedRecording> played;
  if (o.play_recording) {
    played = app::load_played_recording(*o.play_recording, *robot.value);
    if (!played) return kUsageError;
  }
  if (o.list_gaits) {
    app::print_gait_list(*gaits.value);
    if (played) app::print_played_recording(*played);
    return 0;
  }
  if (o.fit) return app::run_fit(o, *robot.value, *gaits.value);
  if (o.replay) {
    install_signal_handlers();
    return app::run_replay(o, *robot.value, *gaits.value, g_keep_going);
  }
  std::optional<Terrain> terrain;
  if (o.terrain) {
    Loaded<Terrain> loaded =
        load_terrain_file(lookup.locate(named_file(*o.terrain, "robots/terrains")));
    if (!loaded.ok()) {
      app::print_diagnostics(loaded.diagnostics);
      return kUsageError;
    }
    terrain = std::move(*loaded.value);
  }
  if (o.evaluate) return evaluate(o, *robot.value, *gaits.value, sim_bus_options(o, terrain));

  // Without a script or --gait, a run with --play-recording plays the recording.
  const std::string gait_name = o.describe_gait.value_or(
      o.gait.value_or(played && !o.script ? played->name : std::string(kDemoGait)));
  const GaitSpec* found = gaits.value->find(gait_name);
  const SequenceSpec* found_sequence = gaits.value->find_sequence(gait_name);
  const bool plays_replay = played && gait_name == played->name;
  if (found == nullptr && found_sequence == nullptr && !plays_replay) {
    print_unknown_gait(gait_name, *gaits.value);
    return kUsageError;
  }
  if (plays_replay) {
    if (!o.set.empty()) {
      fmt::print(stderr, "snake-console: error: --set '{}': {} has no parameters\n", o.set[0],
                 played->name);
      return kUsageError;
    }
    if (o.describe_gait) {
      app::print_played_recording(*played);
      return 0;
    }
  }
  // --set edits the selected gait (or sequence) where the loop will find it.
  std::vector<GaitSpec> library = gaits.value->gaits;
  std::vector<SequenceSpec> sequences = gaits.value->sequences;
  if (found != nullptr) {
    GaitSpec& gait = library[static_cast<std::size_t>(found - gaits.value->gaits.data())];
    for (const std::string& s : o.set) {
      if (!apply_set(gait, s)) return kUsageError;
    }
    if (o.describe_gait) {
      app::print_gait_description(gait, *robot.value);
      return 0;
    }
  } else if (found_sequence != nullptr) {
    SequenceSpec& sequence =
        sequences[static_cast<std::size_t>(found_sequence - gaits.value->sequences.data())];
    for (const std::string& s : o.set) {
      if (!apply_sequence_set(sequence, s)) return kUsageError;
    }
    if (o.describe_gait) return app::print_sequence_description(sequence, *robot.value) ? 0 : 2;
  }
  std::vector<TimedCommand> script;
  if (o.script) {
    auto loaded =
        load_script(lookup.locate(*o.script), {&*gaits.value, &*robot.value, o.gait.value_or("")},
                    played ? std::vector<std::string>{played->name} : std::vector<std::string>{});
    if (!loaded) return kUsageError;
    script = std::move(*loaded);
  }

  Loaded<Keymap> keymap;
  if (!o.headless) {
    if (!isatty(STDIN_FILENO) || !isatty(STDOUT_FILENO)) {
      fmt::print(stderr,
                 "snake-console: error: the console needs a terminal; use --headless to "
                 "run without one\n");
      return kUsageError;
    }
    keymap = load_keymap_file(o.keymap);
    if (!keymap.ok()) {
      app::print_diagnostics(keymap.diagnostics);
      return kUsageError;
    }
  }
  if (o.baud) {
    robot.value->baud = *o.baud;
    for (BusSpec& b : robot.value->buses) b.baud = *o.baud;
  }
  std::vector<std::string> ports;
  if (o.port) {
    std::string why;
    ports = app::bus_ports(*robot.value, o.ports, why);
    if (ports.empty()) {
      fmt::print(stderr, "snake-console: error: {}\n", why);
      return kUsageError;
    }
  }
  const std::unique_ptr<ServoBus> bus =
      o.port ? app::make_serial_bus(*robot.value, ports, o.fix_return_delay)
             : app::make_dry_run_bus(*robot.value, sim_bus_options(o, terrain));
  // Findings about the adapter go to the log with the scan's (an FTDI latency timer of 16 ms
  // caps the loop near 60 Hz).
  std::vector<std::string> notes = gaits.value->skipped;
  // A user's gait hiding a shipped one is worth a line in the log; a folder full of copies
  // (./gaits copied from the shipped ones) one line in all.
  const std::vector<std::string>& hidden = gaits.value->overridden;
  if (hidden.size() <= 3) {
    for (const std::string& line : hidden) notes.push_back("gait folders: " + line);
  } else {
    notes.push_back(
        fmt::format("gait folders: {} gaits hide ones of the same name from an "
                    "earlier folder (snake-console --list-gaits says which)",
                    hidden.size()));
  }
  for (const std::string& port : ports) {
    if (auto warning = latency_warning(port)) notes.push_back(*warning);
  }

  app::HeadlessRunConfig config;
  config.loop.rate_hz = o.rate_hz;
  config.loop.stale_timeout_s = o.stale_timeout_ms / 1e3;
  config.loop.input_lease_s = o.input_lease_ms / 1e3;
  config.loop.input_first_lease_s = o.input_first_lease_ms / 1e3;
  config.fast = o.fast;
  config.orientation = o.on_side ? Orientation::OnSide : Orientation::Upright;
  std::optional<std::string> record = o.record;
  if (record && record->empty()) {
    record = app::new_recording_path(o.recording_folder, gait_name);
    if (!record) return 1;
  }
  config.record = record;
  config.script = script;
  // --- replay to the robot (issue 14) ---
  if (played) {
    config.more_sources = played->sources;
    notes.insert(notes.end(), played->notes.begin(), played->notes.end());
  }
  config.warnings = notes;
  // With a script, --gait only preselects; without one, the run plays that gait.
  config.sequences = std::move(sequences);
  config.gait = o.gait.value_or(o.script ? std::string() : gait_name);
  if (config.gait->empty()) config.gait.reset();
  config.metadata = app::run_metadata(argv, *robot.value, config.gait);
  install_signal_handlers();
  if (o.headless) {
    config.duration_s = o.duration_s;
    config.end = o.end;
    // A replay played by itself lasts as long as it plays, and a second to come to rest.
    if (!o.script && !config.duration_s) {
      config.duration_s = plays_replay ? played->length_s + 1.0 : 10.0;
    }
    return app::run_headless(*robot.value, std::move(library), *bus, config, g_keep_going);
  }

  app::ConsoleRunConfig console;
  console.loop = config.loop;
  console.sequences = config.sequences;
  console.gaits_dir = lookup.gait_save_folder(o.gaits);
  console.orientation = config.orientation;
  console.record = record;
  console.gait = o.gait;
  if (played && !console.gait) console.gait = played->name;  // selected: the start key asks
  console.more_sources = config.more_sources;
  console.script = script;
  console.warnings = notes;
  console.port = o.port.value_or("");
  console.joystick = !o.no_joystick;
  console.controller_db = o.controller_db.value_or("");
  console.metadata = app::run_metadata(argv, *robot.value, o.gait);
  return app::run_interactive(*robot.value, std::move(library), *bus, *keymap.value, console,
                              g_keep_going);
}

}  // namespace

int main(int argc, char** argv) {
  const app::ParsedCommandLine parsed = app::parse_command_line(argc, argv);
  if (!parsed.options) return parsed.exit_status;
  try {
    app::Options o = *parsed.options;
    const app::FileLookup lookup = app::FileLookup::for_this_process();
    if (const int status = app::settle_options(o, parsed.given, lookup); status >= 0) return status;
    return run(o, lookup, std::vector<std::string>(argv, argv + argc));
  } catch (const std::exception& e) {
    fmt::print(stderr, "snake-console: fatal: {}\n", e.what());
    return EXIT_FAILURE;
  }
}
