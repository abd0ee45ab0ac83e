#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "snake/control/recording_metadata.hpp"
#include "snake/control/tick_record.hpp"
#include "snake/core/spsc_queue.hpp"

namespace snake {

/// What a Recorder writes and where.
struct RecorderConfig {
  /// The CSV recording; empty = no CSV (the flight recorder still runs).
  std::string path;
  /// Length of every TickRecord's per-module vectors.
  std::size_t modules = 0;
  /// Indexed by TickRecord::gait: the motion sources' names, and their kinds ("gait", ...;
  /// "gait" for all when empty).
  std::vector<std::string> gait_names;
  std::vector<std::string> source_kinds;
  /// Per gait, the names (paths) of TickRecord::params in order, e.g. "lateral.amplitude_deg".
  /// Any number: every record's params are sized for the longest list (max_params()). Each
  /// distinct path is one CSV column; a value beyond its gait's names has none.
  std::vector<std::vector<std::string>> param_names;
  /// True: the recording has the body's place on the ground (x_m, y_m, heading_deg after
  /// overruns, contact_N after clamp_N): the dry run, whose bus models it.
  bool world = false;
  /// How many of the most recent ticks a flight-recorder file holds.
  std::size_t flight_ticks = 200;
  /// Where flight-recorder files go (an existing folder); empty = the CSV's folder (the one its
  /// path names, "." for a bare file name). Without a CSV it must be given: open() fails
  /// otherwise, rather than writing into whatever the current folder is.
  std::string flight_dir;
  /// True: flight_dir may be missing; the first dump creates it (mode 0700, with parents), so a
  /// run that never faults leaves no folder behind. open() still checks it could be created.
  bool create_flight_dir = false;
  /// For the sidecar `<file>.json` beside the CSV and beside each flight file.
  RecordingMetadata metadata;
  /// Ticks the hand-off ring holds before record() refuses: 8192 is about 80 s at 100 Hz, far
  /// more than the writer ever lags (milliseconds) unless the disk stalls. Each slot is
  /// preallocated at open(): about 1.4 kB for 16 modules plus 8 bytes per parameter of the
  /// largest gait, so ~12 MB by default.
  std::size_t capacity_ticks = 8192;
  /// The length of the longest param_names list: every TickRecord given to record() must be
  /// resize(modules, max_params()).
  std::size_t max_params() const;

  /// Tests only: false leaves the writer thread unstarted, so the ring fills deterministically;
  /// close() then drains and writes everything on the calling thread.
  bool start_writer = true;
};

/// The session recorder: a CSV row per control tick (readable by pandas and PlotJuggler) and a
/// flight recorder that keeps the last RecorderConfig::flight_ticks ticks in memory and writes
/// them to their own file on request (the control loop asks when a fault latches).
///
/// The control thread hands records over through bounded lock-free rings (record(),
/// record_event(), request_flight_dump() never block, lock or allocate); a writer thread formats
/// and writes them, flushing at least every 100 ms so `tail -f` sees progress. Nothing is lost
/// silently: every refused record is counted in dropped().
///
/// CSV (the recording and every flight file alike): the header is the first line (no comment
/// lines: csv.DictReader and pandas' defaults read it as it is), then one row per accepted tick:
///   t_s,tick,state,gait,source_kind,gait_time_s,phase_deg,speed,direction,on_side,late_ms,
///   overruns, with RecorderConfig::world x_m,y_m,heading_deg, then one column per parameter path
///   (e.g. lateral.amplitude_deg, rear.lateral.phase_deg): the union of all gaits' paths in
///   first-seen order (gait by gait, each gait's in its own order); a row fills its gait's and
///   leaves the others empty. Then per module: desired_deg_N, goal_deg_N, present_deg_N,
///   current_ma_N, voltage_v_N, temperature_c_N, error_N, stale_N, clamp_N (each group for N =
///   0..modules-1), with RecorderConfig::world contact_N (1 where module N touches the ground), and
///   events
///   ("kind: text | kind: text", the events of that tick).
/// state is motion_state_name(), gait the gait's name. Angles and parameters have 4 decimals,
/// current 2 (exact for 2.69 mA steps), voltage and temperature 1, times in seconds 6 (late_ms 3);
/// NaN is an empty field. A stale reading keeps its last value with stale_N = 1. Quoted fields
/// double their quotes; line breaks in texts become spaces, so every row is one line.
///
/// Metadata (robot, gait files, version, start time, command line; for a flight file also its
/// reason) is in a sidecar JSON, `<file>.json` (see metadata_json()): the recording's is written
/// by open() when the CSV is a regular file (not a device or a FIFO), a flight file's right
/// after it.
class Recorder {
 public:
  /// Events the event ring holds before record_event() refuses.
  static constexpr std::size_t kEventCapacity = 1024;
  /// Flight dump requests that may wait for the writer; more are merged into those pending.
  static constexpr std::size_t kFlightRequestCapacity = 8;

  /// Creates the CSV (if any), writes its header and its sidecar JSON, and starts the writer
  /// thread. Null with a message in `error` when the configuration is inconsistent or a file or
  /// folder is unusable.
  static std::unique_ptr<Recorder> open(RecorderConfig config, std::string& error);

  /// close().
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// Control thread only (the single producer). Copies `record` into a preallocated slot; never
  /// blocks or allocates. False, counted in dropped(), when the ring is full, when the record is
  /// not sized resize(RecorderConfig::modules, RecorderConfig::max_params()) (or its
  /// param_count exceeds its params), or after close(). Push a tick's events first.
  bool record(const TickRecord& record);

