// The body-shape view: the desired and the measured backbone from above and from the side, the
// fastest way to see that a gait is wrong.

#include <algorithm>
#include <cmath>
#include <string>

#include "snake/kinematics/backbone.hpp"
#include "snake/view/console_view.hpp"
#include "view_text.hpp"

namespace snake {
namespace {

/// A terminal cell is about twice as tall as it is wide: one row spans two columns' metres.
constexpr double kCellAspect = 2.0;
/// The left gutter holds the "top" and "side" labels, so they never cover the drawing.
constexpr int kGutter = 5;
/// Extents below this are treated as this, so a straight body does not divide by zero.
constexpr double kMinExtentM = 0.01;

struct Extents {
  double min_x = 1e9, max_x = -1e9, min_y = 1e9, max_y = -1e9, min_z = 1e9, max_z = -1e9;

  void add(const std::vector<Point3>& points) {
    for (const Point3& p : points) {
      min_x = std::min(min_x, p.x);
      max_x = std::max(max_x, p.x);
      min_y = std::min(min_y, p.y);
      max_y = std::max(max_y, p.y);
      min_z = std::min(min_z, p.z);
      max_z = std::max(max_z, p.z);
    }
  }
  double lx() const { return std::max(kMinExtentM, max_x - min_x); }
  double ly() const { return std::max(0.0, max_y - min_y); }
  double lz() const { return std::max(0.0, max_z - min_z); }
};

/// One of the two projections, placed in a band of rows of the plot.
struct Band {
  int top = 0;
  int rows = 1;
  bool side = false;  ///< x-z (from the side) rather than x-y (from above)
};

class Plot {
 public:
  Plot(view::Area& area, const Extents& e, double cells_per_m, int width)
      : area_(area), e_(e), s_(cells_per_m) {
    x_pad_ = std::max(0, (width - 1 - static_cast<int>(std::lround(e.lx() * s_))) / 2);
  }

  /// Rows a projection of vertical extent `extent_m` needs at this scale.
  static int rows_for(double extent_m, double cells_per_m) {
    return static_cast<int>(std::floor(extent_m * cells_per_m / kCellAspect + 0.5)) + 1;
  }

  void line(const std::vector<Point3>& points, const Band& band, char32_t ch, Role role) {
    for (std::size_t i = 0; i + 1 < points.size(); ++i) {
      const auto [c0, r0] = cell(points[i], band);
      const auto [c1, r1] = cell(points[i + 1], band);
      // Twice as many samples as cells crossed: no gaps in steep stretches.
      const double cells = std::max(std::abs(c1 - c0), std::abs(r1 - r0));
      const int steps = std::max(1, static_cast<int>(std::ceil(cells * 2.0)));
      for (int k = 0; k <= steps; ++k) {
        const double t = static_cast<double>(k) / steps;
        put(c0 + t * (c1 - c0), r0 + t * (r1 - r0), ch, role);
      }
    }
  }

  void mark(const Point3& p, const Band& band, char32_t ch, Role role) {
    const auto [c, r] = cell(p, band);
    put(c, r, ch, role);
  }

 private:
  std::pair<double, double> cell(const Point3& p, const Band& band) const {
    const double v = band.side ? p.z : p.y;
    const double v_max = band.side ? e_.max_z : e_.max_y;
    const double extent = band.side ? e_.lz() : e_.ly();
    const int pad = (band.rows - rows_for(extent, s_)) / 2;
    // Screen columns grow with x (toward the head); screen rows grow downward, so up is -v.
    return {(p.x - e_.min_x) * s_ + x_pad_, band.top + pad + (v_max - v) * s_ / kCellAspect};
  }

  void put(double col, double row, char32_t ch, Role role) {
    area_.put_char(kGutter + static_cast<int>(std::lround(col)), static_cast<int>(std::lround(row)),
                   ch, role);
  }

  view::Area& area_;
  const Extents& e_;
  double s_;
  int x_pad_ = 0;
};

double distance(const Point3& a, const Point3& b) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) +
                   (a.z - b.z) * (a.z - b.z));
}

}  // namespace

