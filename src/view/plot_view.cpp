// The strip charts (ui.plot): recent signals in braille dots with a y scale and a time axis.

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "snake/model/servo_model.hpp"
#include "snake/view/console_view.hpp"
#include "view_text.hpp"

namespace snake {
namespace {

/// A braille cell is 2 dots wide and 4 high; bit of dot (column, row) as Unicode numbers them.
constexpr int kDotsX = 2;
constexpr int kDotsY = 4;
constexpr std::array<std::array<std::uint8_t, kDotsY>, kDotsX> kBrailleBit{
    {{0x01, 0x02, 0x04, 0x40}, {0x08, 0x10, 0x20, 0x80}}};
constexpr char32_t kBrailleBlank = U'\u2800';
/// Samples further apart than this are not joined by a line: the UI saw nothing between them.
constexpr double kJoinGapS = 0.5;
/// The table's fault level for a tracking error: the fixed range of the error plot.
constexpr double kErrorRangeDeg = 15.0;
/// Where a servo's temperature starts from in the fixed range (a cool room).
constexpr double kAmbientC = 20.0;

/// One line of the chart: a series of ServoHistory, its legend name and letter, its role.
struct Trace {
  PlotSeries series;
  std::size_t index;
  char letter;
  const char* name;
  const char* short_name;  ///< for a legend that must be short
  Role role;
};

/// What the pane plots, in display units.
struct Signal {
  std::string title;  ///< "m3 id4 angles"
  std::string unit;   ///< appended to the scale's numbers: "°", " mA"
  double scale = 1.0;
  bool difference = false;  ///< the tracking error: goal - present, from two series
  std::vector<Trace> traces;
  double fixed_lo = 0.0, fixed_hi = 0.0;
  double min_span = 1.0;        ///< autoscale never shows less, so a flat line stays flat
  bool never_negative = false;  ///< autoscale keeps the bottom at 0 or above (the lateness)
  std::string empty_note = "no samples yet";
};

std::string param_unit(const std::string& path, bool ascii) {
  auto ends = [&path](std::string_view suffix) {
    return path.size() >= suffix.size() &&
           path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (ends("_deg")) return ascii ? " deg" : "°";
  if (ends("_s")) return " s";
  if (ends("_hz")) return " Hz";
  return "";
}

Signal signal_of(const ConsoleInfo& info, const LoopSnapshot& snapshot, const UiState& ui) {
  Signal s;
  const bool ascii = info.ascii;
  const std::string deg = ascii ? " deg" : "°";
  const std::size_t modules = snapshot.feedback.size();
  const std::size_t m = modules > 0 ? std::min(ui.servo_cursor, modules - 1) : 0;
  std::string servo = view::cat({"m", view::integer(m)});
  if (info.robot != nullptr && m < info.robot->modules.size()) {
    servo +=
        view::cat({" id", view::integer(static_cast<long long>(info.robot->modules[m].servo_id))});
  }
  const ModuleSpec* joint =
      info.robot != nullptr && m < info.robot->modules.size() ? &info.robot->modules[m] : nullptr;
  const ServoModelInfo* model =
      info.robot != nullptr ? servo_model_named(info.robot->servo_model) : nullptr;
  switch (ui.plot.signals) {
    case PlotSignals::Angles:
      s.title = servo + " angles";
      s.unit = deg;
      // Dim, normal, bold: the three read apart without colour too; the actual is drawn last
      // (on top) because it is what the servo did.
      s.traces = {{PlotSeries::Desired, m, 'd', "desired", "des", Role::Dim},
                  {PlotSeries::Goal, m, 'g', "goal", "goal", Role::Normal},
                  {PlotSeries::Present, m, 'a', "actual", "act", Role::Title}};
      if (joint != nullptr) {
        s.fixed_lo = joint->min_deg;
        s.fixed_hi = joint->max_deg;
      }
      s.min_span = 2.0;
      break;
    case PlotSignals::TrackingError:
      s.title = servo + " error goal-actual";
      s.unit = deg;
      s.difference = true;
      s.traces = {{PlotSeries::Goal, m, 'e', "error", "err", Role::Title},
                  {PlotSeries::Present, m, 'e', "error", "err", Role::Title}};
      s.fixed_lo = -kErrorRangeDeg;
      s.fixed_hi = kErrorRangeDeg;
      s.min_span = 1.0;
      break;
    case PlotSignals::Current: {
      s.title = servo + " current";
      s.unit = " mA";
      s.traces = {{PlotSeries::Current, m, 'i', "current", "cur", Role::Title}};
      // Signed (the torque's direction): the stall current either way, or past the limit.
      const double top =
          model != nullptr && model->motor.stall_current_ma > 0.0
              ? model->motor.stall_current_ma
              : (info.robot != nullptr ? 1.5 * info.robot->current_limit_ma : 2000.0);
      s.fixed_lo = -top;
      s.fixed_hi = top;
      s.min_span = 20.0;
      if (m < modules && !snapshot.feedback[m].current_sensed) s.empty_note = "no current sensor";
      break;
    }
    case PlotSignals::Temperature: {
      s.title = servo + " temperature";
      s.unit = ascii ? " C" : "°C";
      s.traces = {{PlotSeries::Temperature, m, 't', "temperature", "temp", Role::Title}};
      double shutdown = info.robot != nullptr ? info.robot->temperature_limit_c + 10.0 : 80.0;
      if (model != nullptr) shutdown = std::max(shutdown, model->firmware_temperature_limit_c);
      s.fixed_lo = kAmbientC;
      s.fixed_hi = shutdown;
      s.min_span = 2.0;
      break;
    }
    case PlotSignals::Parameter: {
      const SourceInfo* source = view::selected_source(info, snapshot);
      const std::size_t count =
          std::min(source != nullptr ? source->param_paths.size() : 0, snapshot.param_count);
      if (count == 0) {
        s.title = "parameter";
        s.empty_note = "no parameters";
        break;
      }
      // As the gait panel: a cursor past the end (left by a longer source) is on the last one.
      const std::size_t p = std::min(ui.param_cursor, count - 1);
      s.title = source->param_paths[p];
      s.unit = param_unit(source->param_paths[p], ascii);
      s.traces = {{PlotSeries::Parameter, p, 'p', "value", "val", Role::Title}};
      if (p < source->param_ranges.size()) {
        s.fixed_lo = source->param_ranges[p].min;
        s.fixed_hi = source->param_ranges[p].max;
        s.min_span = std::max(2.0 * source->param_ranges[p].step, 1e-6);
      }
      break;
    }
    case PlotSignals::Lateness:
      s.title = "loop lateness";
      s.unit = " ms";
      s.scale = 1000.0;
      s.traces = {{PlotSeries::Lateness, 0, 'l', "late", "late", Role::Title}};
      s.fixed_lo = 0.0;
      s.fixed_hi = info.target_rate_hz > 0.0 ? 2000.0 / info.target_rate_hz : 20.0;
      s.min_span = 0.5;
      s.never_negative = true;
      break;
  }
  return s;
}

/// The traces' samples in the window, in display units (the error as one line).
std::vector<std::vector<PlotSample>> fetch(const Signal& s, const ServoHistory& history,
                                           double from_s, double to_s) {
  std::vector<std::vector<PlotSample>> lines(s.traces.size());
  for (std::size_t i = 0; i < s.traces.size(); ++i) {
    history.plot_samples(s.traces[i].series, s.traces[i].index, from_s, to_s, lines[i]);
    for (PlotSample& p : lines[i]) p.value *= s.scale;
  }
  if (s.difference && lines.size() == 2) {
    // Goal and present share the history's time ring: the same samples at the same times.
    const std::size_t n = std::min(lines[0].size(), lines[1].size());
    lines[0].resize(n);
    for (std::size_t k = 0; k < n; ++k) lines[0][k].value -= lines[1][k].value;
    lines.resize(1);
  }
  return lines;
}

/// 1, 2 or 5 times a power of ten, at least `x`.
double nice_step(double x) {
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= x * (1.0 - 1e-9)) return m * p;
  }
  return 10.0 * p;
}

struct Range {
  double lo, hi;
};

Range autoscale(const std::vector<std::vector<PlotSample>>& lines, const Signal& s) {
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& line : lines) {
    for (const PlotSample& p : line) {
      if (!std::isfinite(p.value)) continue;
      lo = std::min(lo, p.value);
      hi = std::max(hi, p.value);
    }
  }
  if (!(lo <= hi)) return {s.fixed_lo, s.fixed_hi};
  const double data_lo = lo;
  // A little room above and below, and never less than the signal's smallest span: noise on a
  // flat line stays small.
  const double pad = 0.05 * (hi - lo);
  lo -= pad;
  hi += pad;
  if (hi - lo < s.min_span) {
    const double mid = 0.5 * (lo + hi);
    lo = mid - 0.5 * s.min_span;
    hi = mid + 0.5 * s.min_span;
  }
  // Round numbers on the scale: the range out to a step of a twentieth of it.
  const double step = nice_step((hi - lo) / 20.0);
  Range r{std::floor(lo / step) * step, std::ceil(hi / step) * step};
  // A tick is never early: the margin does not push a lateness scale below zero.
  if (s.never_negative && r.lo < 0.0 && data_lo >= 0.0) r.lo = 0.0;
  return r;
}

