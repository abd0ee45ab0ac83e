// The run report read back as XML: well-formed and self-contained, axes with labels, one series
// per module and signal, the events at their times, the flight reason, the trail only with world
// data, escaped text, gaps and the size of a long run.

#include "snake/report/run_report.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "xml_reader.hpp"

using namespace snake;
using Catch::Matchers::Contains;
using snake::testing::XmlNode;
using snake::testing::XmlReader;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const std::vector<std::string> kSeries = {"desired_deg", "present_deg", "current_ma",
                                          "temperature_c"};

/// A dry run in memory: disarmed, armed at 0.5 s, running from 1 s, a fault at 2.5 s.
Recording make_recording(std::size_t modules = 4, std::size_t rows = 300, double rate_hz = 100.0) {
  Recording r;
  r.path = "/tmp/run.csv";
  r.modules = modules;
  r.source_names = {"sidewinding"};
  r.source_kinds = {"gait"};
  r.robot_name = "snake16";
  r.robot_file = "robots/snake16.toml";
  r.version = "0.1.0";
  r.started_utc = "2026-12-12T17:00:00Z";
  r.rows.resize(rows);
  for (std::size_t i = 0; i < rows; ++i) {
    TickRecord& row = r.rows[i];
    row.resize(modules, 0);
    row.tick = i;
    row.t_s = static_cast<double>(i) / rate_hz;
    row.state = row.t_s < 0.5   ? MotionState::Disarmed
                : row.t_s < 1.0 ? MotionState::Armed
                : row.t_s < 2.5 ? MotionState::Running
                                : MotionState::Fault;
    for (std::size_t m = 0; m < modules; ++m) {
      const double phase = row.t_s * 6.0 + static_cast<double>(m) * 0.7;
      row.desired_deg[m] = 20.0 * std::sin(phase);
      row.goal_deg[m] = row.desired_deg[m];
      row.present_deg[m] = 19.0 * std::sin(phase - 0.2);
      row.current_ma[m] = 150.0 + 80.0 * std::cos(phase);
      row.temperature_c[m] = 30.0 + 0.01 * static_cast<double>(i);
    }
  }
  const auto event = [&](double t, EventKind kind, std::string text) {
    const std::size_t row = static_cast<std::size_t>(std::lround(t * rate_hz));
    r.events.push_back({t, static_cast<std::uint64_t>(row), row, kind, std::move(text)});
  };
  event(0.5, EventKind::Action, "motion.arm");
  event(1.0, EventKind::Action, "motion.start");
  event(1.5, EventKind::Mark, "look <here> & \"there\"");
  event(2.5, EventKind::Fault, "no feedback from servo id 3 <&> for 12 ms");
  return r;
}

std::unique_ptr<XmlNode> parse(const std::string& html) {
  std::unique_ptr<XmlNode> root;
  REQUIRE_NOTHROW(root = XmlReader::parse(html));
  REQUIRE(root->name == "html");
  return root;
}

double number(const std::string& s) {
  std::size_t used = 0;
  const double v = std::stod(s, &used);
  REQUIRE(used == s.size());
  return v;
}

/// The points of an SVG path made of M and L commands only, one list per stretch.
std::vector<std::vector<std::pair<double, double>>> path_points(const std::string& d) {
  std::vector<std::vector<std::pair<double, double>>> stretches;
  std::size_t i = 0;
  while (i < d.size()) {
    const char cmd = d[i++];
    REQUIRE((cmd == 'M' || cmd == 'L'));
    const std::size_t end = d.find_first_of("ML", i);
    const std::string pair = d.substr(i, end == std::string::npos ? std::string::npos : end - i);
    const std::size_t space = pair.find(' ');
    REQUIRE(space != std::string::npos);
    if (cmd == 'M') stretches.emplace_back();
    REQUIRE(!stretches.empty());
    stretches.back().emplace_back(number(pair.substr(0, space)), number(pair.substr(space + 1)));
    i = end == std::string::npos ? d.size() : end;
  }
  return stretches;
}

