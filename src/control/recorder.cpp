// The session recorder: hands ticks from the control thread to a writer thread that writes the
// CSV recording and the flight-recorder files. (Over 500 lines: the lock-free hand-off, the row
// format and the write-failure handling share the ring's invariants, so they stay in one file.)

#include "snake/control/recorder.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <optional>
#include <string>
#include <system_error>
#include <utility>

namespace snake {

namespace {

/// In the order format_row() writes them.
constexpr std::array<std::string_view, 9> kModuleGroups = {
    "desired_deg_",   "goal_deg_", "present_deg_", "current_ma_", "voltage_v_",
    "temperature_c_", "error_",    "stale_",       "clamp_"};

constexpr int kAngleDecimals = 4;
constexpr int kParamDecimals = 4;
// 2.69 mA steps (X-series): two decimals keep every reading exactly, so a replay shows the same
// whole milliamperes as the live console did (one decimal rounded twice, -91.46 -> -91.5 -> -92).
constexpr int kCurrentDecimals = 2;
constexpr int kVoltageDecimals = 1;  // the servos report 0.1 V steps
constexpr int kTemperatureDecimals = 1;
constexpr int kTimeDecimals = 6;
constexpr int kLateMsDecimals = 3;
constexpr int kWorldMetreDecimals = 4;  // 0.1 mm
constexpr int kHeadingDecimals = 2;     // microseconds, like the 6 decimals of the times in seconds

/// A full buffer is written out at once rather than growing without bound while catching up.
constexpr std::size_t kWriteChunk = 64 * 1024;
constexpr std::int64_t kFlushIntervalNs = 100'000'000;
constexpr auto kIdlePoll = std::chrono::milliseconds(2);

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void append_uint(std::string& out, std::uint64_t v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void append_int(std::string& out, std::int64_t v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

/// Fixed decimals. NaN becomes an empty field (pandas and PlotJuggler read it as missing).
void append_fixed(std::string& out, double v, int decimals) {
  if (std::isnan(v)) return;
  if (std::isinf(v)) {
    out += v > 0 ? "inf" : "-inf";
    return;
  }
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  if (r.ec != std::errc{}) {
    // Only absurd magnitudes do not fit; keep them readable rather than lose them.
    const int n = std::snprintf(buf, sizeof buf, "%.*e", decimals, v);
    out.append(buf, static_cast<std::size_t>(std::clamp(n, 0, static_cast<int>(sizeof buf) - 1)));
    return;
  }
  // "-0.0000" would read as a sign flip in a plot of a signal that is really at rest.
  const char* digits = buf[0] == '-' ? buf + 1 : buf;
  const bool all_zero = std::all_of(digits, static_cast<const char*>(r.ptr),
                                    [](char c) { return c == '0' || c == '.'; });
  const char* start = all_zero ? digits : buf;
  out.append(start, static_cast<std::size_t>(r.ptr - start));
}

/// Inside a quoted field: quotes doubled; line breaks become spaces so every row stays one line
/// (tail -f, grep, PlotJuggler's line reader).
void append_escaped(std::string& out, std::string_view s) {
  for (const char c : s) {
    if (c == '"') {
      out += "\"\"";
    } else if (c == '\n' || c == '\r') {
      out += ' ';
    } else {
      out += c;
    }
  }
}

/// A field, quoted only when it has to be.
void append_field(std::string& out, std::string_view s) {
  if (s.find_first_of(",\"\n\r") == std::string_view::npos) {
    out += s;
    return;
  }
  out += '"';
  append_escaped(out, s);
  out += '"';
}

void append_doubles(std::string& out, const std::vector<double>& v, int decimals) {
  for (const double x : v) {
    out += ',';
    append_fixed(out, x, decimals);
  }
}

void append_bytes(std::string& out, const std::vector<std::uint8_t>& v) {
  for (const std::uint8_t x : v) {
    out += ',';
    append_uint(out, x);
  }
}

bool sized_for(const TickRecord& r, std::size_t n, std::size_t params) {
  return r.params.size() == params && r.param_count <= params && r.desired_deg.size() == n &&
         r.goal_deg.size() == n && r.present_deg.size() == n && r.current_ma.size() == n &&
         r.voltage_v.size() == n && r.temperature_c.size() == n && r.error_bits.size() == n &&
         r.stale.size() == n && r.clamp_bits.size() == n && r.contact.size() == n;
}

std::string errno_text() {
  return std::strerror(errno);
}

/// Why `folder` (missing) could not be created, empty when it could: its nearest existing
/// ancestor must be a folder this process may write in. Nothing is created.
std::string why_uncreatable(const std::filesystem::path& folder) {
  std::error_code ec;
  std::filesystem::path ancestor = std::filesystem::absolute(folder, ec).parent_path();
  while (!ancestor.empty() && !std::filesystem::exists(ancestor, ec)) {
    if (ancestor == ancestor.parent_path()) break;
    ancestor = ancestor.parent_path();
  }
  std::string why = "'";
  why += ancestor.string();
  if (!std::filesystem::is_directory(ancestor, ec)) {
    why += "' is not a folder";
  } else if (::access(ancestor.c_str(), W_OK | X_OK) != 0) {
    why += "': ";
    why += errno_text();
  } else {
    why.clear();
  }
  return why;
}

/// Creates `folder` and its missing parents, each 0700 as the XDG spec asks of state folders.
/// Empty on success, else why not.
std::string make_folder(const std::filesystem::path& folder) {
  std::filesystem::path prefix;
  for (const std::filesystem::path& part : folder) {
    prefix /= part;
    if (::mkdir(prefix.c_str(), 0700) != 0 && errno != EEXIST) return errno_text();
  }
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) return "not a folder";
  return {};
}

/// Writes all of `data` unless the file refuses; returns how much was written (errno says why
/// when short).
std::size_t write_all(int fd, std::string_view data) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return done;
    }
    if (n == 0) {
      errno = EIO;
      return done;
    }
    done += static_cast<std::size_t>(n);
  }
  return done;
}

}  // namespace

