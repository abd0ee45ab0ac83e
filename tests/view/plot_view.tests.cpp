// The strip charts: ServoHistory's plot rings (window, gaps, thinning, restarts, clear) and the
// plot pane (a known sine's extrema in the right cells, gaps, fixed and automatic ranges, legend
// and units, the console's screens with the plot at 80 x 24 and 200 x 50, ASCII).

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "view_fixtures.hpp"

using namespace snake;
using namespace snake::testing;
using Catch::Matchers::Contains;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kFrameS = 1.0 / 30.0;  ///< the UI sees a snapshot per frame

/// A snapshot of `rig`'s robot at model time t with every module's angles at `deg`, read fresh.
LoopSnapshot at_time(const ViewRig& rig, double t, double deg) {
  LoopSnapshot s = sized_snapshot(rig.robot.module_count(), rig.param_count());
  s.t_s = t;
  s.tick = static_cast<std::uint64_t>(std::lround(t * 100.0));
  s.param_count = rig.param_count();
  for (std::size_t n = 0; n < s.feedback.size(); ++n) {
    s.desired_deg[n] = deg;
    s.goal_deg[n] = deg;
    ServoFeedback& f = s.feedback[n];
    f.position_deg = deg;
    f.current_ma = 10.0 * deg;
    f.temperature_c = 40.0;
    f.stale = false;
    f.ever_read = true;
  }
  return s;
}

/// A sine of `amplitude` degrees and `period` seconds, sampled as the UI sees it (30 Hz) from
/// 0 to `until_s`; `edit` may change each snapshot before it is added.
template <typename Edit>
ServoHistory sine_history(const ViewRig& rig, double amplitude, double period, double until_s,
                          Edit edit) {
  ServoHistory h(rig.robot.module_count());
  const int frames = static_cast<int>(std::lround(until_s / kFrameS));
  for (int k = 0; k <= frames; ++k) {
    const double t = k * kFrameS;
    LoopSnapshot s = at_time(rig, t, amplitude * std::sin(2.0 * std::numbers::pi * t / period));
    edit(s);
    h.add(s);
  }
  return h;
}

ServoHistory sine_history(const ViewRig& rig, double amplitude, double period, double until_s) {
  return sine_history(rig, amplitude, period, until_s, [](LoopSnapshot&) {});
}

bool is_braille(char32_t ch) {
  return ch >= 0x2800 && ch <= 0x28FF;
}
/// The top and the bottom dot row of a braille cell.
bool has_top_dot(char32_t ch) {
  return is_braille(ch) && ((ch - 0x2800) & 0x09) != 0;
}
bool has_bottom_dot(char32_t ch) {
  return is_braille(ch) && ((ch - 0x2800) & 0xC0) != 0;
}

/// Where the chart is in a pane drawn at (0, 0): its columns from the time axis in the bottom
/// border ("-10 s" starts under its left edge, "now" ends under its right), its rows inside the
/// box.
struct Chart {
  int left = -1, right = -1;  ///< first and last column
  int top = 1, bottom = 0;    ///< first and last row
  double span_s = 10.0;
  double now_s = 0.0;

  /// The column a sample at time t falls in.
  int column_of(double t) const {
    const int dots = 2 * (right - left + 1);
    const long dot = std::lround((t - (now_s - span_s)) / span_s * (dots - 1));
    return left + static_cast<int>(dot / 2);
  }
};

Chart find_chart(const TextCanvas& c, double span_s, double now_s) {
  Chart chart;
  chart.span_s = span_s;
  chart.now_s = now_s;
  chart.bottom = c.height() - 2;
  const std::string axis = c.row_text(c.height() - 1);
  const std::string start = "-" + std::to_string(static_cast<int>(span_s)) + " s";
  // Columns are cells: count code points up to the byte offsets.
  const std::size_t at = axis.find(start);
  const std::size_t now = axis.find("now");
  REQUIRE(at != std::string::npos);
  REQUIRE(now != std::string::npos);
  chart.left = text_width(axis.substr(0, at));
  chart.right = text_width(axis.substr(0, now)) + 2;
  return chart;
}

TextCanvas plot_pane(const ViewRig& rig, const LoopSnapshot& s, const ServoHistory& h,
                     const UiState& ui, int w, int h_rows) {
  TextCanvas c(w, h_rows);
  draw_plot_view(c, 0, 0, w, h_rows, rig.info, s, h, ui);
  return c;
}

