// Reads a recording back: the recorder's CSV (every layout it has written), found by column
// name, checked field by field with file:line:col diagnostics, and its sidecar JSON.
#include "snake/replay/recording.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <system_error>
#include <unordered_map>
#include <utility>

#include "sidecar.hpp"

namespace snake {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// What a header column holds.
enum class Field : std::uint8_t {
  T,
  Tick,
  State,
  Gait,
  SourceKind,
  GaitTime,
  Phase,
  Speed,
  Direction,
  OnSide,
  LateMs,
  Overruns,
  X,
  Y,
  Heading,
  Param,
  ExtraParams,
  Desired,
  Goal,
  Present,
  Current,
  Voltage,
  Temperature,
  Error,
  Stale,
  Clamp,
  Contact,
  Events
};

struct Column {
  Field field = Field::Param;
  std::size_t index = 0;  ///< the module (per-module groups) or the parameter column
};

struct Plausible {
  double lo, hi;
};
// Far beyond anything real, but finite and bounded: a value outside is a corrupt file, not data.
constexpr Plausible kAngle{-3600.0, 3600.0};
constexpr Plausible kCurrent{-1.0e5, 1.0e5};
constexpr Plausible kVoltage{-1.0, 100.0};
constexpr Plausible kTemperature{-100.0, 300.0};
constexpr Plausible kTime{0.0, 1.0e9};
constexpr Plausible kParam{-1.0e9, 1.0e9};
constexpr Plausible kWorld{-1.0e6, 1.0e6};
constexpr Plausible kSpeed{-100.0, 100.0};

const std::unordered_map<std::string_view, Field>& fixed_columns() {
  static const std::unordered_map<std::string_view, Field> m = {
      {"t_s", Field::T},
      {"tick", Field::Tick},
      {"state", Field::State},
      {"gait", Field::Gait},
      {"source_kind", Field::SourceKind},
      {"gait_time_s", Field::GaitTime},
      {"phase_deg", Field::Phase},
      {"speed", Field::Speed},
      {"direction", Field::Direction},
      {"on_side", Field::OnSide},
      {"late_ms", Field::LateMs},
      {"overruns", Field::Overruns},
      {"x_m", Field::X},
      {"y_m", Field::Y},
      {"heading_deg", Field::Heading},
      {"extra_params", Field::ExtraParams},
      {"events", Field::Events}};
  return m;
}

constexpr std::array<std::pair<std::string_view, Field>, 10> kModuleGroups = {{
    {"desired_deg_", Field::Desired},
    {"goal_deg_", Field::Goal},
    {"present_deg_", Field::Present},
    {"current_ma_", Field::Current},
    {"voltage_v_", Field::Voltage},
    {"temperature_c_", Field::Temperature},
    {"error_", Field::Error},
    {"stale_", Field::Stale},
    {"clamp_", Field::Clamp},
    {"contact_", Field::Contact},
}};

std::optional<MotionState> parse_state(std::string_view s) {
  for (const MotionState m : {MotionState::Disarmed, MotionState::Armed, MotionState::Running,
                              MotionState::Stopping, MotionState::Fault, MotionState::EStop}) {
    if (s == motion_state_name(m)) return m;
  }
  if (s == "estop") return MotionState::EStop;  // an early name for the latched stop
  return std::nullopt;
}

std::optional<EventKind> parse_kind(std::string_view s) {
  for (const EventKind k : {EventKind::Info, EventKind::Action, EventKind::Warning,
                            EventKind::Fault, EventKind::Mark}) {
    if (s == event_kind_name(k)) return k;
  }
  return std::nullopt;
}

/// One line split into fields (RFC 4180 quoting; the recorder never breaks a row over lines).
/// Each field remembers the column (1-based) where it starts, for diagnostics.
struct SplitLine {
  std::vector<std::string> fields;
  std::vector<std::size_t> cols;
  bool bad_quote = false;
  std::size_t bad_col = 0;
};

void split_line(std::string_view line, SplitLine& out) {
  out.fields.clear();
  out.cols.clear();
  out.bad_quote = false;
  std::size_t i = 0;
  while (true) {
    out.cols.push_back(i + 1);
    std::string& f = out.fields.emplace_back();
    if (i < line.size() && line[i] == '"') {
      ++i;
      bool closed = false;
      while (i < line.size()) {
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            f += '"';
            i += 2;
            continue;
          }
          closed = true;
          ++i;
          break;
        }
        f += line[i++];
      }
      if (!closed || (i < line.size() && line[i] != ',')) {
        out.bad_quote = true;
        out.bad_col = out.cols.back();
        return;
      }
    } else {
      const std::size_t end = line.find(',', i);
      f.assign(line.substr(i, end == std::string_view::npos ? std::string_view::npos : end - i));
      i = end == std::string_view::npos ? line.size() : end;
    }
    if (i >= line.size()) return;
    ++i;  // the comma
  }
}

