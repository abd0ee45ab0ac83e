// The command line's options as plain data, checked by command_line.cpp.
#pragma once

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace snake::app {

/// How a headless or scripted run leaves the robot when it ends by itself (not after a signal
/// or latched in a fault, which keep the stop policy's result).
enum class RunEnd {
  Hold,    ///< the gait ramped to rest, torque on with the last pose, Bus Watchdog off
  Disarm,  ///< torque off: the robot goes limp
};

/// Everything the command line can say. Names mirror the flags.
struct Options {
  std::string robot = "robots/snake16.toml";
  /// --gaits DIR: that folder alone; none: the shipped, user and ./gaits folders merged.
  std::optional<std::string> gaits;
  std::optional<std::string> gait;
  std::vector<std::string> set;  ///< AXIS.KEY=VALUE
  bool headless = false;
  std::optional<double> duration_s;
  RunEnd end = RunEnd::Hold;
  double rate_hz = 100.0;
  double stale_timeout_ms = 100.0;  ///< feedback older than this, with torque on, is a fault
  double input_lease_ms = 300.0;    ///< held motion stops this long after the last repeat
  /// The first press's lease: a keyboard waits 250-660 ms before it auto-repeats.
  double input_first_lease_ms = 700.0;
  bool fast = false;
  bool on_side = false;  ///< the robot has rolled onto its side
  /// --record [FILE]: "" (a bare --record) writes a new file in recording_folder.
  std::optional<std::string> record;
  /// Where a bare --record writes: config.toml's recording_folder, else the state folder's
  /// recordings/ (user_settings.cpp fills it in).
  std::string recording_folder;
  std::uint64_t seed = 1;

  std::optional<std::string> port;  ///< real servos (or the emulator) here; none = dry run
  bool dry_run = false;             ///< --dry-run: simulated servos even if config.toml has a port
  std::vector<std::string> ports;   ///< every --port, one per bus (port is the first)
  std::optional<int> baud;          ///< overrides the robot profile's
  bool fix_return_delay = false;
  bool list_ports = false;

  bool no_joystick = false;  ///< keyboard only: SDL is not started
  bool list_joysticks = false;
  std::optional<std::string> controller_db;  ///< SDL game-controller mappings file

  // Faults of the dry run's simulated servos, to rehearse what goes wrong.
  double sim_drop = 0.0;
  double sim_corrupt = 0.0;
  std::vector<int> sim_silent;
  std::vector<int> sim_overheat;
  /// The dry run's body on the ground: the locomotion model, its ground, its servos' heat.
  bool sim_no_locomotion = false;
  std::optional<std::string> terrain;  ///< a terrain file: the ground's friction
  double sim_heat_scale = 1.0;
  double sim_ambient_c = 28.0;

  /// --evaluate [GAITS...]: each gait (none named: every gait) run headless on the dry run's
  /// locomotion model for --duration (default 10 s), a table of where it went and what it cost.
  bool evaluate = false;
  std::vector<std::string> evaluate_gaits;
  bool csv = false;  ///< --evaluate's table as CSV

  std::optional<std::string> script;
  std::string keymap = "keymaps/default.toml";
  bool list_actions = false;
  bool list_gaits = false;
  std::optional<std::string> describe_gait;
  std::vector<std::string> check;
  /// --fit SEQUENCE.toml --out GAIT.toml [--harmonics K]: a differentiable gait fitted to a
  /// sequence's joint trajectories. harmonics 0: the fewest that fit within 2 degrees (up to 6).
  std::optional<std::string> fit;
  std::optional<std::string> out;
  int harmonics = 0;

  /// --replay FILE.csv: the console driven by a recording (or a flight record); nothing is sent
  /// to any servo.
  std::optional<std::string> replay;

  /// --report FILE.csv --out FILE.html (or "-"): the recording's run report, one HTML page.
  std::optional<std::string> report;

  // --- installation and the user's configuration (issue 15) ---
  std::optional<std::string> config_file;  ///< --config FILE instead of the user's config.toml
  bool no_config = false;                  ///< --no-config: the built-in defaults only
  bool print_config = false;
  bool list_keymaps = false;
  bool list_robots = false;

  // --- replay to the robot (issue 14) ---
  /// --play-recording FILE.csv: the recording's goals as one more motion source
  /// ("replay:FILE.csv", kind "replay"), played on the robot like any gait: after arming, and in
  /// the console after a confirmation.
  std::optional<std::string> play_recording;
};

/// Parses argv. Returns the options, or the exit status to end with after CLI11 has printed help,
/// the version or a usage error (status 2).
struct ParsedCommandLine {
  std::optional<Options> options;
  int exit_status = 0;
  std::set<std::string> given;  ///< the flags the command line gave ("--robot"), for config.toml
};
ParsedCommandLine parse_command_line(int argc, char** argv);

/// "snake-console 0.1.0 (revision 6c327dd1a2b3)": --version's line.
std::string version_text(const std::string& program);

}  // namespace snake::app
