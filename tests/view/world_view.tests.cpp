// The dry run's world in the console: the world view (the body on the ground, its trail, the grid
// and its scale), the trail kept by ServoHistory, ui.world's place on the screen. The world
// samples are built by hand from backbone() shapes (view_fixtures.hpp), laid on the ground, turned
// and moved: no locomotion model runs here.

#include <catch2/catch.hpp>

#include <cstdlib>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "snake/view/console_view.hpp"
#include "view_fixtures.hpp"

using namespace snake;
using namespace snake::testing;
using Catch::Matchers::Contains;

namespace {

/// The world view alone, `w` x `h`.
TextCanvas world_canvas(const ConsoleInfo& info, const LoopSnapshot& s, const ServoHistory& h,
                        int w = 60, int rows = 12) {
  TextCanvas c(w, rows);
  draw_world_view(c, 0, 0, w, rows, info, s, h);
  check_fits(c);
  return c;
}

struct Found {
  int x = -1, y = -1;
};

/// The first cell holding `ch` inside the box (its title names the glyphs).
Found find(const TextCanvas& c, char32_t ch) {
  for (int y = 1; y + 1 < c.height(); ++y) {
    for (int x = 1; x + 1 < c.width(); ++x) {
      if (c.at(x, y).ch == ch) return {x, y};
    }
  }
  return {};
}

int count(const TextCanvas& c, char32_t ch, int row = -1) {
  int n = 0;
  for (int y = 1; y + 1 < c.height(); ++y) {
    if (row >= 0 && y != row) continue;
    for (int x = 1; x + 1 < c.width(); ++x) n += c.at(x, y).ch == ch ? 1 : 0;
  }
  return n;
}

/// The grid spacing the view writes ("grid 0.2 m", "grid 5 cm"), metres; -1 when absent.
double grid_spacing(const TextCanvas& c) {
  const std::string text = c.to_text();
  const auto at = text.find("grid ");
  if (at == std::string::npos) return -1.0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str() + at + 5, &end);
  return std::string_view(end).substr(0, 3) == " cm" ? v / 100.0 : v;
}

/// A history that saw the body move along `path` (x, y per second of model time, from t = 0).
ServoHistory walked(const LoopSnapshot& base, const std::vector<std::pair<double, double>>& path) {
  ServoHistory h(base.feedback.size());
  LoopSnapshot s = base;
  for (std::size_t k = 0; k < path.size(); ++k) {
    s.world.t_s = static_cast<double>(k);
    s.world.x_m = path[k].first;
    s.world.y_m = path[k].second;
    h.add(s);
  }
  return h;
}

}  // namespace

// ---- The trail -------------------------------------------------------------------------------

TEST_CASE("the trail keeps 30 s of positions, thinned, and restarts when the clock goes back",
          "[view][world]") {
  ViewRig rig;
  LoopSnapshot s = sidewinding_snapshot(rig);
  ServoHistory h(16);
  // A real robot: no world, no trail.
  h.add(s);
  CHECK(h.trail().empty());

  s.world = straight_at(rig.robot, 0.0, 0.0, 0.0);
  // 45 s of snapshots at 100 Hz (far denser than the trail keeps), moving along +x at 2 cm/s.
  for (int k = 0; k <= 4500; ++k) {
    s.world.t_s = 0.01 * k;
    s.world.x_m = 0.02 * s.world.t_s;
    s.world.y_m = -0.5;
    h.add(s);
  }
  const std::vector<TrailPoint> trail = h.trail();
  REQUIRE(trail.size() >= 500);
  CHECK(trail.size() <= ServoHistory::kTrailCapacity);
  CHECK(trail.back().t_s > 45.0 - ServoHistory::kTrailSpacingS);
  CHECK(trail.back().x_m == Approx(0.02 * trail.back().t_s));
  CHECK(trail.front().t_s >= 45.0 - ServoHistory::kTrailSpanS);
  CHECK(trail.front().t_s <= 45.0 - ServoHistory::kTrailSpanS + 0.2);
  for (std::size_t i = 1; i < trail.size(); ++i) {
    INFO(i);
    CHECK(trail[i].t_s - trail[i - 1].t_s >= ServoHistory::kTrailSpacingS - 1e-9);
    CHECK(trail[i].x_m > trail[i - 1].x_m);
    CHECK(trail[i].y_m == -0.5);
  }

  // A new dry run: its clock starts again, its trail does not join the old one.
  s.world.t_s = 0.5;
  s.world.x_m = 3.0;
  h.add(s);
  REQUIRE(h.trail().size() == 1);
  CHECK(h.trail().front().x_m == 3.0);
}