/// An axis's ticks: each label's value and the position of its tick line (x for an x axis, y
/// for a y axis), in order.
std::vector<std::pair<double, double>> axis_ticks(const XmlNode& axis) {
  const bool x = axis.attr("data-axis") == "x";
  const auto lines = axis.find_all([](const XmlNode& n) { return n.has_class("tick"); });
  const auto labels = axis.find_all([](const XmlNode& n) { return n.has_class("tick-label"); });
  REQUIRE(lines.size() == labels.size());
  std::vector<std::pair<double, double>> ticks;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    ticks.emplace_back(number(labels[i]->all_text()), number(lines[i]->attr(x ? "x1" : "y1")));
  }
  return ticks;
}

/// Position of value `v` on an axis, from its first and last labelled ticks.
double position_of(const std::vector<std::pair<double, double>>& ticks, double v) {
  REQUIRE(ticks.size() >= 2);
  const auto [v0, p0] = ticks.front();
  const auto [v1, p1] = ticks.back();
  return p0 + (v - v0) / (v1 - v0) * (p1 - p0);
}

const XmlNode* only(const std::vector<const XmlNode*>& nodes) {
  REQUIRE(nodes.size() == 1);
  return nodes.front();
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

}  // namespace

TEST_CASE("the report parses as XML and needs nothing from elsewhere", "[report]") {
  const std::string html = run_report_html(make_recording());
  const auto root = parse(html);
  CHECK(html.rfind("<!DOCTYPE html>", 0) == 0);
  const std::string text = lower(html);
  CHECK(text.find("<script") == std::string::npos);
  CHECK(text.find("http") == std::string::npos);
  CHECK(text.find("url(") == std::string::npos);
  CHECK(text.find("@import") == std::string::npos);
  CHECK(root->find_all([](const XmlNode& n) {
              return n.has("src") || n.has("href") || n.has("xlink:href") || n.name == "link" ||
                     n.name == "img" || n.name == "iframe" || n.name == "object" ||
                     n.name == "embed";
            })
            .empty());
  for (const XmlNode* n : root->find_all([](const XmlNode&) { return true; })) {
    for (const auto& [key, value] : n->attrs) CHECK(lower(key).rfind("on", 0) != 0);
  }
  const XmlNode* head = only(root->find_all("head"));
  CHECK(only(head->find_all("title"))->all_text() == "Run report: run.csv");
}

TEST_CASE("every module has one path per signal, on axes with labels and units", "[report]") {
  const Recording r = make_recording(5);
  const auto root = parse(run_report_html(r));
  for (std::size_t m = 0; m < r.modules; ++m) {
    for (const std::string& series : kSeries) {
      INFO("module " << m << " " << series);
      const XmlNode* path = only(root->find_all([&](const XmlNode& n) {
        return n.name == "path" && n.attr("data-module") == std::to_string(m) &&
               n.attr("data-series") == series;
      }));
      const auto stretches = path_points(path->attr("d"));
      CHECK(stretches.size() == 1);
      CHECK(stretches.front().size() > 100);
    }
  }
  CHECK(root->find_all([](const XmlNode& n) { return n.has("data-series"); }).size() ==
        r.modules * kSeries.size());
  const auto plots = root->find_all([](const XmlNode& n) { return n.has_class("plot"); });
  REQUIRE(plots.size() == r.modules * 3);
  for (const XmlNode* plot : plots) {
    INFO("module " << plot->attr("data-module") << " plot " << plot->attr("data-plot"));
    const XmlNode* x = only(plot->find_all(
        [](const XmlNode& n) { return n.has_class("axis") && n.attr("data-axis") == "x"; }));
    const XmlNode* y = only(plot->find_all(
        [](const XmlNode& n) { return n.has_class("axis") && n.attr("data-axis") == "y"; }));
    CHECK(x->attr("data-unit") == "s");
    const std::string unit = plot->attr("data-plot") == "angle"     ? "deg"
                             : plot->attr("data-plot") == "current" ? "mA"
                                                                    : "\u00b0C";
    CHECK(y->attr("data-unit") == unit);
    CHECK(only(y->find_all([](const XmlNode& n) {
            return n.has_class("axis-label");
          }))->all_text() == unit);
    CHECK(only(x->find_all([](const XmlNode& n) {
            return n.has_class("axis-label");
          }))->all_text() == "s");
    for (const XmlNode* axis : {x, y}) {
      const auto ticks = axis_ticks(*axis);
      CHECK(ticks.size() >= 2);
      for (std::size_t i = 1; i < ticks.size(); ++i) CHECK(ticks[i].first > ticks[i - 1].first);
    }
    // The time axis starts at the recording's start and ends before its end (2.99 s + a tick).
    const auto t = axis_ticks(*x);
    CHECK(t.front().first == 0.0);
    CHECK(t.back().first <= 3.0);
  }
  // The angles lie within the value axis: -20..20 deg on a scale a little wider.
  const XmlNode* angle = plots.front();
  const auto vt = axis_ticks(*only(angle->find_all(
      [](const XmlNode& n) { return n.has_class("axis") && n.attr("data-axis") == "y"; })));
  CHECK(vt.front().first <= -20.0);
  CHECK(vt.back().first >= 20.0);
  CHECK(vt.back().first <= 40.0);
}