/// The dots of one trace, a bitmap of braille cells.
class Dots {
 public:
  Dots(int cols, int rows)
      : cols_(cols), rows_(rows), bits_(static_cast<std::size_t>(cols * rows), 0) {}

  void set(long dx, long dy) {
    if (dx < 0 || dy < 0 || dx >= cols_ * kDotsX || dy >= rows_ * kDotsY) return;
    const auto cx = static_cast<int>(dx / kDotsX), cy = static_cast<int>(dy / kDotsY);
    bits_[static_cast<std::size_t>(cy * cols_ + cx)] |=
        kBrailleBit[static_cast<std::size_t>(dx % kDotsX)][static_cast<std::size_t>(dy % kDotsY)];
  }
  /// A straight line between two dot positions (fractional), every dot it crosses set.
  void line(double x0, double y0, double x1, double y1) {
    const double n = std::ceil(std::max(std::abs(x1 - x0), std::abs(y1 - y0)));
    const int steps = std::max(1, static_cast<int>(std::min(n, 4096.0)));
    for (int k = 0; k <= steps; ++k) {
      const double t = static_cast<double>(k) / steps;
      set(std::lround(x0 + t * (x1 - x0)), std::lround(y0 + t * (y1 - y0)));
    }
  }
  std::uint8_t at(int cx, int cy) const { return bits_[static_cast<std::size_t>(cy * cols_ + cx)]; }