// ---- The world view --------------------------------------------------------------------------

TEST_CASE("the world view draws the body where the sample says, on a grid that moves under it",
          "[view][world]") {
  ViewRig rig;
  LoopSnapshot s = sidewinding_snapshot(rig);
  const ServoHistory none(16);

  // Heading +x: the head is right of the body's centre, on its row; the body lies along a row.
  s.world = straight_at(rig.robot, 0.1, 0.0, 0.0);
  TextCanvas c = world_canvas(rig.info, s, none);
  INFO(c.to_text());
  const Found head = find(c, U'◉');
  REQUIRE(head.x >= 0);
  const int centre_col = 1 + (58 - 1) / 2;
  CHECK(head.x > centre_col + 10);
  CHECK(count(c, U'●', head.y) > 20);  // the whole body on the head's row

  // Heading 180: the head is left of the centre; heading 90 (+y): above it, the body upright.
  s.world = straight_at(rig.robot, 0.1, 0.0, 180.0);
  const Found back = find(world_canvas(rig.info, s, none), U'◉');
  CHECK(back.x < centre_col - 10);
  s.world = straight_at(rig.robot, 0.1, 0.0, 90.0);
  const TextCanvas up = world_canvas(rig.info, s, none, 60, 24);
  const Found north = find(up, U'◉');
  CHECK(north.y < 1 + (21 - 1) / 2 - 2);  // above the centre row by more than two rows
  CHECK(std::abs(north.x - centre_col) <= 1);

  // As x grows the body keeps the centre and the ground moves under it: the line through the
  // origin (where the run started) moves left by x's change at the map's scale.
  int last_axis = 1000;
  for (const double x : {0.0, 0.1, 0.2, 0.3}) {
    s.world = straight_at(rig.robot, x, 0.0, 0.0);
    const TextCanvas m = world_canvas(rig.info, s, none);
    INFO("x " << x << "\n" << m.to_text());
    CHECK(find(m, U'◉').x == head.x);
    const Found axis = find(m, U'│');
    REQUIRE(axis.x >= 0);
    CHECK(axis.x < last_axis);
    last_axis = axis.x;
    // The scale says how far: the axis is x / (grid / 8 columns) left of the centre.
    const double cols_per_m = 8.0 / grid_spacing(m);
    CHECK(std::abs((centre_col - axis.x) - x * cols_per_m) <= 1.0);
  }
  CHECK_THAT(c.to_text(), Contains("x 0.10  y 0.00 m"));
  CHECK_THAT(c.to_text(), Contains("hdg 0°"));
  CHECK_THAT(c.to_text(), Contains("→x ↑y"));
}

