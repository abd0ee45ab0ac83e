// The report's drawing pieces: escaping, numbers, ticks, axes, bands, event lines and series.

#include "svg_plot.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

namespace snake::report {
namespace {

constexpr double kTickLength = 4.0;

bool drawn_behind(EventKind kind) {
  return kind == EventKind::Fault || kind == EventKind::Warning || kind == EventKind::Mark;
}

}  // namespace

void append_escaped(std::string& out, std::string_view text) {
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        // XML 1.0 allows no control character but tab and newline (not even as an entity).
        out += (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n') ? '?' : c;
    }
  }
}

std::string escaped(std::string_view text) {
  std::string out;
  append_escaped(out, text);
  return out;
}

void append_number(std::string& out, double v, int decimals) {
  if (!std::isfinite(v)) v = 0.0;  // never reached with the frames' finite ranges; "nan" is no SVG
  // Rounded to the digits shown first, so that -0.04 prints "0.0", not "-0.0".
  const double scale = std::pow(10.0, decimals);
  v = std::round(v * scale) / scale;
  if (v == 0.0) v = 0.0;
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  out.append(buf, r.ptr);
}

std::string number_text(double v, int decimals) {
  std::string out;
  append_number(out, v, decimals);
  return out;
}

Ticks nice_ticks(double lo, double hi, int target, bool inside) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = 0.0, hi = 1.0;
  if (hi < lo) std::swap(lo, hi);
  if (hi - lo < 1e-9) {
    // A flat signal still gets an axis around its value.
    const double d = std::max(1.0, std::abs(lo) * 0.1);
    lo -= d;
    hi += d;
  }
  const double raw = (hi - lo) / std::max(1, target);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double r = raw / magnitude;
  const double step = (r < 1.5 ? 1.0 : r < 3.5 ? 2.0 : r < 7.5 ? 5.0 : 10.0) * magnitude;
  Ticks ticks;
  ticks.decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  const double first = inside ? std::ceil(lo / step - 1e-9) * step : std::floor(lo / step) * step;
  const double last = inside ? std::floor(hi / step + 1e-9) * step : std::ceil(hi / step) * step;
  ticks.lo = inside ? lo : first;
  ticks.hi = inside ? hi : last;
  for (int k = 0; k <= 100; ++k) {
    const double v = first + k * step;
    if (v > last + step * 1e-6) break;
    ticks.values.push_back(v);
  }
  return ticks;
}

std::string event_title(const RecordedEvent& e) {
  return number_text(e.t_s, 3) + " s (tick " + std::to_string(e.tick) + ") " +
         event_kind_name(e.kind) + ": " + e.text;
}

std::vector<StateSpan> state_spans(const Recording& recording, double end_s) {
  std::vector<StateSpan> spans;
  for (const TickRecord& row : recording.rows) {
    if (!spans.empty() && spans.back().state == row.state) continue;
    if (!spans.empty()) spans.back().t1_s = row.t_s;
    spans.push_back({row.state, row.t_s, end_s});
  }
  return spans;
}

void append_x_axis(std::string& out, const PlotFrame& f, const Ticks& ticks, bool labels,
                   std::string_view unit) {
  out += "<g class=\"axis\" data-axis=\"x\" data-unit=\"";
  append_escaped(out, unit);
  out += "\">";
  out += "<line x1=\"";
  append_number(out, f.left, 1);
  out += "\" y1=\"";
  append_number(out, f.bottom(), 1);
  out += "\" x2=\"";
  append_number(out, f.right(), 1);
  out += "\" y2=\"";
  append_number(out, f.bottom(), 1);
  out += "\"/>";
  for (const double t : ticks.values) {
    const std::string x = number_text(f.x(t), 1);
    out += "<line class=\"tick\" x1=\"" + x + "\" y1=\"";
    append_number(out, f.bottom(), 1);
    out += "\" x2=\"" + x + "\" y2=\"";
    append_number(out, f.bottom() + kTickLength, 1);
    out += "\"/>";
    if (!labels) continue;
    out += "<text class=\"tick-label\" x=\"" + x + "\" y=\"";
    append_number(out, f.bottom() + 15.0, 1);
    out += "\" text-anchor=\"middle\">";
    append_number(out, t, ticks.decimals);
    out += "</text>";
  }
  if (labels) {
    out += "<text class=\"axis-label\" x=\"";
    append_number(out, f.right() + 6.0, 1);
    out += "\" y=\"";
    append_number(out, f.bottom() + 4.0, 1);
    out += "\">";
    append_escaped(out, unit);
    out += "</text>";
  }
  out += "</g>";
}