TEST_CASE("the fault is on the timeline at its time, marks apart, every event listed", "[report]") {
  const Recording r = make_recording();
  const auto root = parse(run_report_html(r));
  const XmlNode* timeline =
      only(root->find_all([](const XmlNode& n) { return n.has_class("timeline"); }));
  const auto ticks = axis_ticks(*only(timeline->find_all(
      [](const XmlNode& n) { return n.has_class("axis") && n.attr("data-axis") == "x"; })));
  const XmlNode* fault = only(timeline->find_all(
      [](const XmlNode& n) { return n.has_class("event") && n.attr("data-kind") == "fault"; }));
  CHECK(fault->has_class("ev-fault"));
  CHECK(number(fault->attr("data-t_s")) == 2.5);
  const XmlNode* line = only(fault->find_all("line"));
  CHECK(std::abs(number(line->attr("x1")) - position_of(ticks, 2.5)) < 0.2);
  CHECK_THAT(only(fault->find_all("title"))->all_text(),
             Contains("fault: no feedback from servo id 3 <&> for 12 ms"));
  const XmlNode* mark = only(timeline->find_all(
      [](const XmlNode& n) { return n.has_class("event") && n.attr("data-kind") == "mark"; }));
  CHECK(mark->has_class("ev-mark"));
  CHECK_FALSE(mark->has_class("ev-fault"));
  CHECK(std::abs(number(only(mark->find_all("line"))->attr("x1")) - position_of(ticks, 1.5)) < 0.2);
  CHECK(timeline->find_all([](const XmlNode& n) { return n.has_class("event"); }).size() ==
        r.events.size());
  // The states as bands, the fault's band from its first row to the end.
  const auto bands = timeline->find_all([](const XmlNode& n) { return n.has_class("band"); });
  REQUIRE(bands.size() == 4);
  CHECK(bands[0]->attr("data-state") == "disarmed");
  CHECK(bands[2]->attr("data-state") == "running");
  CHECK(bands[3]->attr("data-state") == "fault");
  CHECK(std::abs(number(bands[3]->attr("x")) - position_of(ticks, 2.5)) < 0.2);
  CHECK(std::abs(number(bands[3]->attr("x")) + number(bands[3]->attr("width")) -
                 position_of(ticks, 3.0)) < 0.2);
  // Every event in the table too, in order; the fault's line behind every plot.
  const XmlNode* table = only(
      root->find_all([](const XmlNode& n) { return n.name == "table" && n.has_class("events"); }));
  const auto rows = table->find_all([](const XmlNode& n) { return n.has("data-kind"); });
  REQUIRE(rows.size() == r.events.size());
  CHECK(rows[3]->attr("data-kind") == "fault");
  CHECK_THAT(rows[3]->all_text(), Contains("no feedback from servo id 3 <&> for 12 ms"));
  for (const XmlNode* plot : root->find_all([](const XmlNode& n) { return n.has_class("plot"); })) {
    CHECK(plot->find_all([](const XmlNode& n) { return n.has_class("ev-fault"); }).size() == 1);
  }
}

