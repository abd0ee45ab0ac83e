// The body-shape view: the desired and the measured backbone from above and from the side, the
// fastest way to see that a gait is wrong; in the dry run level on the ground, contacts marked.

#include <algorithm>
#include <cmath>
#include <numbers>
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
  int reserved = 0;   ///< rows kept free under the drawing (the ground line)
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

  /// The ground under the side view, one row below the body's lowest point (where it rests),
  /// across the body's length; each module in contact marked on it between its two joints (the
  /// joints' own columns stay ground, so neighbours in contact read as separate marks).
  void ground(const std::vector<Point3>& body, const std::vector<std::uint8_t>& contact,
              const Band& band, char32_t line, char32_t touch) {
    const int row =
        band.top + (band.rows - band.reserved - rows_for(e_.lz(), s_)) / 2 + rows_for(e_.lz(), s_);
    auto col = [&](const Point3& p) { return static_cast<int>(std::lround(cell(p, band).first)); };
    const int from = x_pad_;
    const int to = x_pad_ + static_cast<int>(std::lround(e_.lx() * s_));
    for (int c = from; c <= to; ++c) put(c, row, line, Role::Dim);
    for (std::size_t n = 0; n + 1 < body.size() && n < contact.size(); ++n) {
      if (contact[n] == 0) continue;
      const int a = col(body[n]), b = col(body[n + 1]);
      int lo = std::min(a, b) + 1, hi = std::max(a, b) - 1;
      if (lo > hi) lo = hi = (a + b) / 2;  // a module narrower than two cells: its middle
      for (int c = lo; c <= hi; ++c) put(c, row, touch, Role::Highlight);
    }
  }

 private:
  std::pair<double, double> cell(const Point3& p, const Band& band) const {
    const double v = band.side ? p.z : p.y;
    const double v_max = band.side ? e_.max_z : e_.max_y;
    const double extent = band.side ? e_.lz() : e_.ly();
    const int pad = (band.rows - band.reserved - rows_for(extent, s_)) / 2;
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

/// The model's body on the ground turned into its heading frame: the centre of mass at the origin,
/// +x along the heading (tail to head, as backbone()'s frame), z up from the ground as it is. A
/// body that rolls stays level here, since the ground, not the shape, sets up. Empty when the
/// sample does not describe `modules` modules with finite points.
std::vector<Point3> level_body(const WorldSample& world, std::size_t modules) {
  if (!world.valid || world.body.size() != modules + 1 || world.contact.size() != modules ||
      !std::isfinite(world.heading_deg) || !std::isfinite(world.x_m) || !std::isfinite(world.y_m)) {
    return {};
  }
  const double a = world.heading_deg * std::numbers::pi / 180.0;
  const double c = std::cos(a), s = std::sin(a);
  std::vector<Point3> out;
  out.reserve(world.body.size());
  for (const Point3& p : world.body) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return {};
    const double dx = p.x - world.x_m, dy = p.y - world.y_m;
    out.push_back(Point3{c * dx + s * dy, -s * dx + c * dy, p.z});
  }
  return out;
}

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
  // The contact mark's legend where the title has room for it (the label counts them anyway).
  const std::string contact_legend = info.ascii ? " # contact" : " ▀ contact";
  if (snapshot.world.valid && text_width(title) + text_width(contact_legend) + 5 <= w) {
    title += contact_legend;
  }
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
  std::vector<Point3> want = backbone(*robot, desired, orientation);
  // In the dry run the model's body on the ground is the measured one: level, with contacts.
  std::vector<Point3> got = level_body(snapshot.world, m);
  const bool level = !got.empty();
  if (level) {
    have_actual = true;
    // The desired shape rests on the same ground: its lowest point at the body's.
    double want_low = 1e9, got_low = 1e9;
    for (const Point3& p : want) want_low = std::min(want_low, p.z);
    for (const Point3& p : got) got_low = std::min(got_low, p.z);
    for (Point3& p : want) p.z += got_low - want_low;
  } else if (have_actual) {
    got = backbone(*robot, present, orientation);
  }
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
  // The ground line takes a row under the side view.
  const int ground_rows = level && two_views && plot_h >= 3 ? 1 : 0;
  auto rows_needed = [&](double scale) {
    return Plot::rows_for(e.ly(), scale) +
           (two_views ? gap + Plot::rows_for(e.lz(), scale) + ground_rows : 0);
  };
  for (int k = 0; k < 200 && rows_needed(s) > plot_h; ++k) s *= 0.95;

  Band top{0, Plot::rows_for(e.ly(), s), false};
  Band side{0, two_views ? Plot::rows_for(e.lz(), s) + ground_rows : 0, true, ground_rows};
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
    if (band->side && ground_rows > 0) {
      plot.ground(got, snapshot.world.contact, *band, info.ascii ? U'-' : U'─',
                  info.ascii ? U'#' : U'▀');
    }
  }

  if (label_rows > 0) {
    const std::vector<Point3>& body = have_actual ? got : want;
    std::string label =
        view::cat({g.head_to_tail, " ", view::fixed(distance(body.front(), body.back()), 2), " m"});
    // Which modules bear the body matters more than the drawing's scale.
    if (level) {
      const auto touching = static_cast<std::size_t>(
          std::count(snapshot.world.contact.begin(), snapshot.world.contact.end(), 1));
      label += view::cat({g.separator, view::integer(touching), " in contact"});
    }
    label += view::cat({g.separator, "1 col ", g.approx, " ", view::fixed(100.0 / s, 1), " cm"});
    if (!have_actual) label += view::cat({g.separator, "no readings yet"});
    inner.put(1, inner.height() - 1, view::truncate(label, inner.width() - 1, g.ellipsis),
              Role::Dim);
  }
}

}  // namespace snake
