// The dry run's body on the ground in the views it already had: the shape view level on the
// ground with the modules in contact marked, and the speed and heading on the status bar. The
// world samples are built by hand from backbone() shapes (view_fixtures.hpp): no locomotion model
// runs here.

#include <catch2/catch.hpp>

#include <algorithm>
#include <numbers>
#include <string>
#include <vector>

#include "snake/view/console_view.hpp"
#include "view_fixtures.hpp"

using namespace snake;
using namespace snake::testing;
using Catch::Matchers::Contains;

namespace {

int count(const TextCanvas& c, char32_t ch, int row = -1) {
  int n = 0;
  for (int y = 1; y + 1 < c.height(); ++y) {
    if (row >= 0 && y != row) continue;
    for (int x = 1; x + 1 < c.width(); ++x) n += c.at(x, y).ch == ch ? 1 : 0;
  }
  return n;
}

std::string status_line1(const ConsoleInfo& info, const LoopSnapshot& s, int w) {
  TextCanvas c(w, 2);
  draw_status_bar(c, 0, 0, w, info, s);
  check_fits(c);
  return c.row_text(0);
}

}  // namespace

// ---- The shape view on the ground ------------------------------------------------------------

namespace {

/// The side view's ground row: the row holding the ground line.
int ground_row(const TextCanvas& c) {
  int best = -1, most = 0;
  for (int y = 1; y + 1 < c.height(); ++y) {
    const int n = count(c, U'─', y) + count(c, U'▀', y);
    if (n > most) {
      most = n;
      best = y;
    }
  }
  return most > 10 ? best : -1;
}

/// Rows holding the measured body or the head mark, at or above `below` (exclusive).
std::vector<int> body_rows(const TextCanvas& c) {
  std::vector<int> rows;
  for (int y = 1; y + 1 < c.height(); ++y) {
    if (count(c, U'●', y) + count(c, U'◉', y) > 0) rows.push_back(y);
  }
  return rows;
}

}  // namespace

TEST_CASE("the shape view marks exactly the modules in contact on the ground line",
          "[view][world]") {
  ViewRig rig;
  LoopSnapshot s = sidewinding_snapshot(rig);
  s.world = straight_at(rig.robot, 0.3, -0.1, 30.0);
  const std::vector<std::size_t> touching{0, 3, 4, 9, 15};
  for (std::size_t n = 0; n < 16; ++n) s.world.contact[n] = 0;
  for (const std::size_t n : touching) s.world.contact[n] = 1;
  TextCanvas c(60, 12);
  draw_shape_view(c, 0, 0, 60, 12, rig.info, s);
  check_fits(c);
  INFO(c.to_text());
  const int ground = ground_row(c);
  REQUIRE(ground > 0);
  // The side view's body: the row just above the ground; its head mark and its tail end.
  const int side = ground - 1;
  int head = -1, tail = 1000;
  for (int x = 1; x + 1 < c.width(); ++x) {
    if (c.at(x, side).ch == U'◉') head = x;
    if (c.at(x, side).ch == U'●') tail = std::min(tail, x);
  }
  REQUIRE(head > tail);
  // Each run of contact marks lies under one module, and each module in contact has one.
  std::vector<std::size_t> marked;
  for (int x = 1; x + 1 < c.width(); ++x) {
    if (c.at(x, ground).ch != U'▀') continue;
    int end = x;
    while (c.at(end + 1, ground).ch == U'▀') ++end;
    const double middle = 0.5 * (x + end);
    const double along = (head - middle) / static_cast<double>(head - tail);  // 0 head, 1 tail
    marked.push_back(static_cast<std::size_t>(std::floor(along * 16.0)));
    CHECK(c.at(x, ground).role == Role::Highlight);
    x = end;
  }
  std::sort(marked.begin(), marked.end());  // found tail (left) to head (right)
  CHECK(marked == touching);
  CHECK_THAT(c.to_text(), Contains("5 in contact"));
  CHECK_THAT(c.to_text(), Contains("contact"));
}