void append_value_axis(std::string& out, const PlotFrame& f, const Ticks& ticks,
                       std::string_view unit) {
  out += "<g class=\"axis\" data-axis=\"y\" data-unit=\"";
  append_escaped(out, unit);
  out += "\">";
  for (const double v : ticks.values) {
    const std::string y = number_text(f.y(v), 1);
    out += "<line class=\"grid\" x1=\"";
    append_number(out, f.left, 1);
    out += "\" y1=\"" + y + "\" x2=\"";
    append_number(out, f.right(), 1);
    out += "\" y2=\"" + y + "\"/>";
    out += "<line class=\"tick\" x1=\"";
    append_number(out, f.left - kTickLength, 1);
    out += "\" y1=\"" + y + "\" x2=\"";
    append_number(out, f.left, 1);
    out += "\" y2=\"" + y + "\"/>";
    out += "<text class=\"tick-label\" x=\"";
    append_number(out, f.left - kTickLength - 2.0, 1);
    out += "\" y=\"";
    append_number(out, f.y(v) + 4.0, 1);
    out += "\" text-anchor=\"end\">";
    append_number(out, v, ticks.decimals);
    out += "</text>";
  }
  out += "<line x1=\"";
  append_number(out, f.left, 1);
  out += "\" y1=\"";
  append_number(out, f.top, 1);
  out += "\" x2=\"";
  append_number(out, f.left, 1);
  out += "\" y2=\"";
  append_number(out, f.bottom(), 1);
  out += "\"/><text class=\"axis-label\" x=\"";
  append_number(out, f.left + 4.0, 1);
  out += "\" y=\"";
  append_number(out, f.top - 3.0, 1);
  out += "\">";
  append_escaped(out, unit);
  out += "</text></g>";
}

void append_state_bands(std::string& out, const PlotFrame& f, const std::vector<StateSpan>& spans,
                        bool titles) {
  out += "<g class=\"bands\">";
  for (const StateSpan& s : spans) {
    const double x0 = f.x(s.t0_s);
    const double x1 = f.x(s.t1_s);
    const char* name = motion_state_name(s.state);
    out += "<rect class=\"band st-";
    out += name;
    out += "\" data-state=\"";
    out += name;
    out += "\" x=\"";
    append_number(out, x0, 1);
    out += "\" y=\"";
    append_number(out, f.top, 1);
    out += "\" width=\"";
    append_number(out, std::max(0.0, x1 - x0), 1);
    out += "\" height=\"";
    append_number(out, f.height, 1);
    if (!titles) {
      out += "\"/>";
      continue;
    }
    out += "\"><title>";
    out += name;
    out += " from ";
    append_number(out, s.t0_s, 2);
    out += " s to ";
    append_number(out, s.t1_s, 2);
    out += " s (";
    append_number(out, s.t1_s - s.t0_s, 2);
    out += " s)</title></rect>";
  }
  out += "</g>";
}

void append_event_lines(std::string& out, const PlotFrame& f,
                        const std::vector<RecordedEvent>& events) {
  out += "<g class=\"evlines\">";
  for (const RecordedEvent& e : events) {
    if (!drawn_behind(e.kind)) continue;
    const std::string x = number_text(f.x(e.t_s), 1);
    out += "<line class=\"evline ev-";
    out += event_kind_name(e.kind);
    out += "\" x1=\"" + x + "\" y1=\"";
    append_number(out, f.top, 1);
    out += "\" x2=\"" + x + "\" y2=\"";
    append_number(out, f.bottom(), 1);
    out += "\"/>";
  }
  out += "</g>";
}

void append_series(std::string& out, const PlotFrame& f, const std::vector<TickRecord>& rows,
                   ModuleSignal signal, std::size_t module, std::string_view name) {
  out += "<path class=\"series s-";
  out += name;
  out += "\" data-module=\"";
  out += std::to_string(module);
  out += "\" data-series=\"";
  out += name;
  out += "\" d=\"";
  bool pen_down = false;
  bool have = false;  // the pixel column `column` holds samples min_i..max_i not yet drawn
  double column = 0.0;
  std::size_t min_i = 0;
  std::size_t max_i = 0;
  const auto value = [&](std::size_t i) {
    const std::vector<double>& values = rows[i].*signal;
    return module < values.size() ? values[module] : std::numeric_limits<double>::quiet_NaN();
  };
  const auto point = [&](std::size_t i) {
    out += pen_down ? 'L' : 'M';
    pen_down = true;
    append_number(out, f.x(rows[i].t_s), 1);
    out += ' ';
    append_number(out, f.y(value(i)), 1);
  };
  const auto flush = [&] {
    if (!have) return;
    point(std::min(min_i, max_i));
    if (min_i != max_i) point(std::max(min_i, max_i));
    have = false;
  };
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double v = value(i);
    if (!std::isfinite(v)) {
      flush();
      pen_down = false;  // a gap: the next reading starts a new stretch
      continue;
    }
    const double c = std::floor(f.x(rows[i].t_s));
    if (have && c != column) flush();
    if (!have) {
      have = true;
      column = c;
      min_i = max_i = i;
    } else if (v < value(min_i)) {
      min_i = i;
    } else if (v > value(max_i)) {
      max_i = i;
    }
  }
  flush();
  out += "\"/>";
}

bool value_range(const std::vector<TickRecord>& rows, std::initializer_list<ModuleSignal> signals,
                 double& lo, double& hi) {
  bool any = false;
  for (const TickRecord& row : rows) {
    for (const ModuleSignal signal : signals) {
      for (const double v : row.*signal) {
        if (!std::isfinite(v)) continue;
        lo = any ? std::min(lo, v) : v;
        hi = any ? std::max(hi, v) : v;
        any = true;
      }
    }
  }
  return any;
}

}  // namespace snake::report