class Reader {
 public:
  Reader(std::string_view text, const std::string& path, std::string& error)
      : text_(text), path_(path), error_(error) {}

  std::optional<Recording> read() {
    rec_.path = path_;
    std::string_view header;
    if (!next_line(header) || header.empty()) {
      fail_file("empty file: not a recording");
      return std::nullopt;
    }
    if (!read_header(header)) return std::nullopt;
    std::string_view line;
    while (next_line(line)) {
      if (line.empty() && at_end()) break;
      const bool last = at_end();
      if (!read_row(line, last)) return std::nullopt;
    }
    if (!finish()) return std::nullopt;
    return std::move(rec_);
  }

 private:
  bool at_end() const { return pos_ >= text_.size(); }

  bool next_line(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const std::size_t nl = text_.find('\n', pos_);
    const std::size_t end = nl == std::string_view::npos ? text_.size() : nl;
    line = text_.substr(pos_, end - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    cut_ = nl == std::string_view::npos;
    pos_ = nl == std::string_view::npos ? text_.size() : nl + 1;
    ++line_no_;
    return true;
  }

  bool fail_file(std::string_view what) {
    error_ = path_ + ": " + std::string(what);
    return false;
  }
  bool fail_at(std::size_t col, std::string_view what) {
    error_ = path_ + ":" + std::to_string(line_no_) + ":" + std::to_string(col) + ": " +
             std::string(what);
    return false;
  }

  bool read_header(std::string_view header) {
    split_line(header, split_);
    if (split_.bad_quote) return fail_at(split_.bad_col, "unterminated quote in the header");
    std::vector<bool> seen_fixed(static_cast<std::size_t>(Field::Events) + 1, false);
    std::array<std::vector<bool>, kModuleGroups.size()> seen_module;
    for (std::size_t c = 0; c < split_.fields.size(); ++c) {
      const std::string& name = split_.fields[c];
      Column col;
      if (const auto it = fixed_columns().find(name); it != fixed_columns().end()) {
        col.field = it->second;
        const auto f = static_cast<std::size_t>(col.field);
        if (seen_fixed[f]) return fail_at(split_.cols[c], "column '" + name + "' appears twice");
        seen_fixed[f] = true;
      } else if (const std::optional<Column> m = module_column(name, seen_module, c)) {
        if (m->field == Field::Events) return false;  // error set
        col = *m;
      } else {
        if (name.empty()) return fail_at(split_.cols[c], "a column without a name");
        if (param_index_.contains(name)) {
          return fail_at(split_.cols[c], "column '" + name + "' appears twice");
        }
        col.field = Field::Param;
        col.index = rec_.param_columns.size();
        param_index_.emplace(name, col.index);
        rec_.param_columns.push_back(name);
      }
      columns_.push_back(col);
    }
    for (const std::string_view need : {"t_s", "tick", "state", "gait"}) {
      if (!seen_fixed[static_cast<std::size_t>(fixed_columns().at(need))]) {
        return fail_file("no column '" + std::string(need) +
                         "': not a snake-console recording (its header starts with "
                         "t_s,tick,state,gait)");
      }
    }
    rec_.modules = seen_module[1].size();  // goal_deg_N
    if (rec_.modules == 0) {
      return fail_file("no column 'goal_deg_0': not a snake-console recording");
    }
    for (std::size_t g = 0; g < kModuleGroups.size(); ++g) {
      const std::vector<bool>& s = seen_module[g];
      const bool optional_group =
          kModuleGroups[g].second == Field::Contact || kModuleGroups[g].second == Field::Voltage;
      if (s.empty() && optional_group) continue;
      if (s.size() != rec_.modules || std::find(s.begin(), s.end(), false) != s.end()) {
        return fail_file("the " + std::string(kModuleGroups[g].first) + "N columns are not " +
                         std::to_string(rec_.modules) + " modules 0.." +
                         std::to_string(rec_.modules - 1) + " like goal_deg_N");
      }
    }
    has_kind_ = seen_fixed[static_cast<std::size_t>(Field::SourceKind)];
    has_phase_ = seen_fixed[static_cast<std::size_t>(Field::Phase)];
    has_voltage_ = !seen_module[4].empty();
    has_extra_ = seen_fixed[static_cast<std::size_t>(Field::ExtraParams)];
    const bool has_xy = seen_fixed[static_cast<std::size_t>(Field::X)] &&
                        seen_fixed[static_cast<std::size_t>(Field::Y)] &&
                        seen_fixed[static_cast<std::size_t>(Field::Heading)];
    rec_.world = has_xy && !seen_module[9].empty();
    if (!has_kind_) {
      rec_.notes.push_back(
          "an early layout without source_kind and phase_deg: every source read as a gait");
    } else if (!has_phase_) {
      rec_.notes.push_back("no phase_deg column: phases unknown");
    }
    if (has_extra_) {
      rec_.notes.push_back(
          "the layout before one column per parameter path: parameters read from the base "
          "columns and extra_params");
    }
    if (!has_voltage_) rec_.notes.push_back("no voltage_v_N columns: voltages unknown");
    return true;
  }

  /// A per-module column ("goal_deg_3"); nothing when `name` is not one. Sets error and
  /// returns Field::Events on a duplicate or absurd index.
  std::optional<Column> module_column(const std::string& name,
                                      std::array<std::vector<bool>, kModuleGroups.size()>& seen,
                                      std::size_t c) {
    for (std::size_t g = 0; g < kModuleGroups.size(); ++g) {
      const std::string_view prefix = kModuleGroups[g].first;
      if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
      const std::string_view digits = std::string_view(name).substr(prefix.size());
      std::size_t n = 0;
      const auto r = std::from_chars(digits.data(), digits.data() + digits.size(), n);
      if (r.ec != std::errc{} || r.ptr != digits.data() + digits.size()) continue;
      if (n >= 4096) {
        fail_at(split_.cols[c], "module index in '" + name + "' is out of range");
        return Column{Field::Events, 0};
      }
      std::vector<bool>& s = seen[g];
      if (s.size() <= n) s.resize(n + 1, false);
      if (s[n]) {
        fail_at(split_.cols[c], "column '" + name + "' appears twice");
        return Column{Field::Events, 0};
      }
      s[n] = true;
      return Column{kModuleGroups[g].second, n};
    }
    return std::nullopt;
  }

  /// A number field: empty = NaN (the recorder's missing value); anything else must parse
  /// whole, be finite and lie in `range`.
  bool number(std::size_t f, Plausible range, double& out, std::string_view what) {
    const std::string& s = split_.fields[f];
    if (s.empty()) {
      out = kNaN;
      return true;
    }
    double v = 0.0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc{} || r.ptr != s.data() + s.size()) {
      return fail_at(split_.cols[f], std::string(what) + " '" + s + "' is not a number");
    }
    if (!std::isfinite(v)) {
      return fail_at(split_.cols[f], std::string(what) + " '" + s + "' is not finite");
    }
    if (v < range.lo || v > range.hi) {
      return fail_at(split_.cols[f], std::string(what) + " " + s + " is out of range");
    }
    out = v;
    return true;
  }