TEST_CASE("the world view shows the trail behind the body", "[view][world]") {
  ViewRig rig;
  LoopSnapshot s = sidewinding_snapshot(rig);
  // Sideways to the left (+y) for 10 s at 3 cm/s, the body across its path (heading 0).
  std::vector<std::pair<double, double>> path;
  for (int k = 0; k <= 10; ++k) path.emplace_back(0.0, 0.03 * k);
  s.world = straight_at(rig.robot, 0.0, 0.3, 0.0);
  const ServoHistory h = walked(s, path);
  const TextCanvas c = world_canvas(rig.info, s, h, 60, 20);
  INFO(c.to_text());
  const Found head = find(c, U'◉');
  REQUIRE(head.x >= 0);
  // The trail runs down from the body (where it came from), in the centre column, never above it.
  int below = 0, above = 0;
  for (int y = 1; y + 1 < c.height(); ++y) {
    for (int x = 1; x + 1 < c.width(); ++x) {
      if (c.at(x, y).ch != U'•') continue;
      (y > head.y ? below : above) += 1;
    }
  }
  CHECK(below >= 3);
  CHECK(above == 0);
  // Without the history, no trail.
  CHECK(count(world_canvas(rig.info, s, ServoHistory(16), 60, 20), U'•') == 0);
}

TEST_CASE("the grid's scale is written and grows with the trail's extent and a smaller pane",
          "[view][world]") {
  ViewRig rig;
  LoopSnapshot s = sidewinding_snapshot(rig);
  s.world = straight_at(rig.robot, 2.0, 0.0, 0.0);
  const ServoHistory none(16);
  const double alone = grid_spacing(world_canvas(rig.info, s, none, 60, 12));
  CHECK(alone == Approx(0.2));  // 0.91 m of body in 58 columns: 1 col = 2.5 cm

  // A trail reaching 1 m behind: the map zooms out a step to keep it in sight.
  const ServoHistory short_trail = walked(s, {{1.0, 0.0}, {1.5, 0.0}, {2.0, 0.0}});
  const double with_trail = grid_spacing(world_canvas(rig.info, s, short_trail, 60, 12));
  CHECK(with_trail > alone);
  // A trail from far away: it zooms out one step at most; the body stays readable.
  const ServoHistory long_trail = walked(s, {{-40.0, 0.0}, {2.0, 0.0}});
  const TextCanvas far = world_canvas(rig.info, s, long_trail, 60, 12);
  CHECK(grid_spacing(far) == Approx(0.5));
  CHECK(count(far, U'●') >= 10);

  // A narrower pane needs a coarser grid for the same body.
  CHECK(grid_spacing(world_canvas(rig.info, s, none, 30, 12)) > alone);
  // The scale stays written in the smallest pane the layout gives it.
  const TextCanvas tiny = world_canvas(rig.info, s, none, 36, 7);
  INFO(tiny.to_text());
  CHECK(grid_spacing(tiny) > 0.0);
}

TEST_CASE("without a world the world view says why instead of drawing an empty map",
          "[view][world]") {
  ViewRig rig;
  LoopSnapshot s = sidewinding_snapshot(rig);
  rig.info.dry_run = false;
  CHECK_THAT(world_canvas(rig.info, s, ServoHistory(16)).to_text(),
             Contains("no world view: real servos"));
  rig.info.dry_run = true;
  CHECK_THAT(world_canvas(rig.info, s, ServoHistory(16)).to_text(), Contains("no world view yet"));
}

TEST_CASE("the world view with ASCII draws ASCII only", "[view][world][ascii]") {
  ViewRig rig;
  rig.info.ascii = true;
  LoopSnapshot s = sidewinding_snapshot(rig);
  s.world = world_at(rig.robot, s.desired_deg, 0.4, -0.2, 217.0);
  s.world.speed_m_s = 0.031;
  std::vector<std::pair<double, double>> path;
  for (int k = 0; k <= 20; ++k) path.emplace_back(0.02 * k, -0.01 * k);
  const ServoHistory h = walked(s, path);
  for (const auto& [w, rows] : std::vector<std::pair<int, int>>{{60, 12}, {36, 7}, {100, 30}}) {
    const TextCanvas c = world_canvas(rig.info, s, h, w, rows);
    INFO(c.to_text());
    for (int y = 0; y < c.height(); ++y) {
      for (int x = 0; x < c.width(); ++x) REQUIRE(c.at(x, y).ch < 0x80);
    }
    CHECK_THAT(c.to_text(), Contains("deg"));
  }
  // The shape view on the ground too (its contact marks and ground line).
  TextCanvas shape(60, 12);
  draw_shape_view(shape, 0, 0, 60, 12, rig.info, s);
  for (int y = 0; y < shape.height(); ++y) {
    for (int x = 0; x < shape.width(); ++x) REQUIRE(shape.at(x, y).ch < 0x80);
  }
}