std::size_t RecorderConfig::max_params() const {
  std::size_t n = 0;
  for (const std::vector<std::string>& names : param_names) n = std::max(n, names.size());
  return n;
}

std::vector<std::string> Recorder::param_columns(const RecorderConfig& config) {
  std::vector<std::string> columns;
  for (const std::vector<std::string>& names : config.param_names) {
    for (const std::string& name : names) {
      if (std::find(columns.begin(), columns.end(), name) == columns.end()) {
        columns.push_back(name);
      }
    }
  }
  return columns;
}

std::string Recorder::csv_header(const RecorderConfig& config) {
  std::string h =
      "t_s,tick,state,gait,source_kind,gait_time_s,phase_deg,speed,direction,on_side,late_ms,"
      "overruns";
  if (config.world) h += ",x_m,y_m,heading_deg";
  for (const std::string& name : param_columns(config)) {
    h += ',';
    append_field(h, name);
  }
  for (const std::string_view group : kModuleGroups) {
    for (std::size_t n = 0; n < config.modules; ++n) {
      h += ',';
      h += group;
      append_uint(h, n);
    }
  }
  if (config.world) {
    for (std::size_t n = 0; n < config.modules; ++n) {
      h += ",contact_";
      append_uint(h, n);
    }
  }
  h += ",events";
  return h;
}