UiState plot_ui(PlotSignals signals, bool autoscale = true, double span_s = 10.0) {
  UiState ui;
  ui.plot.shown = true;
  ui.plot.signals = signals;
  ui.plot.autoscale = autoscale;
  ui.plot.span_s = span_s;
  return ui;
}

}  // namespace

// ---- ServoHistory's plot rings ------------------------------------------------------------

TEST_CASE("the plot history returns the samples of a window, oldest first", "[view][plot]") {
  ViewRig rig(4);
  const ServoHistory h = sine_history(rig, 30.0, 4.0, 20.0);
  const std::vector<PlotSample> all = h.plot_samples(PlotSeries::Desired, 2, 10.0, 20.0);
  REQUIRE(all.size() > 290);  // 30 Hz for 10 s
  CHECK(all.size() <= 302);
  CHECK(all.front().t_s >= 10.0);
  CHECK(all.back().t_s == Approx(20.0));
  for (std::size_t k = 1; k < all.size(); ++k) CHECK(all[k].t_s > all[k - 1].t_s);
  for (const PlotSample& p : all) {
    CHECK(p.value == Approx(30.0 * std::sin(2.0 * std::numbers::pi * p.t_s / 4.0)).margin(1e-4));
  }
  CHECK(h.plot_newest_s() == Approx(20.0));
  // An index it does not keep: nothing.
  CHECK(h.plot_samples(PlotSeries::Desired, 4, 0.0, 20.0).empty());
  CHECK(h.plot_samples(PlotSeries::Parameter, 99, 0.0, 20.0).empty());
}

TEST_CASE("the plot history keeps the last minute, thinned to its spacing", "[view][plot]") {
  ViewRig rig(2);
  ServoHistory h(2);
  // A replay's seek adds every tick of a 1 kHz recording: 100 s of them.
  for (int k = 0; k <= 100000; ++k) h.add(at_time(rig, k * 0.001, 1.0));
  const std::vector<PlotSample> all = h.plot_samples(PlotSeries::Goal, 0, -1.0, 1000.0);
  REQUIRE_FALSE(all.empty());
  CHECK(all.back().t_s >= 100.0 - 1.1 * ServoHistory::kPlotSpacingS);
  // The whole last minute (a little more: a sample is kept once its spacing has passed).
  CHECK(all.front().t_s <= 100.0 - ServoHistory::kPlotSpanS);
  CHECK(all.front().t_s >= 100.0 - 1.1 * ServoHistory::kPlotSpanS);
  for (std::size_t k = 1; k < all.size(); ++k) {
    CHECK(all[k].t_s - all[k - 1].t_s >= ServoHistory::kPlotSpacingS - 1e-9);
  }
}

TEST_CASE("stale readings and non-finite values are gaps in the plot history", "[view][plot]") {
  ViewRig rig(2);
  const ServoHistory h = sine_history(rig, 30.0, 4.0, 20.0, [](LoopSnapshot& s) {
    if (s.t_s > 14.0 && s.t_s < 16.0) s.feedback[0].stale = true;
    if (s.t_s > 17.0 && s.t_s < 18.0) s.desired_deg[0] = kNaN;
    if (s.t_s > 11.0 && s.t_s < 12.0) s.feedback[1].current_sensed = false;
  });
  int stale = 0, nan_desired = 0;
  for (const PlotSample& p : h.plot_samples(PlotSeries::Present, 0, 10.0, 20.0)) {
    const bool gap = p.t_s > 14.0 && p.t_s < 16.0;
    CHECK(std::isfinite(p.value) == !gap);
    stale += gap ? 1 : 0;
  }
  for (const PlotSample& p : h.plot_samples(PlotSeries::Temperature, 0, 10.0, 20.0)) {
    CHECK(std::isfinite(p.value) == !(p.t_s > 14.0 && p.t_s < 16.0));
  }
  for (const PlotSample& p : h.plot_samples(PlotSeries::Desired, 0, 10.0, 20.0)) {
    const bool gap = p.t_s > 17.0 && p.t_s < 18.0;
    CHECK(std::isfinite(p.value) == !gap);
    nan_desired += gap ? 1 : 0;
  }
  for (const PlotSample& p : h.plot_samples(PlotSeries::Current, 1, 10.0, 20.0)) {
    CHECK(std::isfinite(p.value) == !(p.t_s > 11.0 && p.t_s < 12.0));
  }
  CHECK(stale > 50);
  CHECK(nan_desired > 25);
  // The other module read fine all along.
  for (const PlotSample& p : h.plot_samples(PlotSeries::Present, 1, 10.0, 20.0)) {
    CHECK(std::isfinite(p.value));
  }
}

