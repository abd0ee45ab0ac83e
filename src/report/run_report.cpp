// The run report's page: metadata, the timeline, the events, per module plots and the trail.

#include "snake/report/run_report.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "svg_plot.hpp"

namespace snake {
namespace {

using report::append_escaped;
using report::append_number;
using report::number_text;
using report::PlotFrame;

constexpr std::array<MotionState, 6> kStates = {MotionState::Disarmed, MotionState::Armed,
                                                MotionState::Running,  MotionState::Stopping,
                                                MotionState::Fault,    MotionState::EStop};
constexpr std::array<EventKind, 5> kKinds = {EventKind::Info, EventKind::Action, EventKind::Warning,
                                             EventKind::Mark, EventKind::Fault};

// Colours by role, one place: the states as bands, the events as marks, the series.
constexpr const char* kStyle =
    "body{font:14px/1.4 system-ui,sans-serif;margin:1.5em;color:#222}"
    "h1{font-size:1.4em}h2{font-size:1.15em;margin-top:1.6em}h3{font-size:1em;margin:.2em 0}"
    "table{border-collapse:collapse}th,td{padding:2px 10px 2px 0;text-align:left;"
    "vertical-align:top;border-bottom:1px solid #e4e4e4}"
    ".flight{background:#fee0d2;border-left:4px solid #cb181d;padding:.4em .8em}"
    ".panels{display:flex;flex-wrap:wrap;gap:12px}.panel p{margin:0;font-size:12px;color:#555}"
    "svg text{font:11px system-ui,sans-serif;fill:#333}"
    ".axis line{stroke:#555}.axis line.grid{stroke:#e8e8e8}"
    ".band{stroke:none}.plot .band{opacity:.22}"
    ".st-disarmed{fill:#bdbdbd;background:#bdbdbd}.st-armed{fill:#9ecae1;background:#9ecae1}"
    ".st-running{fill:#a1d99b;background:#a1d99b}.st-stopping{fill:#fdae6b;background:#fdae6b}"
    ".st-fault{fill:#ef3b2c;background:#ef3b2c}.st-stop{fill:#67000d;background:#67000d}"
    ".swatch{display:inline-block;width:1em;height:.8em;margin:0 .3em 0 1em}"
    ".event line,.evline{stroke-width:1}.ev-info line{stroke:#bbb}.ev-action line{stroke:#777}"
    ".ev-warning line,line.ev-warning{stroke:#ec7014}.ev-warning path{fill:#ec7014}"
    ".ev-mark line,line.ev-mark{stroke:#54278f}.ev-mark path{fill:#756bb1}"
    ".ev-fault line,line.ev-fault{stroke:#cb181d;stroke-width:2}.ev-fault path{fill:#cb181d}"
    ".series{fill:none;stroke-width:1.2}"
    ".s-desired_deg{stroke:#6baed6;stroke-dasharray:4 2}.s-present_deg{stroke:#08306b}"
    ".s-current_ma{stroke:#e6550d}.s-temperature_c{stroke:#a50f15}"
    ".trail{fill:none;stroke:#08519c;stroke-width:1.5}.trail-start{fill:#31a354}"
    ".trail-end{fill:#08306b}circle.ev-fault{fill:#cb181d}circle.ev-mark{fill:#756bb1}"
    "tr.k-fault td{color:#a50f15;font-weight:bold}tr.k-mark td{color:#54278f}"
    "tr.k-warning td{color:#a63603}";

struct SeriesSpec {
  report::ModuleSignal signal;
  const char* name;
};
struct PlotSpec {
  const char* id;
  const char* unit;
  double height;
  std::vector<SeriesSpec> series;
};

const std::vector<PlotSpec>& plot_specs() {
  static const std::vector<PlotSpec> specs = {
      {"angle",
       "deg",
       90.0,
       {{&TickRecord::desired_deg, "desired_deg"}, {&TickRecord::present_deg, "present_deg"}}},
      {"current", "mA", 60.0, {{&TickRecord::current_ma, "current_ma"}}},
      {"temperature", "\u00b0C", 60.0, {{&TickRecord::temperature_c, "temperature_c"}}},
  };
  return specs;
}

using report::kAbove;
using report::kBelow;
using report::kLeft;
using report::kRight;

std::string file_name(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

/// How long each row lasts: until the next row, the last one a typical tick.
double tick_s(const Recording& r) {
  if (r.rows.size() < 2) return 0.01;
  return std::max(1e-6, (r.end_s() - r.start_s()) / static_cast<double>(r.rows.size() - 1));
}

void meta_row(std::string& out, const char* name, std::string_view value) {
  out += "<tr><th>";
  out += name;
  out += "</th><td>";
  append_escaped(out, value);
  out += "</td></tr>";
}

void append_metadata(std::string& out, const Recording& r, double end_s) {
  const double dt = tick_s(r);
  out += "<table class=\"meta\">";
  meta_row(out, "File", r.path);
  meta_row(out, "Kind", r.flight_reason.empty() ? "recording" : "flight record of a fault");
  if (!r.flight_reason.empty()) meta_row(out, "Flight reason", r.flight_reason);
  if (!r.robot_name.empty() || !r.robot_file.empty()) {
    meta_row(out, "Robot", r.robot_name + (r.robot_file.empty() ? "" : " (" + r.robot_file + ")"));
  }
  if (!r.version.empty()) meta_row(out, "Version", r.version);
  if (!r.started_utc.empty()) meta_row(out, "Started (UTC)", r.started_utc);
  meta_row(out, "Duration",
           number_text(end_s - r.start_s(), 2) + " s (t = " + number_text(r.start_s(), 2) +
               " s to " + number_text(end_s, 2) + " s)");
  if (!r.rows.empty()) {
    const std::uint64_t first = r.rows.front().tick;
    const std::uint64_t last = r.rows.back().tick;
    std::string ticks = std::to_string(r.rows.size()) + " rows, ticks " + std::to_string(first) +
                        " to " + std::to_string(last);
    if (last >= first && last - first + 1 != r.rows.size()) {
      ticks += " (" + std::to_string(last - first + 1 - r.rows.size()) + " not recorded)";
    }
    meta_row(out, "Ticks", ticks);
    if (r.rows.size() > 1) meta_row(out, "Rate", number_text(1.0 / dt, 1) + " Hz (measured)");
  }
  meta_row(out, "Modules", std::to_string(r.modules));
  // Per source, how long it ran; per state, how long the run spent in it.
  std::vector<double> running(r.source_names.size(), 0.0);
  std::array<double, kStates.size()> in_state{};
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    const double next = i + 1 < r.rows.size() ? r.rows[i + 1].t_s : end_s;
    const double d = next - r.rows[i].t_s;
    in_state[static_cast<std::size_t>(r.rows[i].state) % kStates.size()] += d;
    if (r.rows[i].state == MotionState::Running && r.rows[i].gait < running.size()) {
      running[r.rows[i].gait] += d;
    }
  }
  std::string sources;
  for (std::size_t s = 0; s < r.source_names.size(); ++s) {
    if (!sources.empty()) sources += "; ";
    sources += r.source_names[s];
    if (s < r.source_kinds.size()) sources += " (" + r.source_kinds[s] + ")";
    sources += ", running " + number_text(running[s], 2) + " s";
  }
  meta_row(out, "Sources", sources.empty() ? "none" : sources);
  std::string states;
  for (std::size_t k = 0; k < kStates.size(); ++k) {
    if (in_state[k] <= 0.0) continue;
    if (!states.empty()) states += ", ";
    states += std::string(motion_state_name(kStates[k])) + " " + number_text(in_state[k], 2) + " s";
  }
  meta_row(out, "States", states.empty() ? "none" : states);
  std::string counts;
  for (const EventKind kind : kKinds) {
    const auto n = std::count_if(r.events.begin(), r.events.end(),
                                 [kind](const RecordedEvent& e) { return e.kind == kind; });
    if (n == 0) continue;
    if (!counts.empty()) counts += ", ";
    counts += std::to_string(n) + " " + event_kind_name(kind);
  }
  meta_row(out, "Events", counts.empty() ? "none" : counts);
  meta_row(out, "World", r.world ? "x, y, heading and contact recorded" : "not recorded");
  if (!r.notes.empty()) {
    out += "<tr><th>Notes</th><td><ul class=\"notes\">";
    for (const std::string& note : r.notes) {
      out += "<li>";
      append_escaped(out, note);
      out += "</li>";
    }
    out += "</ul></td></tr>";
  }
  out += "</table>";
}

void append_timeline(std::string& out, const Recording& r,
                     const std::vector<report::StateSpan>& spans, double end_s, int width) {
  PlotFrame f;
  f.left = kLeft;
  f.top = 24.0;
  f.width = width - kLeft - kRight;
  f.height = 30.0;
  f.t0 = r.start_s();
  f.t1 = end_s;
  const report::Ticks ticks =
      report::nice_ticks(f.t0, f.t1, std::max(2, static_cast<int>(f.width / 80.0)), true);
  out += "<svg class=\"timeline\" width=\"" + std::to_string(width) +
         "\" height=\"84\" viewBox=\"0 0 " + std::to_string(width) + " 84\">";
  report::append_state_bands(out, f, spans, true);
  report::append_x_axis(out, f, ticks, true, "s");
  // Faults last, so that they are drawn over everything else at the same time.
  out += "<g class=\"events\">";
  for (const EventKind kind : kKinds) {
    for (const RecordedEvent& e : r.events) {
      if (e.kind != kind) continue;
      const double x = f.x(e.t_s);
      const bool big =
          kind == EventKind::Fault || kind == EventKind::Mark || kind == EventKind::Warning;
      out += "<g class=\"event ev-";
      out += event_kind_name(kind);
      out += "\" data-kind=\"";
      out += event_kind_name(kind);
      out += "\" data-t_s=\"";
      append_number(out, e.t_s, 3);
      out += "\" data-tick=\"" + std::to_string(e.tick) + "\"><title>";
      append_escaped(out, report::event_title(e));
      out += "</title><line x1=\"";
      append_number(out, x, 1);
      out += "\" y1=\"";
      append_number(out, big ? f.top - 10.0 : f.top - 4.0, 1);
      out += "\" x2=\"";
      append_number(out, x, 1);
      out += "\" y2=\"";
      append_number(out, f.bottom(), 1);
      out += "\"/>";
      if (big) {
        // A fault is a triangle pointing down at its time, a mark or warning a diamond.
        const double y = f.top - 10.0;
        out += "<path d=\"M";
        if (kind == EventKind::Fault) {
          append_number(out, x - 5.0, 1);
          out += ' ';
          append_number(out, y - 8.0, 1);
          out += 'L';
          append_number(out, x + 5.0, 1);
          out += ' ';
          append_number(out, y - 8.0, 1);
          out += 'L';
          append_number(out, x, 1);
          out += ' ';
          append_number(out, y, 1);
        } else {
          append_number(out, x, 1);
          out += ' ';
          append_number(out, y - 9.0, 1);
          out += 'L';
          append_number(out, x + 4.0, 1);
          out += ' ';
          append_number(out, y - 4.5, 1);
          out += 'L';
          append_number(out, x, 1);
          out += ' ';
          append_number(out, y, 1);
          out += 'L';
          append_number(out, x - 4.0, 1);
          out += ' ';
          append_number(out, y - 4.5, 1);
        }
        out += "Z\"/>";
      }
      out += "</g>";
    }
  }
  out += "</g></svg>";
  out += "<p class=\"legend\">";
  for (const MotionState s : kStates) {
    out += "<span class=\"swatch st-";
    out += motion_state_name(s);
    out += "\"></span>";
    out += motion_state_name(s);
  }
  out += "</p>";
}

void append_event_table(std::string& out, const Recording& r) {
  if (r.events.empty()) {
    out += "<p>No events were recorded.</p>";
    return;
  }
  out +=
      "<table class=\"events\"><thead><tr><th>t (s)</th><th>tick</th><th>kind</th>"
      "<th>text</th></tr></thead><tbody>";
  for (const RecordedEvent& e : r.events) {
    out += "<tr class=\"k-";
    out += event_kind_name(e.kind);
    out += "\" data-kind=\"";
    out += event_kind_name(e.kind);
    out += "\"><td>";
    append_number(out, e.t_s, 3);
    out += "</td><td>" + std::to_string(e.tick) + "</td><td>";
    out += event_kind_name(e.kind);
    out += "</td><td>";
    append_escaped(out, e.text);
    out += "</td></tr>";
  }
  out += "</tbody></table>";
}

/// Worst tracking error, peak current and hottest reading of one module, for its panel's line.
std::string module_summary(const Recording& r, std::size_t m) {
  double error = -1.0, current = -1.0, temperature = -1e9;
  for (const TickRecord& row : r.rows) {
    if (m >= row.modules()) continue;
    const double e = std::abs(row.desired_deg[m] - row.present_deg[m]);
    if (std::isfinite(e)) error = std::max(error, e);
    if (std::isfinite(row.current_ma[m])) current = std::max(current, std::abs(row.current_ma[m]));
    if (std::isfinite(row.temperature_c[m]))
      temperature = std::max(temperature, row.temperature_c[m]);
  }
  std::string s;
  s += error >= 0.0 ? "worst tracking error " + number_text(error, 1) + " deg" : "no angles";
  if (current >= 0.0) s += ", peak current " + number_text(current, 0) + " mA";
  if (temperature > -1e9) s += ", hottest " + number_text(temperature, 1) + " \u00b0C";
  return s;
}

void append_modules(std::string& out, const Recording& r,
                    const std::vector<report::StateSpan>& spans, double end_s, int width) {
  const int panel_width = (width - 12) / 2;
  const std::vector<PlotSpec>& specs = plot_specs();
  // One value scale per plot across all modules, so that the panels compare at a glance.
  std::vector<report::Ticks> scales;
  for (const PlotSpec& spec : specs) {
    double lo = 0.0, hi = 1.0;
    if (spec.series.size() == 2) {
      report::value_range(r.rows, {spec.series[0].signal, spec.series[1].signal}, lo, hi);
    } else {
      report::value_range(r.rows, {spec.series[0].signal}, lo, hi);
    }
    scales.push_back(
        report::nice_ticks(lo, hi, std::max(2, static_cast<int>(spec.height / 28.0)), false));
  }
  double height = 0.0;
  for (const PlotSpec& spec : specs) height += kAbove + spec.height + kBelow;
  const double plot_width = panel_width - kLeft - kRight;
  const report::Ticks time_ticks = report::nice_ticks(
      r.start_s(), end_s, std::max(2, static_cast<int>(plot_width / 70.0)), true);
  out +=
      "<p class=\"legend\">Angle: desired (dashed) and present; current; temperature. The "
      "scales are shared by all modules; states shaded, faults, warnings and marks as lines."
      "</p><div class=\"panels\">";
  for (std::size_t m = 0; m < r.modules; ++m) {
    out += "<div class=\"panel\" data-module=\"" + std::to_string(m) + "\"><h3>module " +
           std::to_string(m) + "</h3><p>";
    append_escaped(out, module_summary(r, m));
    out += "</p><svg width=\"" + std::to_string(panel_width) + "\" height=\"";
    append_number(out, height, 0);
    out += "\" viewBox=\"0 0 " + std::to_string(panel_width) + " ";
    append_number(out, height, 0);
    out += "\">";
    double y = 0.0;
    for (std::size_t p = 0; p < specs.size(); ++p) {
      PlotFrame f;
      f.left = kLeft;
      f.top = y + kAbove;
      f.width = plot_width;
      f.height = specs[p].height;
      f.t0 = r.start_s();
      f.t1 = end_s;
      f.v0 = scales[p].lo;
      f.v1 = scales[p].hi;
      out += "<g class=\"plot\" data-module=\"" + std::to_string(m) + "\" data-plot=\"";
      out += specs[p].id;
      out += "\">";
      report::append_state_bands(out, f, spans, false);
      report::append_event_lines(out, f, r.events);
      report::append_value_axis(out, f, scales[p], specs[p].unit);
      report::append_x_axis(out, f, time_ticks, true, "s");
      for (const SeriesSpec& s : specs[p].series) {
        report::append_series(out, f, r.rows, s.signal, m, s.name);
      }
      out += "</g>";
      y = f.bottom() + kBelow;
    }
    out += "</svg></div>";
  }
  out += "</div>";
}

}  // namespace

std::string run_report_html(const Recording& r, const ReportOptions& options) {
  const int width = std::clamp(options.width_px, 400, 4000);
  const std::string title =
      options.title.empty() ? "Run report: " + file_name(r.path) : options.title;
  const double end_s = r.rows.empty() ? r.start_s() : r.end_s() + tick_s(r);
  const std::vector<report::StateSpan> spans = report::state_spans(r, end_s);
  std::string out;
  // About two points of 12 characters per pixel column per series, plus the tables.
  out.reserve(static_cast<std::size_t>(width) * 12 * (r.modules * 4 + 2) + r.events.size() * 200 +
              16384);
  out += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"/><title>";
  append_escaped(out, title);
  out += "</title><style>";
  out += kStyle;
  out += "</style></head><body><h1>";
  append_escaped(out, title);
  out += "</h1>";
  if (!r.flight_reason.empty()) {
    out += "<p class=\"flight\">Flight record of a fault: ";
    append_escaped(out, r.flight_reason);
    out += "</p>";
  }
  append_metadata(out, r, end_s);
  if (r.rows.empty()) {
    out += "<p>The recording has no rows.</p>";
  } else {
    out += "<h2>Timeline</h2>";
    append_timeline(out, r, spans, end_s, width);
  }
  out += "<h2>Events</h2>";
  append_event_table(out, r);
  if (!r.rows.empty() && r.modules > 0) {
    out += "<h2>Modules</h2>";
    append_modules(out, r, spans, end_s, width);
  }
  if (!r.rows.empty() && r.world) {
    out +=
        "<h2>Trail</h2><p class=\"legend\">Top-down, x to the right and y up, one scale; "
        "start and end as dots, faults and marks where they happened.</p>";
    report::append_trail(out, r, width);
  }
  if (!options.generator.empty()) {
    out += "<p class=\"footer\">Made by ";
    append_escaped(out, options.generator);
    out += " from ";
    append_escaped(out, r.path);
    out += ".</p>";
  }
  out += "</body></html>\n";
  return out;
}

}  // namespace snake