  bool whole(std::size_t f, std::uint64_t max, std::uint64_t& out, std::string_view what) {
    const std::string& s = split_.fields[f];
    const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
    if (s.empty() || r.ec != std::errc{} || r.ptr != s.data() + s.size() || out > max) {
      return fail_at(split_.cols[f], std::string(what) + " '" + s + "' is not a whole number 0.." +
                                         std::to_string(max));
    }
    return true;
  }

  std::uint16_t source_index(const std::string& name, const std::string& kind) {
    for (std::size_t i = 0; i < rec_.source_names.size(); ++i) {
      if (rec_.source_names[i] == name) return static_cast<std::uint16_t>(i);
    }
    rec_.source_names.push_back(name);
    rec_.source_kinds.push_back(kind.empty() ? "gait" : kind);
    return static_cast<std::uint16_t>(rec_.source_names.size() - 1);
  }

  bool read_row(std::string_view line, bool last) {
    split_line(line, split_);
    const bool short_row = split_.bad_quote || split_.fields.size() != columns_.size();
    if (short_row) {
      // A crash while recording leaves a partial last row: the rest of the run still loads.
      if (last && cut_) {
        rec_.notes.push_back("the last row (line " + std::to_string(line_no_) +
                             ") was cut short and is left out");
        return true;
      }
      if (split_.bad_quote) return fail_at(split_.bad_col, "unterminated quoted field");
      return fail_at(1, "row has " + std::to_string(split_.fields.size()) + " fields, the header " +
                            std::to_string(columns_.size()));
    }
    if (rec_.rows.size() >= kMaxRows) {
      return fail_at(1, "more than " + std::to_string(kMaxRows) +
                            " rows: too long to replay (split the recording)");
    }
    TickRecord& r = rec_.rows.emplace_back();
    r.resize(rec_.modules, rec_.param_columns.size());
    r.param_count = rec_.param_columns.size();
    std::fill(r.params.begin(), r.params.end(), kNaN);
    r.phase_deg = kNaN;
    r.x_m = r.y_m = r.heading_deg = kNaN;
    std::fill(r.voltage_v.begin(), r.voltage_v.end(), kNaN);
    std::string gait_name, kind;
    std::string events;
    std::vector<std::pair<std::string, double>> extras;
    for (std::size_t f = 0; f < columns_.size(); ++f) {
      const Column& col = columns_[f];
      const std::size_t m = col.index;
      std::uint64_t u = 0;
      double d = 0.0;
      bool ok = true;
      switch (col.field) {
        case Field::T:
          ok = number(f, kTime, r.t_s, "t_s") && need_value(f, r.t_s, "t_s");
          break;
        case Field::Tick:
          ok = whole(f, std::numeric_limits<std::uint64_t>::max(), r.tick, "tick");
          break;
        case Field::State:
          if (const std::optional<MotionState> st = parse_state(split_.fields[f])) {
            r.state = *st;
          } else {
            ok = fail_at(split_.cols[f], "unknown state '" + split_.fields[f] + "'");
          }
          break;
        case Field::Gait:
          gait_name = split_.fields[f];
          break;
        case Field::SourceKind:
          kind = split_.fields[f];
          break;
        case Field::GaitTime:
          ok = number(f, {-1.0e9, 1.0e9}, r.gait_time_s, "gait_time_s");
          break;
        case Field::Phase:
          ok = number(f, {-720.0, 720.0}, r.phase_deg, "phase_deg");
          break;
        case Field::Speed:
          ok = number(f, kSpeed, r.speed, "speed");
          break;
        case Field::Direction:
          ok = number(f, {-1.0, 1.0}, d, "direction");
          r.direction = static_cast<std::int8_t>(d < 0 ? -1 : 1);
          break;
        case Field::OnSide:
          ok = whole(f, 1, u, "on_side");
          r.on_side = u == 1;
          break;
        case Field::LateMs:
          ok = number(f, {-1.0e6, 1.0e9}, d, "late_ms");
          r.late_s = std::isnan(d) ? 0.0 : d / 1000.0;
          break;
        case Field::Overruns:
          ok = whole(f, std::numeric_limits<std::uint64_t>::max(), r.overruns, "overruns");
          break;
        case Field::X:
          ok = number(f, kWorld, r.x_m, "x_m");
          break;
        case Field::Y:
          ok = number(f, kWorld, r.y_m, "y_m");
          break;
        case Field::Heading:
          ok = number(f, {-1.0e9, 1.0e9}, r.heading_deg, "heading_deg");
          break;
        case Field::Param:
          ok = number(f, kParam, r.params[m], rec_.param_columns[m]);
          break;
        case Field::ExtraParams:
          ok = read_extras(f, extras);
          break;
        case Field::Desired:
          ok = number(f, kAngle, r.desired_deg[m], "desired angle");
          break;
        case Field::Goal:
          ok = number(f, kAngle, r.goal_deg[m], "goal angle");
          break;
        case Field::Present:
          ok = number(f, kAngle, r.present_deg[m], "present angle");
          break;
        case Field::Current:
          ok = number(f, kCurrent, r.current_ma[m], "current");
          break;
        case Field::Voltage:
          ok = number(f, kVoltage, r.voltage_v[m], "voltage");
          break;
        case Field::Temperature:
          ok = number(f, kTemperature, r.temperature_c[m], "temperature");
          break;
        case Field::Error:
          ok = whole(f, 255, u, "hardware error");
          r.error_bits[m] = static_cast<std::uint8_t>(u);
          break;
        case Field::Stale:
          ok = whole(f, 1, u, "stale");
          r.stale[m] = static_cast<std::uint8_t>(u);
          break;
        case Field::Clamp:
          ok = whole(f, 255, u, "clamp bits");
          r.clamp_bits[m] = static_cast<std::uint8_t>(u);
          break;
        case Field::Contact:
          ok = whole(f, 1, u, "contact");
          r.contact[m] = static_cast<std::uint8_t>(u);
          break;
        case Field::Events:
          events = split_.fields[f];
          break;
      }
      if (!ok) return false;
    }
    if (!rec_.rows.empty() && rec_.rows.size() > 1) {
      const TickRecord& before = rec_.rows[rec_.rows.size() - 2];
      if (r.t_s < before.t_s) return fail_at(1, "t_s goes back in time (rows must be in order)");
    }
    r.gait = source_index(gait_name, has_kind_ ? kind : std::string("gait"));
    if (!extras.empty()) pending_extras_.emplace_back(rec_.rows.size() - 1, std::move(extras));
    if (!events.empty()) split_events(events, r);
    return true;
  }

