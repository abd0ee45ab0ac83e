// The run report's trail: where the body went on the ground, seen from above.

#include <algorithm>
#include <cmath>
#include <string_view>
#include <utility>

#include "svg_plot.hpp"

namespace snake::report {

void append_trail(std::string& out, const Recording& r, int width) {
  double x_lo = 0.0, x_hi = 0.0, y_lo = 0.0, y_hi = 0.0;
  bool any = false;
  for (const TickRecord& row : r.rows) {
    if (!std::isfinite(row.x_m) || !std::isfinite(row.y_m)) continue;
    x_lo = any ? std::min(x_lo, row.x_m) : row.x_m;
    x_hi = any ? std::max(x_hi, row.x_m) : row.x_m;
    y_lo = any ? std::min(y_lo, row.y_m) : row.y_m;
    y_hi = any ? std::max(y_hi, row.y_m) : row.y_m;
    any = true;
  }
  if (!any) {
    out += "<p>The recording has world columns but no position in them.</p>";
    return;
  }
  // A body that barely moved still gets a plot some 20 cm across, at one scale for x and y.
  const auto widen = [](double& lo, double& hi) {
    const double mid = (lo + hi) / 2.0;
    lo = std::min(lo, mid - 0.1);
    hi = std::max(hi, mid + 0.1);
  };
  widen(x_lo, x_hi);
  widen(y_lo, y_hi);
  const Ticks xt = nice_ticks(x_lo, x_hi, 6, false);
  const Ticks yt = nice_ticks(y_lo, y_hi, 4, false);
  const double avail_w = width - kLeft - 2.0 * kRight;  // room for "x (m)" at the right
  const double scale = std::min(avail_w / (xt.hi - xt.lo), 480.0 / (yt.hi - yt.lo));
  PlotFrame f;
  f.left = kLeft;
  f.top = kAbove;
  f.width = scale * (xt.hi - xt.lo);
  f.height = scale * (yt.hi - yt.lo);
  f.t0 = xt.lo;
  f.t1 = xt.hi;
  f.v0 = yt.lo;
  f.v1 = yt.hi;
  const double h = f.bottom() + kBelow;
  out += "<svg class=\"trail-plot\" width=\"" + std::to_string(width) + "\" height=\"";
  append_number(out, h, 0);
  out += "\" viewBox=\"0 0 " + std::to_string(width) + " ";
  append_number(out, h, 0);
  out += "\">";
  append_value_axis(out, f, yt, "y (m)");
  append_x_axis(out, f, xt, true, "x (m)");
  out += "<path class=\"trail\" data-series=\"trail\" d=\"";
  bool pen_down = false;
  double last_x = 0.0, last_y = 0.0;
  const TickRecord* first = nullptr;
  const TickRecord* last = nullptr;
  for (const TickRecord& row : r.rows) {
    if (!std::isfinite(row.x_m) || !std::isfinite(row.y_m)) {
      pen_down = false;
      continue;
    }
    const double x = f.x(row.x_m), y = f.y(row.y_m);
    if (first == nullptr) first = &row;
    last = &row;
    // Half a pixel from the last point drawn or less changes nothing on the screen.
    if (pen_down && std::hypot(x - last_x, y - last_y) < 0.5) continue;
    out += pen_down ? 'L' : 'M';
    pen_down = true;
    append_number(out, x, 1);
    out += ' ';
    append_number(out, y, 1);
    last_x = x;
    last_y = y;
  }
  out += "\"/>";
  for (const auto& [row, cls] : {std::pair{first, "trail-start"}, std::pair{last, "trail-end"}}) {
    out += "<circle class=\"";
    out += cls;
    out += "\" cx=\"";
    append_number(out, f.x(row->x_m), 1);
    out += "\" cy=\"";
    append_number(out, f.y(row->y_m), 1);
    out += "\" r=\"4\"><title>";
    out += cls == std::string_view("trail-start") ? "start" : "end";
    out += " at t = ";
    append_number(out, row->t_s, 2);
    out += " s</title></circle>";
  }
  // Where the body was at each fault and mark.
  for (const RecordedEvent& e : r.events) {
    if (e.kind != EventKind::Fault && e.kind != EventKind::Mark) continue;
    if (e.row >= r.rows.size()) continue;
    const TickRecord& row = r.rows[e.row];
    if (!std::isfinite(row.x_m) || !std::isfinite(row.y_m)) continue;
    out += "<circle class=\"event ev-";
    out += event_kind_name(e.kind);
    out += "\" data-kind=\"";
    out += event_kind_name(e.kind);
    out += "\" cx=\"";
    append_number(out, f.x(row.x_m), 1);
    out += "\" cy=\"";
    append_number(out, f.y(row.y_m), 1);
    out += "\" r=\"3\"><title>";
    append_escaped(out, event_title(e));
    out += "</title></circle>";
  }
  out += "</svg>";
}

}  // namespace snake::report
