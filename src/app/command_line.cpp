// The command line: every flag, its range and its help text; every number is checked here.

#include <CLI/CLI.hpp>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <optional>
#include <string>
#include <system_error>

#include "options.hpp"
#include "snake/core/build_info.hpp"

namespace snake::app {
namespace {

/// "1000", "0.5", "1e+06": the bounds as a reader expects them in a message.
std::string bound_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

/// Reads all of `text` as a finite double (std::from_chars: no locale, no leading '+', no hex).
/// NaN and the infinities are refused here because every range check written as
/// `v < min || v > max` lets NaN through.
std::optional<double> finite_number(const std::string& text) {
  double v = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc{} || ptr != end || !std::isfinite(v)) return std::nullopt;
  return v;
}

/// A finite number in [min, max] (or (min, max] when `above_min`). CLI11 names the flag in
/// front of the message: "--rate: 'nan' is not a number from 1 to 1000".
CLI::Validator finite_in(double min, double max, bool above_min = false) {
  const std::string range = above_min
                                ? "more than " + bound_text(min) + " and at most " + bound_text(max)
                                : "from " + bound_text(min) + " to " + bound_text(max);
  return CLI::Validator(
      [min, max, above_min, range](std::string& text) -> std::string {
        const std::optional<double> v = finite_number(text);
        if (v && (above_min ? *v > min : *v >= min) && *v <= max) return {};
        return "'" + text + "' is not a number " + range;
      },
      above_min ? "(" + bound_text(min) + ", " + bound_text(max) + "]"
                : "[" + bound_text(min) + ", " + bound_text(max) + "]");
}

/// Decimal digits only, within std::uint64_t: CLI11 alone would wrap "-1" around to 2^64 - 1.
CLI::Validator unsigned_integer() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::uint64_t v = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, v);
        if (!text.empty() && ec == std::errc{} && ptr == end) return {};
        return "'" + text + "' is not a whole number from 0 to 18446744073709551615";
      },
      "");
}

/// AXIS.KEY=VALUE with a finite VALUE. The parameter's own range is checked once the gait is
/// known (main.cpp); refusing NaN and infinities here keeps that check sound.
CLI::Validator gait_assignment() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const auto eq = text.find('=');
        if (eq == std::string::npos || eq == 0) {
          return "'" + text + "' is not AXIS.KEY=VALUE (e.g. lateral.amplitude_deg=35)";
        }
        if (!finite_number(text.substr(eq + 1))) {
          return "'" + text + "': '" + text.substr(eq + 1) + "' is not a finite number";
        }
        return {};
      },
      "");
}

// Beyond any run worth asking for, and small enough that duration * rate stays an exact tick
// count.
constexpr double kMaxDurationS = 1e6;

}  // namespace

std::string version_text(const std::string& program) {
  return program + " " + std::string(build_version()) + " (revision " +
         std::string(source_revision()) + ")";
}