  bool need_value(std::size_t f, double v, std::string_view what) {
    if (!std::isnan(v)) return true;
    return fail_at(split_.cols[f], std::string(what) + " is empty");
  }

  /// "name=value;name=value" (the older layout's extra_params).
  bool read_extras(std::size_t f, std::vector<std::pair<std::string, double>>& out) {
    std::string_view s = split_.fields[f];
    while (!s.empty()) {
      const std::size_t semi = s.find(';');
      const std::string_view item = s.substr(0, semi);
      const std::size_t eq = item.find('=');
      if (eq == std::string_view::npos || eq == 0) {
        return fail_at(split_.cols[f],
                       "extra_params item '" + std::string(item) + "' is not name=value");
      }
      const std::string_view value = item.substr(eq + 1);
      double v = 0.0;
      const auto r = std::from_chars(value.data(), value.data() + value.size(), v);
      if (r.ec != std::errc{} || r.ptr != value.data() + value.size() || !std::isfinite(v) ||
          v < kParam.lo || v > kParam.hi) {
        return fail_at(split_.cols[f],
                       "extra_params value '" + std::string(value) + "' is not a finite number");
      }
      out.emplace_back(std::string(item.substr(0, eq)), v);
      if (semi == std::string_view::npos) break;
      s.remove_prefix(semi + 1);
    }
    return true;
  }