  /// Control thread only. Queues an event for the row of its tick (or, when that row is already
  /// written, the next one). False, counted in events_dropped(), when the event ring is full.
  bool record_event(const ControlEvent& event);

  /// Control thread only; never blocks. Asks the writer to write the last flight_ticks ticks
  /// recorded before this call (none recorded after it, however late the writer serves it) to
  /// `<flight_dir>/flight-<unix time>-tick<N>.csv` (the CSV's header and rows) and its sidecar
  /// `<that>.json` with `reason` (at most ControlEvent::kTextCapacity - 1 bytes are kept).
  void request_flight_dump(std::string_view reason);

  /// Drains everything still queued, writes it, flushes, closes the files and joins the writer.
  /// Idempotent. Returns ticks_written(). Call from the owning thread once the control thread
  /// no longer records; ticks pushed during close are counted as dropped.
  std::uint64_t close();

  /// Rows written to the CSV so far (without a CSV: ticks taken into the flight recorder).
  /// Any thread.
  std::uint64_t ticks_written() const { return ticks_written_.load(std::memory_order_acquire); }
  /// Ticks refused by record(); 0 in a healthy run, so anything else deserves an error event.
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_acquire); }
  /// Events refused by record_event(), plus events left without a row at close().
  std::uint64_t events_dropped() const { return events_dropped_.load(std::memory_order_acquire); }
  /// Flight-recorder files written so far. Any thread.
  std::uint64_t flight_dumps() const { return flight_dumps_.load(std::memory_order_acquire); }
  /// The folder flight-recorder files go to (fixed at open(); any thread).
  const std::string& flight_dir() const { return config_.flight_dir; }
  /// Path of the newest flight-recorder file, empty before the first. Any thread but the
  /// control thread (takes a mutex the writer holds briefly).
  std::string last_flight_path() const;
  /// True once writing the recording or a flight-recorder file has failed (disk full, I/O
  /// error, folder removed): the CSV then ends at its last whole row and gets no more rows (ticks
  /// are still taken, for the flight recorder); error() says what happened. Lock-free and cheap:
  /// the control thread may call it every tick.
  bool failed() const { return failed_.load(std::memory_order_acquire); }
  /// The first write failure (disk full, folder removed), naming the file, empty while all is
  /// well. Any thread but the control thread.
  std::string error() const;

  /// The CSV header line (without the newline) the recording would have.
  static std::string csv_header(const RecorderConfig& config);

 private:
  /// The parameter columns: every distinct path of RecorderConfig::param_names, first seen
  /// first.
  static std::vector<std::string> param_columns(const RecorderConfig& config);

  explicit Recorder(RecorderConfig config);

  void writer_main();
  /// Writer side: takes every queued tick, serves flight requests, writes the buffer. `final`
  /// also accounts for events that never got a row. True when anything was done.
  bool service(bool final);
  /// Takes the queued ticks up to ring position `limit` (all of them by default).
  std::size_t drain_ticks(std::size_t limit = SIZE_MAX);
  void drain_events();
  void format_row(const TickRecord& record, std::string& out);
  /// The flight file of the rows up to ring position `position` (those before the request).
  void write_flight_file(std::string_view reason, std::size_t position);
  /// Writes `text` to `path` (created or replaced); false with errno set when it cannot.
  static bool write_text_file(const std::string& path, std::string_view text);
  void write_buffer();
  void close_csv();
  void fail(std::string message);

  RecorderConfig config_;
  std::string header_;
  /// Per gait, per parameter column: the index in TickRecord::params of that path, -1 when
  /// the gait has no such parameter.
  std::vector<std::vector<int>> columns_;
  std::size_t max_params_ = 0;
  std::size_t param_column_count_ = 0;
  int csv_fd_ = -1;              ///< the CSV; writer thread only once open() returned
  std::uint64_t csv_bytes_ = 0;  ///< bytes of whole rows (and the header) in the CSV

  // Tick ring: the producer owns head_, the writer owns tail_.
  std::vector<TickRecord> slots_;
  alignas(64) std::atomic<std::size_t> head_{0};
  alignas(64) std::atomic<std::size_t> tail_{0};
  SpscQueue<ControlEvent, kEventCapacity> events_;
  SpscQueue<ControlEvent, kFlightRequestCapacity> flight_requests_;  ///< text = reason

  alignas(64) std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint64_t> events_dropped_{0};
  std::atomic<std::uint64_t> ticks_written_{0};
  std::atomic<std::uint64_t> flight_dumps_{0};
  std::atomic<bool> closed_{false};
  std::atomic<bool> failed_{false};
  static_assert(std::atomic<bool>::is_always_lock_free);
  std::atomic<bool> stop_{false};

  // Writer-only state.
  std::vector<ControlEvent> pending_events_;
  std::string buffer_;
  std::string scratch_row_;  ///< the row when there is no flight history to format it into
  std::uint64_t rows_in_buffer_ = 0;
  std::vector<std::string> history_;  ///< formatted rows, a ring of flight_ticks
  std::vector<std::uint64_t> history_ticks_;
  std::size_t history_next_ = 0;
  std::size_t history_size_ = 0;
  std::int64_t last_flush_ns_ = 0;
  bool csv_failed_ = false;

  mutable std::mutex status_mutex_;  ///< guards the two strings below; never the control thread
  std::string last_flight_path_;
  std::string error_;

  std::thread writer_;
};

}  // namespace snake