TEST_CASE("the plot history restarts when the clock goes back, and on clear", "[view][plot]") {
  ViewRig rig(2);
  ServoHistory h = sine_history(rig, 30.0, 4.0, 20.0);
  REQUIRE(h.plot_samples(PlotSeries::Goal, 0, 0.0, 20.0).size() > 500);
  // A new run: its clock starts again.
  h.add(at_time(rig, 0.5, 7.0));
  const std::vector<PlotSample> after = h.plot_samples(PlotSeries::Goal, 0, 0.0, 20.0);
  REQUIRE(after.size() == 1);
  CHECK(after[0].t_s == 0.5);
  CHECK(after[0].value == 7.0);
  h.clear();
  CHECK(h.plot_samples(PlotSeries::Goal, 0, 0.0, 20.0).empty());
  CHECK(std::isnan(h.plot_newest_s()));
  h.add(at_time(rig, 3.0, 2.0));
  CHECK(h.plot_samples(PlotSeries::Goal, 0, 0.0, 20.0).size() == 1);
}

TEST_CASE("the plot history keeps the worst lateness of the snapshots it thins away",
          "[view][plot]") {
  ViewRig rig(1);
  ServoHistory h(1);
  for (int k = 0; k <= 1000; ++k) {
    LoopSnapshot s = at_time(rig, k * 0.005, 0.0);  // 200 Hz: thinned to 40 Hz
    s.late_s = k == 501 ? 0.040 : 0.0002;           // one late tick, between two kept samples
    h.add(s);
  }
  const std::vector<PlotSample> late = h.plot_samples(PlotSeries::Lateness, 0, 0.0, 10.0);
  REQUIRE_FALSE(late.empty());
  double worst = 0.0;
  for (const PlotSample& p : late) worst = std::max(worst, p.value);
  CHECK(worst == Approx(0.040));
}

TEST_CASE("parameter samples start anew when the selected source changes", "[view][plot]") {
  ViewRig rig(2);
  ServoHistory h(2);
  for (int k = 0; k < 60; ++k) {
    LoopSnapshot s = at_time(rig, k * kFrameS, 0.0);
    s.gait = k < 30 ? 0 : 1;
    s.param_value[0] = k < 30 ? 1.0 : 2.0;
    h.add(s);
  }
  const std::vector<PlotSample> p = h.plot_samples(PlotSeries::Parameter, 0, 0.0, 10.0);
  REQUIRE(p.size() == 30);
  for (const PlotSample& x : p) CHECK(x.value == 2.0);
}

// ---- The plot pane -----------------------------------------------------------------------

TEST_CASE("a plot of a known sine has its extrema in the right cells", "[view][plot]") {
  ViewRig rig(4);
  // Joint limits at the amplitude: the fixed range is exactly the sine's.
  for (ModuleSpec& m : rig.robot.modules) {
    m.min_deg = -30.0;
    m.max_deg = 30.0;
  }
  const double period = 4.0, now = 20.0;
  const ServoHistory h = sine_history(rig, 30.0, period, now);
  const LoopSnapshot s = at_time(rig, now, 0.0);
  for (const auto& [w, rows] : {std::pair{36, 7}, std::pair{110, 19}}) {
    INFO(w << " x " << rows);
    const TextCanvas c = plot_pane(rig, s, h, plot_ui(PlotSignals::Angles, false), w, rows);
    INFO(c.to_text());
    const Chart chart = find_chart(c, 10.0, now);
    REQUIRE(chart.right - chart.left > 10);
    // 30 sin(2 pi t / 4): maxima at 13 and 17 s, minima at 11, 15 and 19 s in the window
    // 10..20 s.
    const std::vector<double> maxima{13.0, 17.0}, minima{11.0, 15.0, 19.0};
    // Within a dot row of an extremum the sine stays for +-0.11 s, and the lines between
    // samples cross a cell more: a column or two either side at this width, no more.
    const double cols_per_s = (chart.right - chart.left + 1) / chart.span_s;
    const int tolerance = 1 + static_cast<int>(0.2 * cols_per_s);
    auto near = [&](int col, const std::vector<double>& times) {
      for (double t : times) {
        if (std::abs(col - chart.column_of(t)) <= tolerance) return true;
      }
      return false;
    };
    for (double t : maxima) {
      const int col = chart.column_of(t);
      CHECK(has_top_dot(c.at(col, chart.top).ch));
      // The bottom row is nowhere near a maximum.
      CHECK_FALSE(is_braille(c.at(col, chart.bottom).ch));
    }
    for (double t : minima) {
      const int col = chart.column_of(t);
      CHECK(has_bottom_dot(c.at(col, chart.bottom).ch));
      CHECK_FALSE(is_braille(c.at(col, chart.top).ch));
    }
    // Every top dot is at a maximum, every bottom dot at a minimum.
    for (int x = chart.left; x <= chart.right; ++x) {
      INFO("column " << x);
      if (has_top_dot(c.at(x, chart.top).ch)) CHECK(near(x, maxima));
      if (has_bottom_dot(c.at(x, chart.bottom).ch)) CHECK(near(x, minima));
    }
    // The scale names the range with its unit.
    CHECK(c.row_text(chart.top).find("30°") != std::string::npos);
    CHECK(c.row_text(chart.bottom).find("-30°") != std::string::npos);
  }
}