  /// "kind: text | kind: text": split only where " | " is followed by a kind, so a text with
  /// " | " in it stays whole.
  void split_events(std::string_view s, const TickRecord& r) {
    std::vector<std::size_t> starts{0};
    for (std::size_t at = s.find(" | "); at != std::string_view::npos; at = s.find(" | ", at + 1)) {
      const std::string_view rest = s.substr(at + 3);
      const std::size_t colon = rest.find(": ");
      if (colon != std::string_view::npos && parse_kind(rest.substr(0, colon))) {
        starts.push_back(at + 3);
      }
    }
    for (std::size_t i = 0; i < starts.size(); ++i) {
      const std::size_t end = i + 1 < starts.size() ? starts[i + 1] - 3 : s.size();
      const std::string_view item = s.substr(starts[i], end - starts[i]);
      RecordedEvent e;
      e.t_s = r.t_s;
      e.tick = r.tick;
      e.row = rec_.rows.size() - 1;
      const std::size_t colon = item.find(": ");
      const std::optional<EventKind> kind =
          colon == std::string_view::npos ? std::nullopt : parse_kind(item.substr(0, colon));
      if (kind) {
        e.kind = *kind;
        e.text = std::string(item.substr(colon + 2));
      } else {
        e.text = std::string(item);  // not written by this recorder: kept as it is
      }
      rec_.events.push_back(std::move(e));
    }
  }