// ---- The whole screen ------------------------------------------------------------------------

TEST_CASE("ui.world puts the world view in the shape's pane, beside it on a wide terminal",
          "[view][world]") {
  ViewRig rig;
  LoopSnapshot s = sidewinding_snapshot(rig);
  make_running(s);
  // Sidewinding moves across its axis: 20 s toward 110 degrees with the body at 20 degrees.
  s.world = world_at(rig.robot, s.desired_deg, -0.21, 0.58, 20.0);
  s.world.t_s = 20.0;
  s.world.speed_m_s = 0.031;
  s.world.distance_m = 0.74;
  // The modules down on the ground touch it.
  for (std::size_t n = 0; n < 16; ++n) {
    s.world.contact[n] = s.world.body[n].z + s.world.body[n + 1].z < 2.0 * kRadius + 0.02;
  }
  std::vector<std::pair<double, double>> path;
  for (int k = 0; k <= 20; ++k) {
    path.emplace_back(-0.21 * k / 20.0 + 0.02 * std::sin(0.8 * k), 0.58 * k / 20.0);
  }
  ServoHistory h = walked(s, path);
  const LogBook log = log_of(s);
  UiState ui;

  TextCanvas shape = render_console(rig.info, s, h, log, ui, 120, 40);
  CHECK_THAT(shape.to_text(), Contains("shape"));
  CHECK_THAT(shape.to_text(), !Contains("world"));

  ui.world_view = true;
  const TextCanvas world = render_console(rig.info, s, h, log, ui, 120, 40);
  check_fits(world);
  check_golden("world_120x40", world.to_text());
  CHECK_THAT(world.to_text(), Contains("world"));
  CHECK_THAT(world.to_text(), !Contains("shape"));
  CHECK_THAT(world.to_text(), Contains("grid "));
  CHECK(find(world, U'•').x >= 0);

  const TextCanvas small = render_console(rig.info, s, h, log, ui, 80, 24);
  check_fits(small);
  CHECK_THAT(small.to_text(), Contains("world"));
  CHECK_THAT(small.to_text(), Contains("grid "));

  const TextCanvas wide = render_console(rig.info, s, h, log, ui, 160, 40);
  check_fits(wide);
  CHECK_THAT(wide.to_text(), Contains("world"));
  CHECK_THAT(wide.to_text(), Contains("shape"));
  // Side by side: both boxes' titles on one row.
  const int title_row = [&] {
    for (int y = 0; y < wide.height(); ++y) {
      if (wide.row_text(y).find("world") != std::string::npos) return y;
    }
    return -1;
  }();
  REQUIRE(title_row >= 0);
  CHECK_THAT(wide.row_text(title_row), Contains("shape"));

  // A real robot: the pane says so.
  rig.info.dry_run = false;
  s.world.valid = false;
  CHECK_THAT(render_console(rig.info, s, h, log, ui, 120, 40).to_text(),
             Contains("no world view: real servos"));

  // ASCII on the whole screen too.
  rig.info.dry_run = true;
  rig.info.ascii = true;
  s.world.valid = true;
  const TextCanvas ascii = render_console(rig.info, s, h, log, ui, 120, 40);
  for (int y = 0; y < ascii.height(); ++y) {
    for (int x = 0; x < ascii.width(); ++x) REQUIRE(ascii.at(x, y).ch < 0x80);
  }
}