 private:
  int cols_, rows_;
  std::vector<std::uint8_t> bits_;
};

/// An ASCII mark for a braille cell's dots: where they sit in the cell ('\'' high, '-' middle,
/// '_' low), '|' when they span it.
char32_t ascii_mark(std::uint8_t bits) {
  int top = kDotsY, bottom = -1;
  for (int r = 0; r < kDotsY; ++r) {
    if ((bits & (kBrailleBit[0][static_cast<std::size_t>(r)] |
                 kBrailleBit[1][static_cast<std::size_t>(r)])) != 0) {
      top = std::min(top, r);
      bottom = std::max(bottom, r);
    }
  }
  if (bottom < 0) return U' ';
  if (bottom - top >= 2) return U'|';
  const int mid2 = top + bottom;  // twice the middle row
  if (mid2 <= 1) return U'\'';
  if (mid2 >= 5) return U'_';
  return U'-';
}

/// Decimals for a scale of this span: a few significant digits, no more.
int decimals_for(double span) {
  if (span >= 20.0) return 0;
  if (span >= 2.0) return 1;
  if (span >= 0.2) return 2;
  return 3;
}

std::string with_unit(double v, int decimals, const std::string& unit) {
  return view::fixed(v, decimals) + unit;
}

/// "-10 s" for a span of 10 s, "-7.5 s" for half of 15.
std::string seconds_ago(double s) {
  return view::cat({"-", view::fixed(s, std::abs(s - std::round(s)) < 1e-9 ? 0 : 1), " s"});
}

}  // namespace

