// The world view: the dry run's body on the ground from above, its trail, a grid with its scale.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "snake/view/console_view.hpp"
#include "view_text.hpp"

namespace snake {
namespace {

/// A terminal cell is about twice as tall as it is wide: one row spans two columns' metres.
constexpr double kCellAspect = 2.0;
/// Grid lines every kGridCols columns (kGridCols / kCellAspect rows): with a 1-2-5 spacing the
/// scale is always a round number, and the map zooms in steps rather than breathing with every
/// sample as the trail grows.
constexpr int kGridCols = 8;
constexpr int kGridRows = static_cast<int>(kGridCols / kCellAspect);
/// How far the map zooms out past the body's own fit to keep the trail in sight: one step of the
/// 1-2-5 ladder (x2 or x2.5). Older trail leaves the map rather than the body shrinking to a dot
/// (at 80 x 24 the map has four rows).
constexpr int kTrailZoomSteps = 1;
/// The ladder's steps: 1 cm (step 0) up to 100 m (step 12).
constexpr int kMaxStep = 12;

/// The grid spacing of ladder step k, metres: 0.01, 0.02, 0.05, 0.1, ...
double spacing_m(int k) {
  static constexpr double kMantissa[3] = {1.0, 2.0, 5.0};
  return 0.01 * std::pow(10.0, k / 3) * kMantissa[k % 3];
}

struct Glyphs {
  char32_t grid, axis_h, axis_v, axis_cross, trail, body, head;
};
constexpr Glyphs kUnicode{U'·', U'─', U'│', U'┼', U'•', U'●', U'◉'};
constexpr Glyphs kAscii{U'.', U'-', U'|', U'+', U'*', U'o', U'@'};

/// The map: metres on the ground to cells, centred on the body's centre of mass.
class Map {
 public:
  Map(view::Area& area, int rows, double x0, double y0, int step)
      : area_(area),
        rows_(rows),
        x0_(x0),
        y0_(y0),
        grid_m_(spacing_m(step)),
        m_per_col_(grid_m_ / kGridCols) {}

  double grid_m() const { return grid_m_; }

  /// Column and row (fractional) of a point on the ground: +x to the right, +y up.
  double col(double x) const { return centre_col() + (x - x0_) / m_per_col_; }
  double row(double y) const { return centre_row() - (y - y0_) / (m_per_col_ * kCellAspect); }

  void put(double c, double r, char32_t ch, Role role) {
    const long ci = std::lround(c), ri = std::lround(r);
    if (ci < 0 || ri < 0 || ci >= area_.width() || ri >= rows_) return;
    area_.put_char(static_cast<int>(ci), static_cast<int>(ri), ch, role);
  }

  /// A polyline through ground points, sampled twice per cell crossed so it has no gaps.
  template <typename Points, typename X, typename Y>
  void line(const Points& points, X x_of, Y y_of, char32_t ch, Role role) {
    for (std::size_t i = 0; i + 1 < points.size(); ++i) {
      const double c0 = col(x_of(points[i])), r0 = row(y_of(points[i]));
      const double c1 = col(x_of(points[i + 1])), r1 = row(y_of(points[i + 1]));
      const double cells = std::max(std::abs(c1 - c0), std::abs(r1 - r0));
      // A jump far off the map (a reset) is not drawn as a streak across it.
      if (!std::isfinite(cells) || cells > 4.0 * (area_.width() + rows_)) continue;
      const int steps = std::max(1, static_cast<int>(std::ceil(cells * 2.0)));
      for (int k = 0; k <= steps; ++k) {
        const double t = static_cast<double>(k) / steps;
        put(c0 + t * (c1 - c0), r0 + t * (r1 - r0), ch, role);
      }
    }
    if (points.size() == 1) put(col(x_of(points[0])), row(y_of(points[0])), ch, role);
  }