ParsedCommandLine parse_command_line(int argc, char** argv) {
  Options o;
  CLI::App cli{"snake-console: drive modular snake robots with the gaits of the CMU snake.",
               "snake-console"};
  cli.set_version_flag("--version", version_text("snake-console"));
  cli.add_option("--robot", o.robot,
                 "robot profile: a name (snake16: robots/snake16.toml, see --list-robots) or a "
                 "TOML file")
      ->capture_default_str();
  cli.add_option("--gaits", o.gaits,
                 "a directory of gait files (TOML) instead of the merged shipped, user and "
                 "./gaits folders");
  cli.add_option("--gait", o.gait, "gait to run, by its name (see --list-gaits)");
  cli.add_option("--set", o.set,
                 "override a gait parameter before starting, e.g. "
                 "--set lateral.amplitude_deg=35, or a sequence's, e.g. --set stair_height_mm=90 "
                 "(repeatable)")
      ->type_name("AXIS.KEY=VALUE")
      ->check(gait_assignment())
      ->take_all();
  cli.add_flag("--headless", o.headless, "run without the terminal UI");
  cli.add_option("--duration", o.duration_s,
                 "seconds to run headless (default 10; a script runs to its last step)")
      ->check(finite_in(0.0, kMaxDurationS, true));
  std::string end_text = "hold";
  CLI::Option* end =
      cli.add_option("--end", end_text,
                     "how a headless or scripted run leaves the robot: hold (the gait ramped to "
                     "rest, torque on, holding the last pose) or disarm (torque off, limp). A run "
                     "stopped by a signal or latched in a fault keeps the stop policy's result. "
                     "In the console a script's end changes nothing: the operator stays in charge")
          ->check(CLI::IsMember({"hold", "disarm"}).description(""))
          ->type_name("hold|disarm")
          ->capture_default_str();
  cli.add_option("--rate", o.rate_hz, "control rate in Hz (1..1000)")
      ->check(finite_in(1.0, 1000.0))
      ->capture_default_str();
  cli.add_option("--stale-timeout", o.stale_timeout_ms,
                 "ms: a servo's feedback older than this, with torque on, stops the robot")
      ->check(finite_in(10.0, 2000.0))
      ->capture_default_str();
  cli.add_option("--input-lease", o.input_lease_ms,
                 "ms: motion started by a held key stops this long after the last key repeat")
      ->check(finite_in(50.0, 5000.0))
      ->capture_default_str();
  cli.add_option("--input-first-lease", o.input_first_lease_ms,
                 "ms: the first press of a held key lasts this long, covering the keyboard's "
                 "delay before it repeats (250-660 ms)")
      ->check(finite_in(50.0, 5000.0))
      ->capture_default_str();
  cli.add_flag("--fast", o.fast, "dry run only: do not keep real time (same ticks, same results)");
  cli.add_flag("--on-side", o.on_side,
               "the robot lies on its side: swap the roles of vertical and lateral modules");
  std::string record_text;
  CLI::Option* record =
      cli.add_option("--record", record_text,
                     "write every tick to this CSV file; without a file name, to a new "
                     "timestamped file in the recording folder (see --print-config)")
          ->type_name("[FILE]")
          ->expected(0, 1);
  cli.add_option("--seed", o.seed, "seed for the simulated servos")
      ->check(unsigned_integer())
      ->capture_default_str();
  cli.add_option("--port", o.ports,
                 "serial port of the servo bus (or the emulator's link); once per bus of a "
                 "profile with several [[bus]] (in its order; a bus's own 'port' otherwise); "
                 "without it, a dry run against simulated servos")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->type_name("PORT");
  cli.add_flag("--dry-run", o.dry_run,
               "simulated servos, even when config.toml names a port (the default without one)");
  cli.add_option("--baud", o.baud, "bus baud rate (default: the robot profile's)")
      ->check(CLI::IsMember({9600, 57600, 115200, 1000000, 2000000, 3000000, 4000000, 4500000}));
  cli.add_flag("--fix-return-delay", o.fix_return_delay,
               "set the servos' Return Delay Time to 0 when it is not (torque off)");
  cli.add_flag("--list-ports", o.list_ports, "list the serial ports and exit");
  cli.add_flag("--no-joystick", o.no_joystick, "keyboard only: do not start SDL's gamepad support");
  cli.add_flag("--list-joysticks", o.list_joysticks,
               "list the connected gamepads and joysticks (name, GUID, mapping, power) and exit");
  cli.add_option("--controller-db", o.controller_db,
                 "SDL game-controller mappings for pads SDL does not know (gamecontrollerdb.txt)")
      ->check(CLI::ExistingFile);
  cli.add_option("--sim-drop", o.sim_drop, "dry run: probability that a servo reply is lost")
      ->check(finite_in(0.0, 1.0));
  cli.add_option("--sim-corrupt", o.sim_corrupt,
                 "dry run: probability that a servo reply arrives damaged")
      ->check(finite_in(0.0, 1.0));
  cli.add_option("--sim-silent", o.sim_silent, "dry run: servo ids that never answer")
      ->delimiter(',')
      ->check(CLI::Range(0, 252));
  cli.add_option("--sim-overheat", o.sim_overheat, "dry run: servo ids that overheat")
      ->delimiter(',')
      ->check(CLI::Range(0, 252));
  cli.add_flag("--sim-no-locomotion", o.sim_no_locomotion,
               "dry run: servos without a body on the ground (no locomotion model: no world view, "
               "no gravity loads)");
  cli.add_option("--terrain", o.terrain,
                 "dry run: the ground's friction from this terrain file (robots/terrains/)")
      ->type_name("FILE");
  cli.add_option("--sim-heat-scale", o.sim_heat_scale,
                 "dry run: multiply the servos' I^2 R heating, to rehearse derating and the "
                 "thermal stop in minutes (0..1000)")
      ->check(finite_in(0.0, 1000.0))
      ->capture_default_str();
  cli.add_option("--sim-ambient-c", o.sim_ambient_c,
                 "dry run: the air temperature the servos start at and cool towards, deg C")
      ->check(finite_in(-20.0, 60.0))
      ->capture_default_str();
  CLI::Option* evaluate =
      cli.add_option("--evaluate", o.evaluate_gaits,
                     "run each gait named (default: every gait) headless on the dry run's "
                     "locomotion model for --duration (default 10 s) and print where it went "
                     "and what it cost; --set, --terrain and --seed apply; exits")
          ->type_name("[GAIT...]")
          ->expected(0, -1);
  cli.add_flag("--csv", o.csv, "--evaluate prints CSV instead of a table");
  cli.add_option("--script", o.script,
                 "play timed operator actions from this TOML file (schema = 1, [[step]] tables); "
                 "headless, the run ends with the script, per --end; in the console a script's "
                 "end changes nothing");
  cli.add_option("--keymap", o.keymap,
                 "key bindings of the console: a name (default, vim: keymaps/NAME.toml, see "
                 "--list-keymaps) or a TOML file")
      ->capture_default_str();
  cli.add_flag("--list-keymaps", o.list_keymaps,
               "list the keymaps (name, where found, file) and exit");
  cli.add_flag("--list-robots", o.list_robots,
               "list the robot profiles (name, where found, file) and exit");
  cli.add_option("--config", o.config_file,
                 "read settings from this file instead of $XDG_CONFIG_HOME/snake-console/"
                 "config.toml")
      ->type_name("FILE")
      ->check(CLI::ExistingFile);
  cli.add_flag("--no-config", o.no_config, "ignore config.toml: the built-in defaults only");
  cli.add_flag("--print-config", o.print_config,
               "print the settings (command line over config.toml over the defaults), where "
               "each came from and the folders files are looked up in, and exit");
  cli.add_flag("--list-actions", o.list_actions,
               "list the operator actions (keymaps, scripts) and exit");
  cli.add_flag("--list-gaits", o.list_gaits, "list the gaits and exit");
  cli.add_option("--describe-gait", o.describe_gait,
                 "print a gait's parameters, ranges and pre-flight check, and exit");
  cli.add_option("--check", o.check,
                 "validate robot, gait, keymap or script files, print diagnostics, and exit; "
                 "scripts and keymaps are checked against --gaits, --robot and --gait")
      ->type_name("FILE...");
  cli.add_option("--fit", o.fit,
                 "fit a sum of sines per axis to a sequence file's joint trajectories and write "
                 "it as a gait file (--out), print the fit error per module, and exit")
      ->type_name("SEQUENCE.toml");
  cli.add_option("--out", o.out,
                 "where --fit writes the fitted gait (never overwritten), or where --report "
                 "writes the page (- for standard output)")
      ->type_name("FILE");
  cli.add_option("--harmonics", o.harmonics,
                 "sines per axis for --fit, 1 to 8 (default: the fewest that fit within 2 deg)")
      ->check(CLI::Range(1, 8));
  cli.add_option("--replay", o.replay,
                 "the console driven by a recording or flight record instead of the robot: the "
                 "same views, play, pause, step, seek, jump to events; nothing is sent to any "
                 "servo")
      ->type_name("FILE.csv");
  // --report: a recording as one HTML page.
  cli.add_option("--report", o.report,
                 "write a recording's (or flight record's) run report to --out as one "
                 "self-contained HTML page: metadata, a timeline of states and events, per "
                 "module plots, the trail; exits")
      ->type_name("FILE.csv");
  // --- replay to the robot (issue 14) ---
  cli.add_option("--play-recording", o.play_recording,
                 "a recorded run's goals as one more motion source, replay:FILE.csv: played on "
                 "the robot like any gait (arm, select, start; the console asks first); headless "
                 "without --script or --gait it is the gait played")
      ->type_name("FILE.csv");

  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return {std::nullopt, cli.exit(e), {}};
  } catch (const CLI::CallForVersion& e) {
    return {std::nullopt, cli.exit(e), {}};
  } catch (const CLI::ParseError& e) {
    std::cerr << "snake-console: error: " << e.what() << "\n\n" << cli.help();
    return {std::nullopt, 2, {}};
  }
  ParsedCommandLine parsed;
  for (const CLI::Option* opt : cli.get_options()) {
    if (opt->count() != 0) parsed.given.insert(opt->get_name());
  }
  if (record->count() != 0) o.record = record_text;
  if (!o.ports.empty()) o.port = o.ports.front();
  if (o.dry_run && o.port) {
    std::cerr << "snake-console: error: --dry-run and --port: one or the other\n\n" << cli.help();
    return {std::nullopt, 2, {}};
  }
  if (o.no_config && o.config_file) {
    std::cerr << "snake-console: error: --no-config and --config: one or the other\n\n"
              << cli.help();
    return {std::nullopt, 2, {}};
  }
  for (const std::string& port : o.ports) {
    if (port.empty()) {
      std::cerr << "snake-console: error: --port needs a serial port, e.g. /dev/ttyUSB0\n\n"
                << cli.help();
      return {std::nullopt, 2, {}};
    }
  }
  if (o.fast && o.port) {
    std::cerr << "snake-console: error: --fast is for dry runs: real servos keep real time\n\n"
              << cli.help();
    return {std::nullopt, 2, {}};
  }
  if (o.fast && !o.headless) {
    std::cerr << "snake-console: error: --fast needs --headless (the console keeps real time)\n\n"
              << cli.help();
    return {std::nullopt, 2, {}};
  }
  if (o.report && (o.fit || o.replay)) {
    std::cerr << "snake-console: error: --report is a command of its own: not with "
              << (o.fit ? "--fit" : "--replay") << "\n\n"
              << cli.help();
    return {std::nullopt, 2, {}};
  }
  if (o.report && !o.out) {
    std::cerr << "snake-console: error: --report needs --out FILE.html (or --out - for standard "
                 "output): nothing is written to the current folder unasked\n\n"
              << cli.help();
    return {std::nullopt, 2, {}};
  }
  if (o.fit.has_value() != o.out.has_value() && !o.report) {
    std::cerr << "snake-console: error: --fit and --out go together: --fit SEQUENCE.toml --out "
                 "GAIT.toml\n\n"
              << cli.help();
    return {std::nullopt, 2, {}};
  }
  o.evaluate = evaluate->count() != 0;
  // A bare --evaluate (every gait) reaches here as one empty name.
  std::erase(o.evaluate_gaits, std::string());
  if (o.evaluate && o.port) {
    std::cerr << "snake-console: error: --evaluate runs the dry run's model, not real servos "
                 "(drop --port)\n\n"
              << cli.help();
    return {std::nullopt, 2, {}};
  }
  if (o.csv && !o.evaluate) {
    std::cerr << "snake-console: error: --csv is for --evaluate\n\n" << cli.help();
    return {std::nullopt, 2, {}};
  }
  if (o.port && (o.terrain || o.sim_no_locomotion)) {
    std::cerr << "snake-console: error: --terrain and --sim-no-locomotion are for dry runs\n\n"
              << cli.help();
    return {std::nullopt, 2, {}};
  }
  if (o.evaluate && o.sim_no_locomotion) {
    std::cerr << "snake-console: error: --evaluate needs the locomotion model: drop "
                 "--sim-no-locomotion\n\n"
              << cli.help();
    return {std::nullopt, 2, {}};
  }
  if (o.harmonics != 0 && !o.fit) {
    std::cerr << "snake-console: error: --harmonics is for --fit\n\n" << cli.help();
    return {std::nullopt, 2, {}};
  }
  if (o.replay) {
    const char* clash = o.port       ? "--port"
                        : o.record   ? "--record"
                        : o.script   ? "--script"
                        : o.headless ? "--headless"
                        : o.evaluate ? "--evaluate"
                        : o.fit      ? "--fit"
                                     : nullptr;
    if (clash != nullptr) {
      std::cerr << "snake-console: error: --replay plays a recording on the screen only: it "
                   "takes no "
                << clash << "\n\n"
                << cli.help();
      return {std::nullopt, 2, {}};
    }
  }
  // --- replay to the robot (issue 14) ---
  if (o.play_recording && (o.replay || o.report || o.evaluate || o.fit)) {
    std::cerr << "snake-console: error: --play-recording plays a recording on the robot: it "
                 "takes no "
              << (o.replay     ? "--replay"
                  : o.report   ? "--report"
                  : o.evaluate ? "--evaluate"
                               : "--fit")
              << "\n\n"
              << cli.help();
    return {std::nullopt, 2, {}};
  }
  o.end = end_text == "disarm" ? RunEnd::Disarm : RunEnd::Hold;
  if (end->count() != 0 && !o.headless) {
    std::cerr << "snake-console: error: --end needs --headless (in the console the operator "
                 "ends the run; a script's end changes nothing)\n\n"
              << cli.help();
    return {std::nullopt, 2, {}};
  }
  parsed.options = o;
  return parsed;
}

}  // namespace snake::app
