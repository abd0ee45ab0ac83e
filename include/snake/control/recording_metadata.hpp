// What a recording's sidecar JSON says about its run: the metadata, its JSON text, its file name.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace snake {

/// What the run was, for the sidecar JSON beside every recording (the `--record` CSV and each
/// flight-recorder file), so that the CSV itself stays plain: one header line, then rows.
struct RecordingMetadata {
  std::string robot_name;
  std::string robot_file;  ///< the robot profile's path
  /// The gaits' source files, indexed like RecorderConfig::gait_names (empty: not from a file).
  std::vector<std::string> gait_files;
  std::string selected_gait;  ///< the gait chosen at start; empty when none was
  std::string version;        ///< the program's version (SNAKE_VERSION)
  /// Wall clock at the start of the run, ISO 8601 UTC; empty = when Recorder::open() runs.
  std::string started_utc;
  std::vector<std::string> command_line;  ///< argv, the program's name first
};

/// What only a flight-recorder file's sidecar has.
struct FlightInfo {
  std::string reason;       ///< why it was written (the fault)
  std::string written_utc;  ///< ISO 8601 UTC
  std::uint64_t ticks = 0;  ///< rows in the file
  std::uint64_t first_tick = 0;
  std::uint64_t last_tick = 0;
};

/// "2026-12-12T05:44:43.123Z": ISO 8601, UTC, milliseconds.
std::string iso8601_utc(std::chrono::system_clock::time_point t);

/// Appends `s` as a JSON string literal: quotes and backslashes escaped, control characters as
/// \n, \t, ... or \u00XX, and every byte that is not part of valid UTF-8 (a file name in another
/// encoding) as \ufffd, so that any JSON reader takes the file.
void append_json_string(std::string& out, std::string_view s);

/// The sidecar of the recording named `file` (its file name, not its folder): a JSON object with
/// "schema", "kind" ("recording" or, with `flight`, "flight"), "file", "program", "version",
/// "started_utc", "command_line" (array), "robot" ({"name", "file"}), "modules",
/// "selected_gait" (null when none), "gaits" ([{"name", "file"}], `gait_names` paired with
/// metadata.gait_files) and, for a flight file, "flight" ({"reason", "written_utc", "ticks",
/// "first_tick", "last_tick"}). Ends with a newline.
std::string metadata_json(const RecordingMetadata& metadata, std::string_view file,
                          const std::vector<std::string>& gait_names, std::size_t modules,
                          const FlightInfo* flight = nullptr);

/// Where the sidecar of the recording at `recording` goes: `<recording>.json` ("run.csv" ->
/// "run.csv.json"), which names its CSV whatever the CSV's own extension.
std::string sidecar_path(std::string_view recording);

}  // namespace snake