TEST_CASE("the report names the run: robot, version, duration, sources, the flight reason",
          "[report]") {
  Recording r = make_recording();
  std::string meta = only(parse(run_report_html(r))->find_all([](const XmlNode& n) {
                       return n.has_class("meta");
                     }))->all_text();
  CHECK_THAT(meta, Contains("/tmp/run.csv"));
  CHECK_THAT(meta, Contains("snake16 (robots/snake16.toml)"));
  CHECK_THAT(meta, Contains("0.1.0"));
  CHECK_THAT(meta, Contains("2026-12-12T17:00:00Z"));
  CHECK_THAT(meta, Contains("3.00 s"));
  CHECK_THAT(meta, Contains("300 rows, ticks 0 to 299"));
  CHECK_THAT(meta, Contains("sidewinding (gait), running 1.50 s"));
  CHECK_THAT(meta, Contains("1 fault"));
  CHECK_THAT(meta, !Contains("Flight reason"));
  r.flight_reason = "no feedback from servo id 3 for 12 ms";
  r.notes = {"an older layout: no voltage columns"};
  const auto root = parse(run_report_html(r));
  meta = only(root->find_all([](const XmlNode& n) { return n.has_class("meta"); }))->all_text();
  CHECK_THAT(meta, Contains("Flight reasonno feedback from servo id 3 for 12 ms"));
  CHECK_THAT(meta, Contains("an older layout: no voltage columns"));
  CHECK(only(root->find_all([](const XmlNode& n) { return n.has_class("flight"); }))->all_text() ==
        "Flight record of a fault: no feedback from servo id 3 for 12 ms");
}

TEST_CASE("the trail is drawn only when the recording has world data", "[report]") {
  Recording r = make_recording();
  const auto trail_paths = [](const XmlNode& root) {
    return root.find_all([](const XmlNode& n) { return n.attr("data-series") == "trail"; });
  };
  CHECK(trail_paths(*parse(run_report_html(r))).empty());
  r.world = true;
  for (TickRecord& row : r.rows) {
    row.x_m = 0.3 * row.t_s;
    row.y_m = 0.05 * std::sin(row.t_s);
  }
  const auto root = parse(run_report_html(r));
  const XmlNode* trail = only(trail_paths(*root));
  const auto points = path_points(trail->attr("d"));
  REQUIRE(points.size() == 1);
  CHECK(points.front().size() > 10);
  // x grows to the right, on an axis in metres that covers the 0.9 m travelled.
  CHECK(points.front().back().first > points.front().front().first);
  const XmlNode* plot =
      only(root->find_all([](const XmlNode& n) { return n.has_class("trail-plot"); }));
  const auto xt = axis_ticks(*only(plot->find_all(
      [](const XmlNode& n) { return n.has_class("axis") && n.attr("data-axis") == "x"; })));
  CHECK(xt.front().first <= 0.0);
  CHECK(xt.back().first >= 0.897);
  CHECK(std::abs(points.front().front().first - position_of(xt, 0.0)) < 0.2);
  CHECK(std::abs(points.front().back().first - position_of(xt, 0.3 * 2.99)) < 0.2);
  // The fault where the body was.
  CHECK(plot->find_all([](const XmlNode& n) { return n.attr("data-kind") == "fault"; }).size() ==
        1);
}

TEST_CASE("text from the recording is escaped", "[report]") {
  Recording r = make_recording();
  r.path = "/tmp/a<b>&c.csv";
  r.robot_name = "snake\"16'";
  ReportOptions options;
  options.title = "<b>run</b> & more";
  const std::string html = run_report_html(r, options);
  CHECK(html.find("<b>") == std::string::npos);
  CHECK_THAT(html, Contains("look &lt;here&gt; &amp; &quot;there&quot;"));
  CHECK_THAT(html, Contains("/tmp/a&lt;b&gt;&amp;c.csv"));
  const auto root = parse(html);
  CHECK(only(root->find_all("h1"))->all_text() == "<b>run</b> & more");
  CHECK_THAT(root->all_text(), Contains("look <here> & \"there\""));
  CHECK_THAT(root->all_text(), Contains("snake\"16'"));
}