std::unique_ptr<Recorder> Recorder::open(RecorderConfig config, std::string& error) {
  if (config.param_names.size() != config.gait_names.size()) {
    error = "recorder: " + std::to_string(config.param_names.size()) +
            " parameter name lists for " + std::to_string(config.gait_names.size()) + " gaits";
    return nullptr;
  }
  if (config.capacity_ticks == 0) {
    error = "recorder: capacity_ticks must be at least 1";
    return nullptr;
  }
  // Without a recording there is no folder the operator chose: the caller must name one.
  if (config.flight_dir.empty() && config.path.empty()) {
    error = "recorder: no folder for flight recorder files";
    return nullptr;
  }
  const std::filesystem::path parent = std::filesystem::path(config.path).parent_path();
  const std::string csv_folder = parent.empty() ? std::string(".") : parent.string();
  if (config.flight_dir.empty()) config.flight_dir = csv_folder;
  const bool beside_csv = !config.path.empty() && config.flight_dir == csv_folder;
  if (config.metadata.started_utc.empty()) {
    config.metadata.started_utc = iso8601_utc(std::chrono::system_clock::now());
  }
  // Found out now rather than at the moment of a fault, when the dump is needed.
  std::error_code ec;
  if (config.create_flight_dir && !std::filesystem::is_directory(config.flight_dir, ec)) {
    const std::string why = why_uncreatable(config.flight_dir);
    if (!why.empty()) {
      error = "cannot create the flight recorder folder '" + config.flight_dir + "': " + why;
      return nullptr;
    }
  } else if (!std::filesystem::is_directory(config.flight_dir, ec)) {
    error = beside_csv && !config.path.empty()
                ? "cannot create recording '" + config.path + "': folder '" + config.flight_dir +
                      "' does not exist"
                : "recorder: flight recorder folder '" + config.flight_dir + "' does not exist";
    return nullptr;
  }

  std::unique_ptr<Recorder> recorder(new Recorder(std::move(config)));
  const RecorderConfig& c = recorder->config_;
  if (!c.path.empty()) {
    // Any file the operator names may be written, a device such as /dev/null included. O_NONBLOCK
    // only for the open: a FIFO without a reader is an error now instead of a hang; writes
    // block as usual, on the writer thread.
    const int fd = ::open(c.path.c_str(),
                          O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOCTTY | O_NONBLOCK, 0666);
    if (fd < 0) {
      error =
          "cannot create recording '" + c.path + "': " +
          (errno == ENXIO ? std::string("a FIFO (named pipe) that nothing reads") : errno_text());
      return nullptr;
    }
    recorder->csv_fd_ = fd;
    const int flags = ::fcntl(fd, F_GETFL);
    if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
    const std::string line = recorder->header_ + '\n';
    // Written at once so a viewer started right away sees the columns.
    if (write_all(fd, line) != line.size()) {
      error = "cannot write recording '" + c.path + "': " + errno_text();
      return nullptr;
    }
    recorder->csv_bytes_ = line.size();
    // Metadata only beside a file: /dev/null or a FIFO has no folder of its own to hold it.
    struct stat info {};
    if (::fstat(fd, &info) == 0 && S_ISREG(info.st_mode)) {
      const std::string sidecar = sidecar_path(c.path);
      const std::string json = metadata_json(
          c.metadata, std::filesystem::path(c.path).filename().string(), c.gait_names, c.modules);
      if (!write_text_file(sidecar, json)) {
        error = "cannot write recording metadata '" + sidecar + "': " + errno_text();
        return nullptr;
      }
    }
  }
  recorder->last_flush_ns_ = steady_ns();
  if (c.start_writer) recorder->writer_ = std::thread([r = recorder.get()] { r->writer_main(); });
  return recorder;
}

Recorder::Recorder(RecorderConfig config) : config_(std::move(config)) {
  header_ = csv_header(config_);
  const std::vector<std::string> columns = param_columns(config_);
  columns_.resize(config_.param_names.size());
  for (std::size_t g = 0; g < columns_.size(); ++g) {
    const std::vector<std::string>& names = config_.param_names[g];
    columns_[g].assign(columns.size(), -1);
    for (std::size_t c = 0; c < columns.size(); ++c) {
      // The first of a repeated name wins, as the gait's own lookup by path would find it.
      const auto it = std::find(names.begin(), names.end(), columns[c]);
      if (it != names.end()) columns_[g][c] = static_cast<int>(it - names.begin());
    }
  }
  param_column_count_ = columns.size();
  max_params_ = config_.max_params();
  slots_.resize(config_.capacity_ticks);
  for (TickRecord& slot : slots_) slot.resize(config_.modules, max_params_);
  history_.resize(config_.flight_ticks);
  history_ticks_.resize(config_.flight_ticks);
  // A row is about 10 characters per number; reserving spares the writer regrowing strings.
  const std::size_t row_guess = 256 + config_.modules * 90 + param_column_count_ * 12;
  for (std::string& row : history_) row.reserve(row_guess);
  scratch_row_.reserve(row_guess);
  buffer_.reserve(kWriteChunk + row_guess);
  pending_events_.reserve(kEventCapacity);
}

Recorder::~Recorder() {
  close();
}