  /// Grid lines at every multiple of the spacing, the lines through the origin (where the run
  /// started) drawn solid.
  void grid(const Glyphs& g) {
    const int w = area_.width();
    std::vector<int> cols, rows;
    std::vector<bool> col_axis, row_axis;
    const double x_lo = x0_ - centre_col() * m_per_col_;
    const double x_hi = x0_ + (w - 1 - centre_col()) * m_per_col_;
    for (double i = std::ceil(x_lo / grid_m_); i <= std::floor(x_hi / grid_m_); ++i) {
      cols.push_back(static_cast<int>(std::lround(col(i * grid_m_))));
      col_axis.push_back(i == 0.0);
    }
    const double y_span = m_per_col_ * kCellAspect;
    const double y_lo = y0_ - (rows_ - 1 - centre_row()) * y_span;
    const double y_hi = y0_ + centre_row() * y_span;
    for (double i = std::ceil(y_lo / grid_m_); i <= std::floor(y_hi / grid_m_); ++i) {
      rows.push_back(static_cast<int>(std::lround(row(i * grid_m_))));
      row_axis.push_back(i == 0.0);
    }
    for (std::size_t j = 0; j < rows.size(); ++j) {
      for (int c = 0; c < w; ++c) put(c, rows[j], row_axis[j] ? g.axis_h : g.grid, Role::Dim);
    }
    for (std::size_t i = 0; i < cols.size(); ++i) {
      for (int r = 0; r < rows_; ++r) {
        const bool crossing = std::find(rows.begin(), rows.end(), r) != rows.end();
        char32_t ch = col_axis[i] ? g.axis_v : g.grid;
        if (crossing) {
          const bool axis_row = row_axis[static_cast<std::size_t>(
              std::find(rows.begin(), rows.end(), r) - rows.begin())];
          ch = col_axis[i] || axis_row ? g.axis_cross : U'+';
        }
        put(cols[i], r, ch, Role::Dim);
      }
    }
  }

 private:
  double centre_col() const { return (area_.width() - 1) / 2.0; }
  double centre_row() const { return (rows_ - 1) / 2.0; }