TEST_CASE("NaN readings are gaps in their line, not zeros", "[report]") {
  Recording r = make_recording();
  for (std::size_t i = 100; i < 150; ++i) r.rows[i].present_deg[1] = kNaN;
  r.rows[200].current_ma[2] = kNaN;
  for (TickRecord& row : r.rows) row.temperature_c[3] = kNaN;
  const auto root = parse(run_report_html(r));
  const auto series = [&](int m, const char* name) {
    return path_points(only(root->find_all([&](const XmlNode& n) {
                         return n.attr("data-module") == std::to_string(m) &&
                                n.attr("data-series") == name;
                       }))->attr("d"));
  };
  CHECK(series(0, "present_deg").size() == 1);
  const auto gapped = series(1, "present_deg");
  REQUIRE(gapped.size() == 2);
  // The gap spans the missing second half-second: from t = 0.99 s to t = 1.50 s.
  CHECK(gapped[1].front().first - gapped[0].back().first > 50.0 * 0.5);
  CHECK(series(2, "current_ma").size() == 2);
  CHECK(series(3, "temperature_c").empty());  // the path is there, with nothing to draw
}

TEST_CASE("a ten-minute 16-module run stays a few MB and keeps one-tick spikes both ways",
          "[report][slow]") {
  Recording r = make_recording(16, 60000, 100.0);
  // A steady current with one tick up at t = 300.5 s and one down at t = 450.5 s, each in the
  // middle of its pixel column (the columns are 1.47 s wide and begin at 300 and 450 s).
  for (TickRecord& row : r.rows) row.current_ma[5] = 100.0;
  r.rows[30050].current_ma[5] = 5000.0;
  r.rows[45050].current_ma[5] = -3000.0;
  const std::string html = run_report_html(r);
  INFO("the report is " << html.size() << " bytes");
  CHECK(html.size() < 3'000'000);
  const auto root = parse(html);
  const XmlNode* plot = only(root->find_all([](const XmlNode& n) {
    return n.has_class("plot") && n.attr("data-module") == "5" && n.attr("data-plot") == "current";
  }));
  const auto points = path_points(only(plot->find_all("path"))->attr("d"));
  REQUIRE(points.size() == 1);
  const auto& line = points.front();
  // At most two points per pixel column of the plot.
  const auto xt = axis_ticks(*only(plot->find_all(
      [](const XmlNode& n) { return n.has_class("axis") && n.attr("data-axis") == "x"; })));
  const double plot_px = position_of(xt, 600.0) - position_of(xt, 0.0);
  CHECK(static_cast<double>(line.size()) <= 2.0 * (plot_px + 2.0));
  const auto yt = axis_ticks(*only(plot->find_all(
      [](const XmlNode& n) { return n.has_class("axis") && n.attr("data-axis") == "y"; })));
  const auto by_y = [](const auto& a, const auto& b) { return a.second < b.second; };
  const auto top = std::min_element(line.begin(), line.end(), by_y);
  CHECK(std::abs(top->second - position_of(yt, 5000.0)) < 0.2);
  CHECK(std::abs(top->first - position_of(xt, 300.5)) < 0.2);
  const auto bottom = std::max_element(line.begin(), line.end(), by_y);
  CHECK(std::abs(bottom->second - position_of(yt, -3000.0)) < 0.2);
  CHECK(std::abs(bottom->first - position_of(xt, 450.5)) < 0.2);
}

TEST_CASE("a recording without rows still gives a page", "[report]") {
  Recording r;
  r.path = "empty.csv";
  const auto root = parse(run_report_html(r));
  CHECK_THAT(root->all_text(), Contains("The recording has no rows."));
  CHECK(root->find_all([](const XmlNode& n) { return n.name == "svg"; }).empty());
}