bool Recorder::record(const TickRecord& record) {
  if (closed_.load(std::memory_order_relaxed) || !sized_for(record, config_.modules, max_params_)) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  const std::size_t head = head_.load(std::memory_order_relaxed);
  if (head - tail_.load(std::memory_order_acquire) == slots_.size()) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  // Same-sized vectors: copy-assignment reuses their storage, no allocation.
  slots_[head % slots_.size()] = record;
  head_.store(head + 1, std::memory_order_release);
  return true;
}

bool Recorder::record_event(const ControlEvent& event) {
  if (closed_.load(std::memory_order_relaxed) || !events_.push(event)) {
    events_dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  return true;
}

void Recorder::request_flight_dump(std::string_view reason) {
  if (closed_.load(std::memory_order_relaxed)) return;
  ControlEvent request;
  request.set_text(reason);
  // Not a tick number: the ring position after the newest record, where the dump ends.
  request.tick = head_.load(std::memory_order_relaxed);
  // A full queue means eight dumps are already pending (a fault latches once until cleared, so
  // this takes a storm of clears); the newest pending one holds most of these ticks.
  (void)flight_requests_.push(request);
}

std::uint64_t Recorder::close() {
  if (closed_.exchange(true, std::memory_order_acq_rel)) return ticks_written();
  stop_.store(true, std::memory_order_release);
  if (writer_.joinable()) writer_.join();
  service(true);
  close_csv();
  return ticks_written();
}

std::string Recorder::last_flight_path() const {
  const std::lock_guard lock(status_mutex_);
  return last_flight_path_;
}

std::string Recorder::error() const {
  const std::lock_guard lock(status_mutex_);
  return error_;
}

void Recorder::writer_main() {
  // Polling keeps the producer free of any lock or notify; 2 ms is well under a tick's budget
  // of lag and costs nothing measurable.
  while (!stop_.load(std::memory_order_acquire)) {
    if (!service(false)) std::this_thread::sleep_for(kIdlePoll);
  }
}

bool Recorder::service(bool final) {
  bool busy = false;
  while (const std::optional<ControlEvent> request = flight_requests_.pop()) {
    // Every tick recorded before the request belongs in the dump, and none after it: the file
    // ends at the tick of the fault however late the writer serves it.
    const auto position = static_cast<std::size_t>(request->tick);
    drain_ticks(position);
    write_flight_file(request->text_view(), position);
    busy = true;
  }
  busy = drain_ticks() > 0 || busy;
  // Rows go out in chunks (drain_ticks writes a full one at once), and at least every 100 ms.
  const std::int64_t now = steady_ns();
  if (final || now - last_flush_ns_ >= kFlushIntervalNs) {
    write_buffer();
    last_flush_ns_ = now;
  }
  if (final) {
    // Events whose tick never came have no row to go on.
    drain_events();
    events_dropped_.fetch_add(pending_events_.size(), std::memory_order_relaxed);
    pending_events_.clear();
  }
  return busy;
}

std::size_t Recorder::drain_ticks(std::size_t limit) {
  const std::size_t newest = head_.load(std::memory_order_acquire);
  const std::size_t tail_now = tail_.load(std::memory_order_relaxed);
  // `limit` may be behind the tail already: rows taken before the request was seen.
  const std::size_t head = std::min(newest, std::max(limit, tail_now));
  // The producer queues a tick's events before the tick, so every event up to the newest tick
  // below is visible now.
  drain_events();
  std::size_t tail = tail_now;
  std::size_t taken = 0;
  for (; tail != head; ++taken) {
    const TickRecord& record = slots_[tail % slots_.size()];
    std::string& row = history_.empty() ? scratch_row_ : history_[history_next_];
    format_row(record, row);
    if (!history_.empty()) {
      history_ticks_[history_next_] = record.tick;
      history_next_ = (history_next_ + 1) % history_.size();
      history_size_ = std::min(history_size_ + 1, history_.size());
    }
    tail_.store(++tail, std::memory_order_release);
    if (csv_fd_ >= 0) {
      buffer_ += row;
      ++rows_in_buffer_;
      if (buffer_.size() >= kWriteChunk) write_buffer();
    } else {
      ticks_written_.fetch_add(1, std::memory_order_release);
    }
  }
  return taken;
}

void Recorder::drain_events() {
  while (const std::optional<ControlEvent> event = events_.pop()) pending_events_.push_back(*event);
}

void Recorder::format_row(const TickRecord& r, std::string& out) {
  out.clear();
  append_fixed(out, r.t_s, kTimeDecimals);
  out += ',';
  append_uint(out, r.tick);
  out += ',';
  out += motion_state_name(r.state);
  out += ',';
  if (r.gait < config_.gait_names.size()) {
    append_field(out, config_.gait_names[r.gait]);
  } else {
    append_uint(out, r.gait);
  }
  out += ',';
  append_field(out, r.gait < config_.source_kinds.size() ? config_.source_kinds[r.gait]
                                                         : std::string_view("gait"));
  out += ',';
  append_fixed(out, r.gait_time_s, kTimeDecimals);
  out += ',';
  append_fixed(out, r.phase_deg, kParamDecimals);
  out += ',';
  append_fixed(out, r.speed, kParamDecimals);
  out += ',';
  append_int(out, r.direction);
  out += r.on_side ? ",1," : ",0,";
  append_fixed(out, r.late_s * 1000.0, kLateMsDecimals);
  out += ',';
  append_uint(out, r.overruns);
  if (config_.world) {
    out += ',';
    append_fixed(out, r.x_m, kWorldMetreDecimals);
    out += ',';
    append_fixed(out, r.y_m, kWorldMetreDecimals);
    out += ',';
    append_fixed(out, r.heading_deg, kHeadingDecimals);
  }

  const std::size_t count = std::min(r.param_count, r.params.size());
  if (r.gait < columns_.size()) {
    for (const int index : columns_[r.gait]) {
      out += ',';
      if (index >= 0 && static_cast<std::size_t>(index) < count) {
        append_fixed(out, r.params[static_cast<std::size_t>(index)], kParamDecimals);
      }
    }
  } else {
    // A gait index the recorder was not told about: its values have no named columns.
    out.append(param_column_count_, ',');
  }

  append_doubles(out, r.desired_deg, kAngleDecimals);
  append_doubles(out, r.goal_deg, kAngleDecimals);
  append_doubles(out, r.present_deg, kAngleDecimals);
  append_doubles(out, r.current_ma, kCurrentDecimals);
  append_doubles(out, r.voltage_v, kVoltageDecimals);
  append_doubles(out, r.temperature_c, kTemperatureDecimals);
  append_bytes(out, r.error_bits);
  append_bytes(out, r.stale);
  append_bytes(out, r.clamp_bits);
  if (config_.world) append_bytes(out, r.contact);

  out += ',';
  // Ticks that never arrive (a renumbered tick counter) must not hold events back forever.
  const bool flush_all = pending_events_.size() >= kEventCapacity;
  bool any = false;
  for (const ControlEvent& e : pending_events_) {
    if (!flush_all && e.tick > r.tick) continue;
    out += any ? " | " : "\"";
    any = true;
    out += event_kind_name(e.kind);
    out += ": ";
    append_escaped(out, e.text_view());
  }
  if (any) {
    out += '"';
    std::erase_if(pending_events_,
                  [&](const ControlEvent& e) { return flush_all || e.tick <= r.tick; });
  }
  out += '\n';
}

void Recorder::write_flight_file(std::string_view reason, std::size_t position) {
  const std::size_t cap = history_.size();
  // Rows taken after the request (the writer drained before it saw it) stay out of the file.
  const std::size_t tail = tail_.load(std::memory_order_relaxed);
  const std::size_t newer = tail > position ? tail - position : 0;
  const std::size_t rows = history_size_ > newer ? history_size_ - newer : 0;
  const std::size_t first = (history_next_ + cap - history_size_) % std::max<std::size_t>(cap, 1);
  const std::uint64_t last_tick = rows == 0 ? 0 : history_ticks_[(first + rows - 1) % cap];
  std::string name = "flight-";
  append_int(name, static_cast<std::int64_t>(std::time(nullptr)));
  name += "-tick";
  append_uint(name, last_tick);
  const std::filesystem::path dir(config_.flight_dir);
  if (config_.create_flight_dir) {
    const std::string why = make_folder(dir);
    if (!why.empty()) {
      fail("cannot create the flight recorder folder '" + config_.flight_dir + "': " + why);
      return;
    }
  }
  std::string path;
  std::FILE* file = nullptr;
  // Two dumps in the same second of the same tick must not overwrite each other.
  for (int k = 0; k < 100 && file == nullptr; ++k) {
    std::string file_name = name;
    if (k > 0) {
      file_name += '-';
      append_int(file_name, k);
    }
    file_name += ".csv";
    path = (dir / file_name).string();
    file = std::fopen(path.c_str(), "wx");
    if (file == nullptr && errno != EEXIST) break;
  }
  if (file == nullptr) {
    fail("cannot create flight recorder file '" + path + "': " + errno_text());
    return;
  }
  std::string text = header_;
  text += '\n';
  for (std::size_t i = 0; i < rows; ++i) text += history_[(first + i) % cap];
  const bool written = std::fwrite(text.data(), 1, text.size(), file) == text.size();
  if (std::fclose(file) != 0 || !written) {
    fail("cannot write flight recorder file '" + path + "': " + errno_text());
    return;
  }
  FlightInfo flight;
  flight.reason = std::string(reason);
  flight.written_utc = iso8601_utc(std::chrono::system_clock::now());
  flight.ticks = rows;
  flight.first_tick = rows == 0 ? 0 : history_ticks_[first];
  flight.last_tick = last_tick;
  const std::string sidecar = sidecar_path(path);
  const std::string json =
      metadata_json(config_.metadata, std::filesystem::path(path).filename().string(),
                    config_.gait_names, config_.modules, &flight);
  if (!write_text_file(sidecar, json)) {
    fail("cannot write flight recorder metadata '" + sidecar + "': " + errno_text());
    return;
  }
  {
    const std::lock_guard lock(status_mutex_);
    last_flight_path_ = path;
  }
  flight_dumps_.fetch_add(1, std::memory_order_release);
}

bool Recorder::write_text_file(const std::string& path, std::string_view text) {
  std::FILE* file = std::fopen(path.c_str(), "w");
  if (file == nullptr) return false;
  const bool written = std::fwrite(text.data(), 1, text.size(), file) == text.size();
  const int saved = errno;
  if (std::fclose(file) != 0) return false;
  if (!written) errno = saved;
  return written;
}

void Recorder::write_buffer() {
  if (buffer_.empty()) return;
  if (csv_fd_ >= 0 && !csv_failed_) {
    const std::size_t written = write_all(csv_fd_, buffer_);
    if (written == buffer_.size()) {
      csv_bytes_ += written;
      ticks_written_.fetch_add(rows_in_buffer_, std::memory_order_release);
    } else {
      const std::string reason = errno_text();
      // Keep the whole rows that reached the file and cut the partial one, so that the file
      // ends at a row boundary and ticks_written() counts exactly its rows. (Cutting fails on a
      // device, which has no length; nothing is lost by trying.)
      const std::string_view sent(buffer_.data(), written);
      const std::size_t last_newline = sent.rfind('\n');
      const std::size_t whole = last_newline == std::string_view::npos ? 0 : last_newline + 1;
      const auto rows = static_cast<std::uint64_t>(
          std::count(sent.begin(), sent.begin() + static_cast<std::ptrdiff_t>(whole), '\n'));
      if (whole < written) (void)::ftruncate(csv_fd_, static_cast<off_t>(csv_bytes_ + whole));
      csv_bytes_ += whole;
      ticks_written_.fetch_add(rows, std::memory_order_release);
      csv_failed_ = true;
      fail("cannot write recording '" + config_.path + "': " + reason + " after " +
           std::to_string(ticks_written()) +
           " rows; the recording stops there (the file ends at the last whole row)");
    }
  }
  buffer_.clear();
  rows_in_buffer_ = 0;
}

void Recorder::close_csv() {
  if (csv_fd_ < 0) return;
  if (::close(csv_fd_) != 0 && !csv_failed_) {
    fail("cannot write recording '" + config_.path + "': " + errno_text());
  }
  csv_fd_ = -1;
}

void Recorder::fail(std::string message) {
  {
    const std::lock_guard lock(status_mutex_);
    if (error_.empty()) error_ = std::move(message);
  }
  // After the text, so that whoever sees failed() finds the reason.
  failed_.store(true, std::memory_order_release);
}

}  // namespace snake