  bool finish() {
    if (rec_.rows.empty()) return fail_file("a header but no rows: nothing to replay");
    // The older layout's extra parameters become columns of their own, after the header's.
    if (!pending_extras_.empty()) {
      for (auto& [row, extras] : pending_extras_) {
        for (const auto& [name, value] : extras) {
          if (!param_index_.contains(name)) {
            param_index_.emplace(name, rec_.param_columns.size());
            rec_.param_columns.push_back(name);
          }
        }
      }
      const std::size_t n = rec_.param_columns.size();
      for (TickRecord& r : rec_.rows) {
        r.params.resize(n, kNaN);
        r.param_count = n;
      }
      for (auto& [row, extras] : pending_extras_) {
        for (const auto& [name, value] : extras) rec_.rows[row].params[param_index_[name]] = value;
      }
    }
    rec_.source_params.assign(rec_.source_names.size(), {});
    std::vector<std::vector<bool>> filled(rec_.source_names.size(),
                                          std::vector<bool>(rec_.param_columns.size(), false));
    for (const TickRecord& r : rec_.rows) {
      for (std::size_t p = 0; p < r.params.size(); ++p) {
        if (!std::isnan(r.params[p])) filled[r.gait][p] = true;
      }
    }
    for (std::size_t s = 0; s < filled.size(); ++s) {
      for (std::size_t p = 0; p < filled[s].size(); ++p) {
        if (filled[s][p]) rec_.source_params[s].push_back(p);
      }
    }
    if (rec_.world) {
      rec_.travelled_m.assign(rec_.rows.size(), 0.0);
      double total = 0.0;
      for (std::size_t i = 1; i < rec_.rows.size(); ++i) {
        const TickRecord& a = rec_.rows[i - 1];
        const TickRecord& b = rec_.rows[i];
        const double step = std::hypot(b.x_m - a.x_m, b.y_m - a.y_m);
        if (std::isfinite(step)) total += step;
        rec_.travelled_m[i] = total;
      }
    }
    return true;
  }

  /// Bounds memory: about 1.5 kB a row for 16 modules, so ~3 GB at the limit (8 h at 100 Hz).
  static constexpr std::size_t kMaxRows = 3'000'000;

  std::string_view text_;
  const std::string& path_;
  std::string& error_;
  std::size_t pos_ = 0;
  std::size_t line_no_ = 0;
  bool cut_ = false;  ///< the line just read had no newline (the file ends inside it)
  Recording rec_;
  SplitLine split_;
  std::vector<Column> columns_;
  std::unordered_map<std::string, std::size_t> param_index_;
  std::vector<std::pair<std::size_t, std::vector<std::pair<std::string, double>>>> pending_extras_;
  bool has_kind_ = false, has_phase_ = false, has_voltage_ = false, has_extra_ = false;
};

}  // namespace

std::size_t Recording::row_at(double t_s) const {
  if (rows.empty() || !(t_s > rows.front().t_s)) return 0;
  const auto it = std::upper_bound(rows.begin(), rows.end(), t_s,
                                   [](double t, const TickRecord& r) { return t < r.t_s; });
  return static_cast<std::size_t>(it - rows.begin()) - 1;
}

std::optional<Recording> parse_recording(std::string_view text, const std::string& path,
                                         std::string& error) {
  return Reader(text, path, error).read();
}

std::optional<Recording> read_recording(const std::string& path, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = path + ": cannot open: " + std::generic_category().message(errno);
    return std::nullopt;
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) {
    error = path + ": cannot read";
    return std::nullopt;
  }
  const std::string text = std::move(buffer).str();
  std::optional<Recording> rec = parse_recording(text, path, error);
  if (!rec) return rec;
  std::string sidecar_error;
  if (!read_sidecar(path, *rec, sidecar_error) && !sidecar_error.empty()) {
    rec->notes.push_back(sidecar_error);  // the CSV is the data: a broken sidecar loses nothing
  }
  return rec;
}

}  // namespace snake