TEST_CASE("with a world the shape view is level: the body on the ground, whatever the joints say",
          "[view][world]") {
  ViewRig rig;
  LoopSnapshot s = sidewinding_snapshot(rig);
  // The joints read a vertical arc: from the joints alone the side view curves over rows.
  for (std::size_t n = 0; n < 16; ++n) {
    const bool vertical = rig.robot.axis_of(n, Orientation::Upright) == Axis::Vertical;
    s.desired_deg[n] = s.goal_deg[n] = s.feedback[n].position_deg = vertical ? 15.0 : 0.0;
  }
  TextCanvas joints(60, 12);
  draw_shape_view(joints, 0, 0, 60, 12, rig.info, s);
  CHECK(body_rows(joints).size() > 3);

  // The model says it lies flat on the ground (rolled 90 degrees onto its side, the arc now in
  // the ground's plane): the side view draws it on one row, the top view shows the arc.
  s.world = world_at(rig.robot, s.desired_deg, 1.0, 2.0, -60.0);
  for (Point3& p : s.world.body) {
    const double up = p.z - kRadius;
    p.z = kRadius;
    // The arc's height turned into the ground plane, across the heading.
    const double a = -60.0 * std::numbers::pi / 180.0;
    p.x += -std::sin(a) * up;
    p.y += std::cos(a) * up;
  }
  TextCanvas level(60, 12);
  draw_shape_view(level, 0, 0, 60, 12, rig.info, s);
  check_fits(level);
  INFO(level.to_text());
  const int ground = ground_row(level);
  REQUIRE(ground > 0);
  const std::vector<int> rows = body_rows(level);
  REQUIRE(rows.size() >= 2);
  // The side view: one row, just above the ground.
  CHECK(rows.back() == ground - 1);
  CHECK(std::count(rows.begin(), rows.end(), ground - 2) == 0);
  // The top view (above it) holds the arc over several rows.
  CHECK(rows.size() - 1 >= 3);
}

// ---- The status bar --------------------------------------------------------------------------

TEST_CASE("the dry run's status bar shows the speed and heading at 80 and 120 columns",
          "[view][world][header]") {
  ViewRig rig;
  LoopSnapshot s = sidewinding_snapshot(rig);
  make_running(s);
  s.world = straight_at(rig.robot, 0.5, 0.2, 397.0);  // unwrapped: one turn and 37 degrees
  s.world.speed_m_s = 0.123;
  for (const int w : {80, 120}) {
    const std::string line = status_line1(rig.info, s, w);
    INFO(w << ": " << line);
    CHECK_THAT(line, Contains("12 cm/s"));
    CHECK_THAT(line, Contains("hdg 37°"));
    // What it is doing stays: the state, the gait, the rate.
    CHECK_THAT(line, Contains("RUNNING"));
    CHECK_THAT(line, Contains("sidewinding"));
    CHECK_THAT(line, Contains("Hz"));
  }
  // The longest gait name, a slow crawl and a heading the other way at 80 columns.
  s.gait = 1;
  s.world.speed_m_s = 0.034;
  s.world.heading_deg = -217.0;
  const std::string slow = status_line1(rig.info, s, 80);
  INFO(slow);
  CHECK_THAT(slow, Contains("3.4 cm/s"));
  CHECK_THAT(slow, Contains("hdg 143°"));
  CHECK_THAT(slow, Contains("linear_progression"));
  s.world.speed_m_s = 1.5;
  CHECK_THAT(status_line1(rig.info, s, 120), Contains("1.50 m/s"));

  rig.info.ascii = true;
  CHECK_THAT(status_line1(rig.info, s, 80), Contains("hdg 143 deg"));
}

TEST_CASE("a real robot's status bar has no speed or heading", "[view][world][header]") {
  ViewRig rig;
  LoopSnapshot s = sidewinding_snapshot(rig);
  make_running(s);
  s.world = straight_at(rig.robot, 0.5, 0.2, 37.0);
  s.world.speed_m_s = 0.123;
  rig.info.dry_run = false;
  rig.info.port = "/dev/ttyUSB0";
  for (const int w : {80, 120}) {
    const std::string line = status_line1(rig.info, s, w);
    INFO(line);
    CHECK_THAT(line, !Contains("cm/s"));
    CHECK_THAT(line, !Contains("hdg"));
  }
  // The dry run before its model has stepped: nothing made up either.
  rig.info.dry_run = true;
  s.world.valid = false;
  for (const int w : {80, 120}) {
    const std::string line = status_line1(rig.info, s, w);
    INFO(line);
    CHECK_THAT(line, !Contains("cm/s"));
    CHECK_THAT(line, !Contains("hdg"));
  }
}