void draw_plot_view(TextCanvas& canvas, int x, int y, int w, int h, const ConsoleInfo& info,
                    const LoopSnapshot& snapshot, const ServoHistory& history, const UiState& ui) {
  view::Area area(canvas, x, y, w, h);
  area.fill(0, 0, w, h);
  const Signal s = signal_of(info, snapshot, ui);
  const view::Glyphs& g = view::glyphs(info.ascii);
  const std::string mode = ui.plot.autoscale ? "auto" : "fixed";
  const std::string title = view::cat({"plot", g.separator, s.title, g.separator, mode});
  area.box(title, info.ascii);
  const int iw = w - 2, ih = h - 2;
  if (iw < 8 || ih < 1) return;
  view::Area inner(canvas, x + 1, y + 1, iw, ih);

  const double span = std::isfinite(ui.plot.span_s) && ui.plot.span_s > 0.0 ? ui.plot.span_s : 10.0;
  const double now = std::isfinite(snapshot.t_s) ? snapshot.t_s : history.plot_newest_s();
  if (!std::isfinite(now)) {
    inner.put(1, 0, view::truncate("no model time yet", iw - 1, g.ellipsis), Role::Dim);
    return;
  }
  const double from = now - span;
  const std::vector<std::vector<PlotSample>> lines = fetch(s, history, from, now);
  Range r = ui.plot.autoscale ? autoscale(lines, s) : Range{s.fixed_lo, s.fixed_hi};
  if (!(r.hi > r.lo) || !std::isfinite(r.lo) || !std::isfinite(r.hi)) {
    r = {-1.0, 1.0};
  }

  // The scale: the top row is the range's top, the bottom row its bottom, the middle row's
  // centre in between (where there are three rows).
  const int ph = ih;
  const int dots_y = ph * kDotsY;
  const int decimals = decimals_for(r.hi - r.lo);
  const int mid_row = (ph - 1) / 2;
  const double mid_value =
      r.hi - (mid_row * kDotsY + 1.5) / std::max(1, dots_y - 1) * (r.hi - r.lo);
  std::vector<std::pair<int, std::string>> labels{{0, with_unit(r.hi, decimals, s.unit)}};
  if (ph >= 3) labels.emplace_back(mid_row, with_unit(mid_value, decimals, s.unit));
  if (ph >= 2) labels.emplace_back(ph - 1, with_unit(r.lo, decimals, s.unit));
  int label_w = 0;
  for (const auto& l : labels) label_w = std::max(label_w, text_width(l.second));
  // Several lines get a column right of the chart for each one's letter at its newest value.
  const bool several = lines.size() > 1;
  const int px = label_w + 1;
  const int pw = iw - px - (several ? 1 : 0);
  if (pw < 4) return;
  for (const auto& [row, text] : labels)
    inner.put(0, row, view::pad_left(text, label_w), Role::Dim);

  // The dots: time across (the newest sample at the right edge), value up.
  const int dots_x = pw * kDotsX;
  auto dot_x = [&](double t) { return (t - from) / span * (dots_x - 1); };
  auto dot_y = [&](double v) { return (r.hi - v) / (r.hi - r.lo) * (dots_y - 1); };
  std::vector<Dots> dots;
  dots.reserve(lines.size());
  std::vector<double> newest(lines.size(), NAN);
  bool any = false;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    dots.emplace_back(pw, ph);
    const std::vector<PlotSample>& line = lines[i];
    for (std::size_t k = 0; k < line.size(); ++k) {
      const PlotSample& p = line[k];
      // Not finite: a gap (a stale reading, a value never read); never drawn, never joined.
      if (!std::isfinite(p.value)) continue;
      any = true;
      newest[i] = p.value;
      const double x1 = dot_x(p.t_s), y1 = dot_y(p.value);
      const PlotSample* before = k > 0 ? &line[k - 1] : nullptr;
      if (before != nullptr && std::isfinite(before->value) && p.t_s - before->t_s <= kJoinGapS) {
        dots[i].line(dot_x(before->t_s), dot_y(before->value), x1, y1);
      } else {
        dots[i].set(std::lround(x1), std::lround(y1));
      }
    }
  }
  for (int cy = 0; cy < ph; ++cy) {
    for (int cx = 0; cx < pw; ++cx) {
      std::uint8_t bits = 0;
      Role role = Role::Normal;
      // One glyph and one role per cell: the later trace (the actual angle) wins the role.
      for (std::size_t i = 0; i < dots.size(); ++i) {
        const std::uint8_t b = dots[i].at(cx, cy);
        if (b == 0) continue;
        bits |= b;
        role = s.traces[i].role;
      }
      if (bits == 0) continue;
      const char32_t ch =
          info.ascii ? ascii_mark(bits) : static_cast<char32_t>(kBrailleBlank + bits);
      inner.put_char(px + cx, cy, ch, role);
    }
  }
  if (!any) {
    const std::string note = view::truncate(s.empty_note, pw - 2, g.ellipsis);
    inner.put(px + std::max(0, (pw - text_width(note)) / 2), mid_row, note, Role::Dim);
  }
  if (several) {
    // Each line's letter at the height of its newest value, the legend's key.
    for (std::size_t i = 0; i < lines.size(); ++i) {
      if (!std::isfinite(newest[i])) continue;
      const long row = std::lround(dot_y(newest[i])) / kDotsY;
      if (row < 0 || row >= ph) continue;
      inner.put_char(px + pw, static_cast<int>(row), static_cast<char32_t>(s.traces[i].letter),
                     s.traces[i].role);
    }
  }

  // The time axis in the bottom border: the window's start under the chart's left edge, now at
  // its right, the middle where there is room; each label with a blank either side, so that a
  // minus sign never reads as part of an ASCII border.
  const int axis_y = h - 1;
  const std::string start = seconds_ago(span);
  const int left = 1 + px, right = 1 + px + pw;  // in pane columns; right is past the chart
  const int start_w = text_width(start);
  auto label = [&](int col, const std::string& text) {
    area.put(col - 1, axis_y, " ", Role::Dim);
    area.put(col, axis_y, text, Role::Dim);
    if (col + text_width(text) < w - 1) area.put(col + text_width(text), axis_y, " ", Role::Dim);
  };
  if (pw >= start_w + 5) label(left, start);
  label(right - 3, "now");
  // The border cells left between the two labels' blanks.
  int free_from = left + start_w + 1;
  const int free_to = right - 4;
  const std::string half = seconds_ago(span / 2.0);
  const int half_w = text_width(half);
  const int half_at = left + pw / 2 - half_w / 2;

  // The legend: where the title leaves room in the top border, else between the time labels.
  if (several) {
    std::vector<std::vector<std::pair<std::string, Role>>> forms(3);
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const Trace& t = s.traces[i];
      const std::string key = view::cat({std::string(1, t.letter), " ", t.name});
      const std::string value =
          std::isfinite(newest[i]) ? with_unit(newest[i], decimals + 1, s.unit) : "--";
      forms[0].emplace_back(view::cat({key, " ", value}), t.role);
      forms[1].emplace_back(key, t.role);
      forms[2].emplace_back(view::cat({std::string(1, t.letter), " ", t.short_name}), t.role);
    }
    auto width_of = [](const std::vector<std::pair<std::string, Role>>& f) {
      int n = 0;
      for (const auto& e : f) n += text_width(e.first) + 1;
      return n - 1;
    };
    // Entries a blank apart, with a blank before and after.
    auto draw = [&](const std::vector<std::pair<std::string, Role>>& f, int col, int row) {
      area.put(col - 1, row, " ", Role::Dim);
      for (const auto& [text, role] : f) {
        col += area.put(col, row, text, role);
        area.put(col++, row, " ", Role::Dim);
      }
    };
    const int title_end = 2 + std::min(text_width(title), w - 5) + 1;  // past its blank
    for (const auto& f : forms) {
      const int fw = width_of(f);
      if (title_end + 1 + fw + 2 <= w - 1) {  // a border cell after the title, blanks around
        draw(f, w - 2 - fw, 0);
        break;
      }
      if (fw <= free_to - free_from) {
        // Beside the start label when the middle one is shown, else centred.
        const bool with_half = pw >= 36 && free_from + fw + 2 < half_at - 1;
        const int at = with_half ? free_from : free_from + (free_to - free_from - fw) / 2;
        draw(f, at, axis_y);
        free_from = at + fw + 1;
        break;
      }
    }
  }
  if (pw >= 36 && half_at - 1 > free_from && half_at + half_w < free_to) label(half_at, half);
}

}  // namespace snake