TEST_CASE("gaps in the plot: stale readings and non-finite values are not drawn", "[view][plot]") {
  ViewRig rig(2);
  const double now = 20.0;
  const ServoHistory h = sine_history(rig, 30.0, 4.0, now, [](LoopSnapshot& s) {
    if (s.t_s > 13.0 && s.t_s < 16.0) s.feedback[0].stale = true;
    if (s.t_s > 17.0 && s.t_s < 19.0) s.feedback[0].temperature_c = kNaN;
    s.feedback[0].temperature_c += 5.0 * std::sin(s.t_s);  // NaN stays NaN
  });
  const LoopSnapshot s = at_time(rig, now, 0.0);
  const TextCanvas c = plot_pane(rig, s, h, plot_ui(PlotSignals::Temperature), 110, 19);
  INFO(c.to_text());
  const Chart chart = find_chart(c, 10.0, now);
  for (int x = chart.left; x <= chart.right; ++x) {
    const double t =
        chart.now_s - chart.span_s +
        (2.0 * (x - chart.left) + 0.5) / (2.0 * (chart.right - chart.left + 1) - 1) * chart.span_s;
    const bool gap = (t > 13.1 && t < 15.9) || (t > 17.1 && t < 18.9);
    const bool inside = (t > 10.2 && t < 12.8) || (t > 16.2 && t < 16.8) || t > 19.2;
    bool dotted = false;
    for (int y = chart.top; y <= chart.bottom; ++y) dotted = dotted || is_braille(c.at(x, y).ch);
    INFO("column " << x << " at " << t << " s");
    if (gap) CHECK_FALSE(dotted);
    if (inside) CHECK(dotted);
  }
  // The scale is finite: a NaN never reaches the range.
  CHECK(c.to_text().find("nan") == std::string::npos);
  CHECK_THAT(c.to_text(), Contains("°C"));
}