  view::Area& area_;
  int rows_;
  double x0_, y0_;
  double grid_m_;
  double m_per_col_;
};

/// The smallest ladder step at which points up to (hx, hy) metres from the centre fit a map of
/// `cols` x `rows` cells.
int fitting_step(double hx, double hy, int cols, int rows) {
  const double half_cols = std::max(0.5, (cols - 1) / 2.0);
  const double half_rows = std::max(0.5, (rows - 1) / 2.0);
  const double need = std::max(hx / half_cols, hy / (half_rows * kCellAspect));
  for (int k = 0; k < kMaxStep; ++k) {
    if (spacing_m(k) / kGridCols >= need * (1.0 - 1e-9)) return k;
  }
  return kMaxStep;
}

struct Reach {
  double x = 0.0, y = 0.0;
  void add(double dx, double dy) {
    if (std::isfinite(dx) && std::isfinite(dy)) {
      x = std::max(x, std::abs(dx));
      y = std::max(y, std::abs(dy));
    }
  }
};

/// "0.2 m" for a grid spacing, "5 cm" below 10 cm.
std::string spacing_text(double m) {
  if (m < 0.095) return view::fixed(m * 100.0, 0) + " cm";
  return view::fixed(m, m < 0.95 ? 1 : 0) + " m";
}

}  // namespace

void draw_world_view(TextCanvas& canvas, int x, int y, int w, int h, const ConsoleInfo& info,
                     const LoopSnapshot& snapshot, const ServoHistory& history) {
  const Glyphs& g = info.ascii ? kAscii : kUnicode;
  view::Area area(canvas, x, y, w, h);
  area.fill(0, 0, w, h);
  std::string title = "world ";
  view::append_utf8(title, g.body);
  title += " body ";
  view::append_utf8(title, g.head);
  title += " head ";
  view::append_utf8(title, g.trail);
  title += " trail";
  // How far back the trail goes, where the title has room for it.
  if (text_width(title) + 10 <= w) title += " 30 s";
  area.box(title, info.ascii);
  view::Area inner(canvas, x + 1, y + 1, w - 2, h - 2);
  if (inner.height() <= 0 || inner.width() <= 0) return;
  const WorldSample& world = snapshot.world;
  if (!world.valid) {
    // Only the dry run's model knows where the body is: a real robot has no world to show.
    const char* note =
        info.dry_run ? "no world view yet: the model has not run" : "no world view: real servos";
    inner.put(1, 0, view::truncate(note, inner.width() - 1, view::glyphs(info.ascii).ellipsis),
              Role::Dim);
    return;
  }

  const int label_rows = inner.height() >= 3 ? 1 : 0;
  const int map_rows = inner.height() - label_rows;
  // The map keeps the body centred rather than recentring it near an edge: the pane is small (a
  // few rows at 80 x 24), and centred the body always has room on every side to show where it
  // heads; the grid and the trail moving under it show the motion.
  const double x0 = world.x_m, y0 = world.y_m;
  Reach body;
  for (const Point3& p : world.body) body.add(p.x - x0, p.y - y0);
  // A margin of a tenth, so the ends do not sit on the map's edge.
  const int body_step =
      fitting_step(body.x * 1.1, body.y * 1.1, inner.width(), std::max(1, map_rows));
  const std::vector<TrailPoint> trail = history.trail();
  Reach all = body;
  for (const TrailPoint& p : trail) all.add(p.x_m - x0, p.y_m - y0);
  const int all_step = fitting_step(all.x * 1.1, all.y * 1.1, inner.width(), std::max(1, map_rows));
  const int step = std::min(all_step, body_step + kTrailZoomSteps);
  Map map(inner, map_rows, x0, y0, step);

  if (map_rows > 0) {
    map.grid(g);
    // Which way is which: +x to the right, +y up (the world's axes: +x was the body's heading at
    // the start).
    const std::string axes = info.ascii ? "->x ^y" : "→x ↑y";
    inner.fill(0, 0, text_width(axes) + 1, 1);
    inner.put(0, 0, axes, Role::Dim);
    map.line(
        trail, [](const TrailPoint& p) { return p.x_m; }, [](const TrailPoint& p) { return p.y_m; },
        g.trail, Role::Normal);
    if (!world.body.empty()) {
      map.line(
          world.body, [](const Point3& p) { return p.x; }, [](const Point3& p) { return p.y; },
          g.body, Role::Normal);
      map.put(map.col(world.body.front().x), map.row(world.body.front().y), g.head,
              Role::Highlight);
    } else {
      map.put(map.col(x0), map.row(y0), g.head, Role::Highlight);
    }
  }

  if (label_rows > 0) {
    // The scale matters most (without it the map has no size), then where the body heads and how
    // fast, then where it is.
    const std::string grid = view::cat({"grid ", spacing_text(map.grid_m())});
    const std::string hdg = view::cat({"hdg ", view::heading_text(world.heading_deg, info.ascii)});
    const std::string speed = view::ground_speed(world.speed_m_s);
    const std::string where =
        view::cat({"x ", view::fixed(world.x_m, 2), "  y ", view::fixed(world.y_m, 2), " m"});
    const std::string gone = view::cat({view::fixed(world.distance_m, 2), " m travelled"});
    const int room = inner.width() - 1;
    const std::vector<std::string> labels{
        view::cat({where, "  ", hdg, "  ", speed, "  ", gone, "  ", grid}),
        view::cat({where, "  ", hdg, "  ", speed, "  ", grid}),
        view::cat({hdg, "  ", speed, "  ", grid}), view::cat({speed, "  ", grid}), grid};
    const auto fits = std::find_if(labels.begin(), labels.end(),
                                   [room](const std::string& l) { return text_width(l) <= room; });
    const std::string& label = fits != labels.end() ? *fits : labels.back();
    inner.put(1, inner.height() - 1, view::truncate(label, room, ""), Role::Normal);
  }
}

}  // namespace snake