void draw_shape_view(TextCanvas& canvas, int x, int y, int w, int h, const ConsoleInfo& info,
                     const LoopSnapshot& snapshot) {
  const view::Glyphs& g = view::glyphs(info.ascii);
  view::Area area(canvas, x, y, w, h);
  area.fill(0, 0, w, h);
  std::string title = "shape ";
  view::append_utf8(title, g.desired);
  title += " desired ";
  view::append_utf8(title, g.actual);
  title += " actual ";
  view::append_utf8(title, g.head);
  title += " head";
  area.box(title, info.ascii);
  view::Area inner(canvas, x + 1, y + 1, w - 2, h - 2);
  const int plot_w = inner.width() - kGutter;
  if (inner.height() <= 0 || plot_w < 2) return;
  const RobotModel* robot = info.robot;
  if (robot == nullptr || robot->module_count() == 0) {
    inner.put(1, 0, "no robot", Role::Dim);
    return;
  }

  const std::size_t m = robot->module_count();
  const Orientation orientation = snapshot.on_side ? Orientation::OnSide : Orientation::Upright;
  std::vector<double> desired(m, 0.0), present(m, 0.0);
  std::copy_n(snapshot.desired_deg.begin(), std::min(m, snapshot.desired_deg.size()),
              desired.begin());
  // The measured shape only when every servo has been read: a missing joint would bend it wrong.
  bool have_actual = snapshot.feedback.size() >= m;
  for (std::size_t n = 0; n < m && have_actual; ++n) {
    have_actual = snapshot.feedback[n].ever_read;
    present[n] = snapshot.feedback[n].position_deg;
  }
  const std::vector<Point3> want = backbone(*robot, desired, orientation);
  const std::vector<Point3> got =
      have_actual ? backbone(*robot, present, orientation) : std::vector<Point3>{};
  if (want.empty()) return;
  Extents e;
  e.add(want);
  e.add(got);

  const int label_rows = inner.height() >= 3 ? 1 : 0;
  const int plot_h = inner.height() - label_rows;
  const bool two_views = plot_h >= 2;
  // A blank row between the views where it costs little, so they never read as one curve.
  const int gap = plot_h >= 8 ? 1 : 0;
  // One scale for both views and both axes, so the drawing keeps the body's true proportions.
  double s = (plot_w - 1) / e.lx();
  auto rows_needed = [&](double scale) {
    return Plot::rows_for(e.ly(), scale) + (two_views ? gap + Plot::rows_for(e.lz(), scale) : 0);
  };
  for (int k = 0; k < 200 && rows_needed(s) > plot_h; ++k) s *= 0.95;

  Band top{0, Plot::rows_for(e.ly(), s), false};
  Band side{0, two_views ? Plot::rows_for(e.lz(), s) : 0, true};
  const int extra = std::max(0, plot_h - gap - top.rows - side.rows);
  top.rows += extra / 2;
  side.rows += extra - extra / 2;
  side.top = top.rows + gap;
  if (!two_views) top.rows = plot_h;

  inner.put(0, top.top + (top.rows - 1) / 2, "top", Role::Dim);
  if (two_views) inner.put(0, side.top + (side.rows - 1) / 2, "side", Role::Dim);

  Plot plot(inner, e, s, plot_w);
  for (const Band* band : {&top, &side}) {
    if (band->rows <= 0 || (band->side && !two_views)) continue;
    plot.line(want, *band, g.desired, Role::Dim);
    if (have_actual) plot.line(got, *band, g.actual, Role::Normal);
    plot.mark(have_actual ? got.front() : want.front(), *band, g.head, Role::Highlight);
  }

  if (label_rows > 0) {
    const std::vector<Point3>& body = have_actual ? got : want;
    std::string label =
        view::cat({g.head_to_tail, " ", view::fixed(distance(body.front(), body.back()), 2), " m",
                   g.separator, "1 col ", g.approx, " ", view::fixed(100.0 / s, 1), " cm"});
    if (!have_actual) label += view::cat({g.separator, "no readings yet"});
    inner.put(1, inner.height() - 1, view::truncate(label, inner.width() - 1, g.ellipsis),
              Role::Dim);
  }
}

}  // namespace snake
