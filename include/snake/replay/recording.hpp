// A recording read back: the CSV the recorder writes (a --record file or a flight record), with
// its sidecar JSON when there is one, for the replay console, replay to the robot and the report.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "snake/control/loop_snapshot.hpp"
#include "snake/control/tick_record.hpp"

namespace snake {

/// One event of a recording (its row's `events` column, split at " | ").
struct RecordedEvent {
  double t_s = 0.0;
  std::uint64_t tick = 0;
  std::size_t row = 0;  ///< index into Recording::rows of the row it was written with
  EventKind kind = EventKind::Info;
  std::string text;
};

/// A whole recording in memory. Columns are found by name, so every layout the recorder has
/// written loads: the current one, the one before per-path parameter columns (base parameter
/// columns plus "extra_params", no voltage) and the first (no source_kind or phase_deg). What an
/// older layout lacks is NaN (voltage, phase) or its default ("gait" for the kind), said in
/// `notes`.
struct Recording {
  std::string path;
  std::size_t modules = 0;
  /// The recording has the body's place on the ground (x_m, y_m, heading_deg, contact_N).
  bool world = false;
  /// The motion sources in the order their names first appear in the `gait` column; each row's
  /// TickRecord::gait indexes them. Kinds are "gait", "sequence", "replay"...
  std::vector<std::string> source_names;
  std::vector<std::string> source_kinds;
  /// Every parameter path with a column (or, in the older layout, named in extra_params), in
  /// column order. Each row's TickRecord::params has one value per entry (NaN where the row left
  /// it empty), param_count = param_columns.size().
  std::vector<std::string> param_columns;
  /// Per source, the param_columns it filled in any of its rows, in column order: the source's
  /// parameters as the console lists them.
  std::vector<std::vector<std::size_t>> source_params;
  /// One per CSV row, in file order; every one sized resize(modules, param_columns.size()).
  /// late_s is late_ms / 1000. NaN angles, currents and temperatures stay NaN.
  std::vector<TickRecord> rows;
  /// Every event, in file order.
  std::vector<RecordedEvent> events;
  /// With world: the path length the centre of mass has travelled up to each row (metres).
  std::vector<double> travelled_m;
  /// How the file was read when it is not the current layout, one sentence each.
  std::vector<std::string> notes;

  // From the sidecar `<path>.json`, when it exists (empty otherwise).
  std::string robot_name;
  std::string robot_file;
  std::string version;
  std::string started_utc;
  std::string flight_reason;  ///< a flight record's reason, empty for a --record file

  bool empty() const { return rows.empty(); }
  double start_s() const { return rows.empty() ? 0.0 : rows.front().t_s; }
  double end_s() const { return rows.empty() ? 0.0 : rows.back().t_s; }
  /// The last row at or before `t_s` (0 before the first, the last after the end).
  std::size_t row_at(double t_s) const;
};

/// Reads the recording at `path` (and its sidecar). Nothing, with `error` set, when the file
/// cannot be read or is not a recording: "FILE:LINE:COL: what is wrong" for a malformed row or
/// field (a number that does not parse, is not finite or is out of range, a row with the wrong
/// number of fields, an unknown state), "FILE: ..." for a header without the columns every
/// layout has (t_s, tick, state, gait, goal_deg_0...). A file cut in its last row (a crash while
/// recording) loads without that row, said in notes.
std::optional<Recording> read_recording(const std::string& path, std::string& error);
/// The same from text already in memory (`path` names it in messages; no sidecar is read).
std::optional<Recording> parse_recording(std::string_view text, const std::string& path,
                                         std::string& error);

/// What the console shows at row `row` of `recording`: state, source, its parameters (in
/// source_params order, target = value), the angles and feedback, clamp bits, the world, the
/// newest LoopSnapshot::kEvents events up to that row, lamps derived from them (torque on while
/// armed, running or stopping; feedback_ok while no reading is stale; clamp_count); the rate
/// measured from the rows' times. What a recording does not keep (bus counters, jitter, the
/// lease) is zero. `out` is resized for the recording; after the first call this allocates only
/// when the recording changes.
void replay_snapshot(const Recording& recording, std::size_t row, LoopSnapshot& out);

}  // namespace snake