TEST_CASE("the plot's fixed range and its autoscale", "[view][plot]") {
  ViewRig rig(2);  // joint limits -90..90
  const double now = 20.0;
  const ServoHistory h = sine_history(rig, 10.0, 4.0, now);
  const LoopSnapshot s = at_time(rig, now, 0.0);
  const Chart chart{0, 0, 1, 17};
  {
    const TextCanvas c = plot_pane(rig, s, h, plot_ui(PlotSignals::Angles, false), 110, 19);
    INFO(c.to_text());
    CHECK_THAT(c.row_text(chart.top), Contains("90°"));
    CHECK_THAT(c.row_text(chart.bottom), Contains("-90°"));
    CHECK_THAT(c.row_text(0), Contains("fixed"));
    // +-10 of +-90: only the rows around the middle have dots.
    for (int y : {chart.top, chart.top + 1, chart.bottom - 1, chart.bottom}) {
      for (int x = 6; x < 108; ++x) CHECK_FALSE(is_braille(c.at(x, y).ch));
    }
  }
  {
    const TextCanvas c = plot_pane(rig, s, h, plot_ui(PlotSignals::Angles, true), 110, 19);
    INFO(c.to_text());
    CHECK_THAT(c.row_text(0), Contains("auto"));
    // The range is the sine's, a little wider, in round numbers.
    CHECK_THAT(c.row_text(chart.top), Contains("12°"));
    CHECK_THAT(c.row_text(chart.bottom), Contains("-12°"));
    int top_dots = 0, bottom_dots = 0;
    for (int x = 6; x < 108; ++x) {
      top_dots += is_braille(c.at(x, chart.top + 1).ch) || is_braille(c.at(x, chart.top + 2).ch);
      bottom_dots +=
          is_braille(c.at(x, chart.bottom - 1).ch) || is_braille(c.at(x, chart.bottom - 2).ch);
    }
    CHECK(top_dots > 0);
    CHECK(bottom_dots > 0);
  }
  {
    // A flat line is not blown up to fill the pane: the autoscale keeps a smallest span.
    const TextCanvas c = plot_pane(rig, s, h, plot_ui(PlotSignals::Temperature, true), 110, 19);
    INFO(c.to_text());
    CHECK_THAT(c.row_text(chart.top), Contains("41.0°C"));
    CHECK_THAT(c.row_text(chart.bottom), Contains("39.0°C"));
    for (int x = 6; x < 108; ++x) {
      for (int y = chart.top; y <= chart.bottom; ++y) {
        if (is_braille(c.at(x, y).ch)) CHECK(std::abs(y - (chart.top + chart.bottom) / 2) <= 1);
      }
    }
    // Fixed: from a cool room to the firmware's shutdown.
    const TextCanvas f = plot_pane(rig, s, h, plot_ui(PlotSignals::Temperature, false), 110, 19);
    INFO(f.to_text());
    CHECK_THAT(f.row_text(chart.top), Contains("80°C"));
    CHECK_THAT(f.row_text(chart.bottom), Contains("20°C"));
  }
}

TEST_CASE("the plot names its servo and signals, with a legend and units", "[view][plot]") {
  ViewRig rig(4);
  const double now = 20.0;
  ServoHistory h = sine_history(rig, 30.0, 4.0, now, [](LoopSnapshot& s) {
    s.late_s = 0.0004 + 0.0002 * std::sin(s.t_s);
    s.param_value[10] = 30.0 + std::sin(s.t_s);
  });
  LoopSnapshot s = at_time(rig, now, 0.0);
  UiState ui = plot_ui(PlotSignals::Angles);
  ui.servo_cursor = 2;
  rig.robot.modules[2].servo_id = 17;
  TextCanvas c = plot_pane(rig, s, h, ui, 110, 19);
  std::string text = c.to_text();
  INFO(text);
  CHECK_THAT(c.row_text(0), Contains("m2 id17 angles"));
  CHECK_THAT(text, Contains("d desired"));
  CHECK_THAT(text, Contains("g goal"));
  CHECK_THAT(text, Contains("a actual"));
  CHECK_THAT(text, Contains("-10 s"));
  CHECK_THAT(text, Contains("now"));
  // Small: the legend still, shorter.
  c = plot_pane(rig, s, h, ui, 36, 7);
  INFO(c.to_text());
  CHECK_THAT(c.to_text(), Contains("d des"));
  CHECK_THAT(c.to_text(), Contains("a act"));

  ui.plot.signals = PlotSignals::Current;
  c = plot_pane(rig, s, h, ui, 110, 19);
  CHECK_THAT(c.row_text(0), Contains("m2 id17 current"));
  CHECK_THAT(c.to_text(), Contains(" mA"));
  ui.plot.signals = PlotSignals::TrackingError;
  c = plot_pane(rig, s, h, ui, 110, 19);
  CHECK_THAT(c.row_text(0), Contains("error"));
  CHECK_THAT(c.to_text(), Contains("°"));
  ui.plot.signals = PlotSignals::Lateness;
  c = plot_pane(rig, s, h, ui, 110, 19);
  INFO(c.to_text());
  CHECK_THAT(c.row_text(0), Contains("lateness"));
  CHECK_THAT(c.to_text(), Contains(" ms"));
  {
    // On time but for one late tick: the scale starts at zero, not at a margin below it (a tick
    // is never early).
    const ServoHistory spike = sine_history(rig, 30.0, 4.0, now, [](LoopSnapshot& x) {
      x.late_s = std::abs(x.t_s - 15.0) < 0.01 ? 0.003 : 0.00002;
    });
    const TextCanvas l = plot_pane(rig, s, spike, ui, 110, 19);
    INFO(l.to_text());
    CHECK_THAT(l.row_text(17), Contains("│0.0 ms") && !Contains("-"));
    CHECK_THAT(l.row_text(1), Contains("3.2 ms"));
  }
  ui.plot.signals = PlotSignals::Parameter;
  ui.param_cursor = 10;
  s.param_count = rig.param_count();
  c = plot_pane(rig, s, h, ui, 110, 19);
  INFO(c.to_text());
  CHECK_THAT(c.row_text(0), Contains(rig.info.sources[0].param_paths[10]));
  // Fixed: the parameter's own range.
  ui.plot.autoscale = false;
  c = plot_pane(rig, s, h, ui, 110, 19);
  INFO(c.to_text());
  CHECK_THAT(c.row_text(1), Contains("60°"));
  CHECK_THAT(c.row_text(17), Contains("0°"));
}

