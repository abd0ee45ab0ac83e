#include <CLI/CLI.hpp>

#include <iostream>

#include "options.hpp"

namespace snake::app {

ParsedCommandLine parse_command_line(int argc, char** argv) {
  Options o;
  CLI::App cli{"snake-console: drive modular snake robots with the gaits of the CMU snake.",
               "snake-console"};
  cli.set_version_flag("--version", std::string("snake-console ") + SNAKE_VERSION);
  cli.add_option("--robot", o.robot, "robot profile (TOML)")->capture_default_str();
  cli.add_option("--gaits", o.gaits, "directory of gait files (TOML)")->capture_default_str();
  cli.add_option("--gait", o.gait, "gait to run, by its name (see --list-gaits)");
  cli.add_option("--set", o.set,
                 "override a gait parameter before starting, e.g. "
                 "--set lateral.amplitude_deg=35 (repeatable)")
      ->type_name("AXIS.KEY=VALUE")
      ->take_all();
  cli.add_flag("--headless", o.headless, "run without the terminal UI");
  cli.add_option("--duration", o.duration_s,
                 "seconds to run headless (default 10; a script runs to its last step)")
      ->check(CLI::PositiveNumber);
  cli.add_option("--rate", o.rate_hz, "control rate in Hz (1..1000)")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  cli.add_option("--stale-timeout", o.stale_timeout_ms,
                 "ms: a servo's feedback older than this, with torque on, stops the robot")
      ->check(CLI::Range(10.0, 2000.0))
      ->capture_default_str();
  cli.add_option("--input-lease", o.input_lease_ms,
                 "ms: motion started by a held key stops this long after the last key repeat")
      ->check(CLI::Range(50.0, 5000.0))
      ->capture_default_str();
  cli.add_flag("--fast", o.fast, "dry run only: do not keep real time (same ticks, same results)");
  cli.add_flag("--on-side", o.on_side,
               "the robot lies on its side: swap the roles of vertical and lateral modules");
  cli.add_option("--record", o.record, "write every tick to this CSV file");
  cli.add_option("--seed", o.seed, "seed for the simulated servos")->capture_default_str();
  cli.add_option("--port", o.port,
                 "serial port of the servo bus (or the emulator's link); without it, a dry run "
                 "against simulated servos");
  cli.add_option("--baud", o.baud, "bus baud rate (default: the robot profile's)")
      ->check(CLI::IsMember({9600, 57600, 115200, 1000000, 2000000, 3000000, 4000000, 4500000}));
  cli.add_flag("--fix-return-delay", o.fix_return_delay,
               "set the servos' Return Delay Time to 0 when it is not (torque off)");
  cli.add_flag("--list-ports", o.list_ports, "list the serial ports and exit");
  cli.add_option("--sim-drop", o.sim_drop, "dry run: probability that a servo reply is lost")
      ->check(CLI::Range(0.0, 1.0));
  cli.add_option("--sim-corrupt", o.sim_corrupt,
                 "dry run: probability that a servo reply arrives damaged")
      ->check(CLI::Range(0.0, 1.0));
  cli.add_option("--sim-silent", o.sim_silent, "dry run: servo ids that never answer")
      ->delimiter(',')
      ->check(CLI::Range(0, 252));
  cli.add_option("--sim-overheat", o.sim_overheat, "dry run: servo ids that overheat")
      ->delimiter(',')
      ->check(CLI::Range(0, 252));
  cli.add_option("--script", o.script,
                 "play timed operator actions from this TOML file (schema = 1, [[step]] tables)");
  cli.add_option("--keymap", o.keymap, "key bindings of the console (TOML)")->capture_default_str();
  cli.add_flag("--list-actions", o.list_actions,
               "list the operator actions (keymaps, scripts) and exit");
  cli.add_flag("--list-gaits", o.list_gaits, "list the gaits and exit");
  cli.add_option("--describe-gait", o.describe_gait,
                 "print a gait's parameters, ranges and pre-flight check, and exit");
  cli.add_option("--check", o.check, "validate gait or robot files, print diagnostics, and exit")
      ->type_name("FILE...");

  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return {std::nullopt, cli.exit(e)};
  } catch (const CLI::CallForVersion& e) {
    return {std::nullopt, cli.exit(e)};
  } catch (const CLI::ParseError& e) {
    std::cerr << "snake-console: error: " << e.what() << "\n\n" << cli.help();
    return {std::nullopt, 2};
  }
  if (o.fast && o.port) {
    std::cerr << "snake-console: error: --fast is for dry runs: real servos keep real time\n\n"
              << cli.help();
    return {std::nullopt, 2};
  }
  if (o.fast && !o.headless) {
    std::cerr << "snake-console: error: --fast needs --headless (the console keeps real time)\n\n"
              << cli.help();
    return {std::nullopt, 2};
  }
  return {o, 0};
}

}  // namespace snake::app