TEST_CASE("the plot in ASCII has no character beyond ASCII", "[view][plot]") {
  ViewRig rig(4);
  rig.info.ascii = true;
  const ServoHistory h = sine_history(rig, 30.0, 4.0, 20.0);
  const LoopSnapshot s = at_time(rig, 20.0, 0.0);
  for (PlotSignals p : {PlotSignals::Angles, PlotSignals::TrackingError, PlotSignals::Current,
                        PlotSignals::Temperature, PlotSignals::Parameter, PlotSignals::Lateness}) {
    for (const auto& [w, rows] : {std::pair{36, 7}, std::pair{110, 19}}) {
      const TextCanvas c = plot_pane(rig, s, h, plot_ui(p), w, rows);
      INFO(c.to_text());
      int marks = 0;
      for (int y = 0; y < c.height(); ++y) {
        for (int x = 0; x < c.width(); ++x) {
          CHECK(c.at(x, y).ch < 0x80);
          marks += c.at(x, y).ch == U'\'' || c.at(x, y).ch == U'_' || c.at(x, y).ch == U'|';
        }
      }
      if (p == PlotSignals::Angles) CHECK(marks > 5);
    }
  }
}
// ---- The console with the plot --------------------------------------------------------

namespace {

/// The fixture's running sidewinder as the UI saw it over the 20 s before its snapshot: the
/// gait moving, the servos lagging, the lateness wandering.
ServoHistory running_history(const ViewRig& rig, const LoopSnapshot& end) {
  ServoHistory h(rig.robot.module_count());
  const int frames = 600;
  for (int k = 0; k <= frames; ++k) {
    const double ago = (frames - k) * kFrameS;
    LoopSnapshot s = sidewinding_snapshot(rig, end.gait_time_s - ago);
    make_running(s);
    s.t_s = end.t_s - ago;
    s.late_s = 0.0003 + 0.0002 * std::sin(0.7 * s.t_s) + (k == 400 ? 0.006 : 0.0);
    for (std::size_t n = 0; n < s.feedback.size(); ++n) {
      s.feedback[n].current_ma += 120.0 * std::sin(2.0 * s.t_s + static_cast<double>(n));
      s.feedback[n].temperature_c += 0.1 * (s.t_s - end.t_s);
    }
    h.add(s);
  }
  return h;
}

}  // namespace

TEST_CASE("the console with the plot at 80 x 24 and 200 x 50", "[view][plot]") {
  ViewRig rig;
  LoopSnapshot s = sidewinding_snapshot(rig);
  make_running(s);
  const ServoHistory h = running_history(rig, s);
  UiState ui;
  ui.param_cursor = 10;
  ui.servo_cursor = 5;
  ui.plot.shown = true;
  {
    const TextCanvas c = render_console(rig.info, s, h, log_of(s), ui, 80, 24);
    check_fits(c);
    check_golden("plot_80x24", c.to_text());
    // The plot takes the shape's place.
    CHECK_THAT(c.to_text(), Contains("plot · m5 id6 angles") && !Contains("shape"));
    CHECK_THAT(c.to_text(), Contains("-10 s") && Contains("now"));
  }
  {
    const TextCanvas c = render_console(rig.info, s, h, log_of(s), ui, 200, 50);
    check_fits(c);
    check_golden("plot_200x50", c.to_text());
    // Wide: the shape and the plot side by side, the legend with the newest values.
    CHECK_THAT(c.to_text(), Contains("shape") && Contains("plot · m5 id6 angles"));
    CHECK_THAT(c.to_text(), Contains("d desired") && Contains("a actual") && Contains("-5 s"));
  }
  {
    ui.world_view = true;
    ui.plot.signals = PlotSignals::Current;
    const TextCanvas c = render_console(rig.info, s, h, log_of(s), ui, 200, 50);
    check_fits(c);
    CHECK_THAT(c.to_text(), Contains("world") && Contains("plot · m5 id6 current"));
    CHECK_THAT(c.to_text(), !Contains("shape"));
    const TextCanvas narrow = render_console(rig.info, s, h, log_of(s), ui, 80, 24);
    CHECK_THAT(narrow.to_text(), !Contains("world") && Contains("plot · m5 id6 current"));
  }
  // Every signal set fits both sizes.
  for (PlotSignals p : {PlotSignals::Angles, PlotSignals::TrackingError, PlotSignals::Current,
                        PlotSignals::Temperature, PlotSignals::Parameter, PlotSignals::Lateness}) {
    ui.plot.signals = p;
    for (const auto& [w, rows] : {std::pair{80, 24}, std::pair{200, 50}, std::pair{120, 40}}) {
      for (bool autoscale : {true, false}) {
        ui.plot.autoscale = autoscale;
        const TextCanvas c = render_console(rig.info, s, h, log_of(s), ui, w, rows);
        check_fits(c);
        CHECK_THAT(c.to_text(), Contains("plot ·") && Contains("now"));
      }
    }
  }
}

TEST_CASE("the console with the plot in ASCII", "[view][plot]") {
  ViewRig rig;
  rig.info.ascii = true;
  LoopSnapshot s = sidewinding_snapshot(rig);
  make_running(s);
  const ServoHistory h = running_history(rig, s);
  UiState ui;
  ui.param_cursor = 10;
  ui.plot.shown = true;
  const TextCanvas c = render_console(rig.info, s, h, log_of(s), ui, 80, 24);
  check_golden("plot_ascii_80x24", c.to_text());
  for (int y = 0; y < c.height(); ++y) {
    for (int x = 0; x < c.width(); ++x) {
      INFO("cell " << x << ", " << y << ": row " << c.row_text(y));
      REQUIRE(c.at(x, y).ch < 0x80);
    }
  }
  CHECK_THAT(c.to_text(), Contains("plot | m0 id1 angles"));
}

TEST_CASE("the plot without samples, without a clock or past the last servo", "[view][plot]") {
  ViewRig rig(4);
  LoopSnapshot s = at_time(rig, 5.0, 0.0);
  UiState ui = plot_ui(PlotSignals::Angles);
  TextCanvas c = plot_pane(rig, s, ServoHistory(4), ui, 36, 7);
  CHECK_THAT(c.to_text(), Contains("no samples yet"));
  // A servo cursor past the end is on the last servo, as the table shows it.
  const ServoHistory h = sine_history(rig, 30.0, 4.0, 5.0);
  ui.servo_cursor = 99;
  c = plot_pane(rig, s, h, ui, 36, 7);
  CHECK_THAT(c.row_text(0), Contains("m3 id4"));
  CHECK_THAT(c.to_text(), !Contains("no samples"));
  s.t_s = kNaN;  // the newest sample's time stands in
  ui.plot.span_s = kNaN;
  c = plot_pane(rig, s, h, ui, 36, 7);
  CHECK_THAT(c.to_text(), Contains("-10 s") && !Contains("no samples"));
  c = plot_pane(rig, s, ServoHistory(4), ui, 36, 7);
  CHECK_THAT(c.to_text(), Contains("no model time yet"));
  // A servo without a current sensor says so rather than plotting zeros.
  s = at_time(rig, 5.0, 0.0);
  for (ServoFeedback& f : s.feedback) f.current_sensed = false;
  ServoHistory none(4);
  for (int k = 0; k < 30; ++k) {
    s.t_s = 4.0 + k * kFrameS;
    none.add(s);
  }
  ui.plot.signals = PlotSignals::Current;
  c = plot_pane(rig, s, none, ui, 36, 7);
  CHECK_THAT(c.to_text(), Contains("no current sensor"));
}
