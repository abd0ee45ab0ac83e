// Statics of a pose: its ground plane, contacts, support polygon, centre of mass and margin.
#include "snake/kinematics/statics.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "chain.hpp"

namespace snake {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

/// Metres: points whose heights differ by less than this are level (the backbone's rounding is
/// about 1e-17 m; a real tilt of this size is far below any servo's resolution).
constexpr double kLevelM = 1e-9;
/// The settling walk's step bound: each step adds a contact or ends, so a few per point suffice.
constexpr int kMaxSettleSteps = 256;

/// The ground: height(p) = up . p - level.
struct Ground {
  Vector3d up = Vector3d::UnitZ();
  double level = 0.0;
  double height(const Vector3d& p) const { return up.dot(p) - level; }
};

/// `v` without its part along the unit `axis`, normalised; false if (nearly) nothing is left.
bool orthonormal_part(const Vector3d& axis, Vector3d v, Vector3d& out) {
  v -= v.dot(axis) * axis;
  const double norm = v.norm();
  if (!(norm > 1e-9)) return false;
  out = v / norm;
  return true;
}

double cross(const Vector2d& o, const Vector2d& a, const Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

double distance_to_line(const Vector2d& p, const Vector2d& a, const Vector2d& b) {
  const double len = (b - a).norm();
  return len > 0.0 ? std::abs(cross(a, b, p)) / len : (p - a).norm();
}

/// Andrew's monotone chain: the convex hull counter-clockwise; then corners within kLevelM of the
/// line through their neighbours, and between them, are dropped (the backbone's rounding makes a
/// straight side a little crooked, and a tolerance inside the chain itself would drop true
/// corners), leaving one or two points for a point or a line.
std::vector<Vector2d> convex_hull(std::vector<Vector2d> pts) {
  std::sort(pts.begin(), pts.end(), [](const Vector2d& a, const Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  std::vector<Vector2d> hull(2 * pts.size());
  std::size_t k = 0;
  for (const Vector2d& p : pts) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0.0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = pts.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0.0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);  // the last point is the first again
  bool dropped = true;
  while (dropped && hull.size() >= 3) {
    dropped = false;
    for (std::size_t i = 0; i < hull.size() && hull.size() >= 3; ++i) {
      const Vector2d& prev = hull[(i + hull.size() - 1) % hull.size()];
      const Vector2d& next = hull[(i + 1) % hull.size()];
      const Vector2d span = next - prev;
      const double t =
          span.squaredNorm() > 0.0 ? (hull[i] - prev).dot(span) / span.squaredNorm() : 0.5;
      // Between its neighbours, not beyond them: a crooked line's ends stay.
      if (t >= 0.0 && t <= 1.0 && distance_to_line(hull[i], prev, next) < kLevelM) {
        hull.erase(hull.begin() + static_cast<std::ptrdiff_t>(i));
        dropped = true;
      }
    }
  }
  if (hull.size() == 2 && (hull[0] - hull[1]).norm() < kLevelM) hull.pop_back();
  return hull;
}

double distance_to_segment(const Vector2d& p, const Vector2d& a, const Vector2d& b) {
  const Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

/// Signed distance from `p` to the polygon `hull` (counter-clockwise): positive inside. Fewer
/// than three corners: minus the distance to the segment or point.
double signed_margin(const Vector2d& p, const std::vector<Vector2d>& hull) {
  if (hull.empty()) return -std::numeric_limits<double>::max();
  if (hull.size() == 1) return -(p - hull[0]).norm();
  if (hull.size() == 2) return -distance_to_segment(p, hull[0], hull[1]);
  double inside = std::numeric_limits<double>::max();
  double outside = std::numeric_limits<double>::max();
  bool is_inside = true;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Vector2d& a = hull[i];
    const Vector2d& b = hull[(i + 1) % hull.size()];
    const double side = cross(a, b, p) / (b - a).norm();  // positive: left of a->b, inside
    if (side < 0.0) is_inside = false;
    inside = std::min(inside, side);
    outside = std::min(outside, distance_to_segment(p, a, b));
  }
  return is_inside ? inside : -outside;
}

/// Where the body rests under gravity (locomotion.md step 3, exactly): starting from `down`, it
/// pivots about its lowest point, then its lowest edge, in the direction that lowers the centre
/// of mass, until it stands on a face whose polygon holds the centre of mass, or balances on a
/// point or a line with the centre of mass right above it. `q`: the points relative to the
/// centre of mass. Returns the final down direction.
Vector3d settle(const std::vector<Vector3d>& q, Vector3d down) {
  for (int step = 0; step < kMaxSettleSteps; ++step) {
    double deepest = -std::numeric_limits<double>::max();
    for (const Vector3d& p : q) deepest = std::max(deepest, p.dot(down));
    std::vector<std::size_t> low;
    for (std::size_t i = 0; i < q.size(); ++i) {
      if (q[i].dot(down) >= deepest - kLevelM) low.push_back(i);
    }
    // The contacts' shape: a point, a line (along `e`) or a face.
    const Vector3d& a = q[low[0]];
    std::size_t far = low[0];
    for (std::size_t i : low) {
      if ((q[i] - a).norm() > (q[far] - a).norm()) far = i;
    }
    std::vector<std::size_t> pivot = low;
    Vector3d e = Vector3d::Zero();
    bool line = (q[far] - a).norm() > kLevelM;
    if (line) {
      e = (q[far] - a).normalized();
      bool face = false;
      for (std::size_t i : low) {
        const Vector3d r = q[i] - a;
        if ((r - r.dot(e) * e).norm() > kLevelM) face = true;
      }
      if (face) {
        // Project on the ground: x, y any orthonormal pair across `down`.
        Vector3d gx;
        if (!orthonormal_part(down, e, gx)) return down;
        const Vector3d gy = down.cross(gx);
        std::vector<Vector2d> flat;
        for (std::size_t i : low) flat.emplace_back(q[i].dot(gx), q[i].dot(gy));
        const std::vector<Vector2d> hull = convex_hull(flat);
        const Vector2d com(0.0, 0.0);
        if (signed_margin(com, hull) >= -kLevelM || hull.size() < 3) return down;
        // It tips over the polygon's part nearest the centre of mass: an edge, or a corner.
        std::size_t best = 0;
        double best_d = std::numeric_limits<double>::max();
        for (std::size_t i = 0; i < hull.size(); ++i) {
          const double d = distance_to_segment(com, hull[i], hull[(i + 1) % hull.size()]);
          if (d < best_d) best_d = d, best = i;
        }
        const Vector2d h0 = hull[best];
        const Vector2d h1 = hull[(best + 1) % hull.size()];
        const double t = (com - h0).dot(h1 - h0) / (h1 - h0).squaredNorm();
        pivot.clear();
        if (t > 0.0 && t < 1.0) {
          for (std::size_t k = 0; k < low.size(); ++k) {
            if (std::abs(cross(h0, h1, flat[k])) / (h1 - h0).norm() < kLevelM) {
              pivot.push_back(low[k]);
            }
          }
          e = (gx * (h1 - h0).x() + gy * (h1 - h0).y()).normalized();
        } else {
          const Vector2d corner = t <= 0.0 ? h0 : h1;
          for (std::size_t k = 0; k < low.size(); ++k) {
            if ((flat[k] - corner).norm() < kLevelM) pivot.push_back(low[k]);
          }
          line = false;
        }
        if (pivot.empty()) return down;
      } else {
        // On a line: past either end, the centre of mass tips it over that end's point.
        std::size_t lo = low[0];
        std::size_t hi = low[0];
        for (std::size_t i : low) {
          if (q[i].dot(e) < q[lo].dot(e)) lo = i;
          if (q[i].dot(e) > q[hi].dot(e)) hi = i;
        }
        if (q[lo].dot(e) > kLevelM || q[hi].dot(e) < -kLevelM) {
          pivot.assign(1, q[lo].dot(e) > kLevelM ? lo : hi);
          line = false;
        }
      }
    }
    // Turn `down` away from the pivot's direction: the centre of mass falls past it.
    const Vector3d& p = q[pivot[0]];
    const Vector3d r = line ? Vector3d(p - p.dot(e) * e) : p;
    Vector3d w = r - r.dot(down) * down;
    if (!(w.norm() > kLevelM)) return down;  // balanced right above a point or a line
    const Vector3d u = -w.normalized();
    double turn = std::numeric_limits<double>::max();
    for (std::size_t j = 0; j < q.size(); ++j) {
      if (std::find(pivot.begin(), pivot.end(), j) != pivot.end()) continue;
      const double depth = (q[j] - p).dot(down);  // <= 0: not below the pivot
      const double toward = (q[j] - p).dot(u);
      if (depth > -kLevelM && toward <= kLevelM) continue;  // level with it, rising or staying
      const double angle = std::atan2(std::max(0.0, -depth), toward);
      if (angle < 3.0) turn = std::min(turn, angle);  // ~pi: never reached
    }
    if (turn == std::numeric_limits<double>::max()) return down;
    down = (std::cos(turn) * down + std::sin(turn) * u).normalized();
  }
  return down;
}

/// The least-squares plane through the base points, its up the side the base modules' own up
/// axes point to (not the centre of mass's: over a gap or a step's edge the body may hang below
/// its base). A base on one line (within the tolerance) fixes no plane: the one through that line
/// holding the base's mean up is taken, so a centre of mass beside the line reads as tipping.
Ground base_ground(const std::vector<Vector3d>& base, const Vector3d& base_up, const Vector3d& com,
                   double tolerance) {
  Vector3d centre = Vector3d::Zero();
  for (const Vector3d& p : base) centre += p;
  centre /= static_cast<double>(base.size());
  Matrix3d scatter = Matrix3d::Zero();
  for (const Vector3d& p : base) scatter += (p - centre) * (p - centre).transpose();
  const Eigen::SelfAdjointEigenSolver<Matrix3d> eig(scatter);
  const double count = static_cast<double>(base.size());
  const double second = std::sqrt(std::max(0.0, eig.eigenvalues()(1)) / count);
  Ground g;
  if (base.size() >= 3 && second > tolerance) {
    g.up = eig.eigenvectors().col(0).normalized();
  } else {
    const Vector3d along = eig.eigenvectors().col(2).normalized();
    if (!orthonormal_part(along, base_up, g.up) &&
        !orthonormal_part(along, Vector3d::UnitZ(), g.up) &&
        !orthonormal_part(along, Vector3d::UnitY(), g.up)) {
      g.up = Vector3d::UnitZ();
    }
  }
  // The base's up decides; a base standing on edge (its up along the plane) falls back on the
  // centre of mass's side.
  double side = g.up.dot(base_up);
  if (std::abs(side) < 1e-6) side = g.up.dot(com - centre);
  if (side < 0.0) g.up = -g.up;
  g.level = g.up.dot(centre);
  return g;
}

}  // namespace

PoseStatics pose_statics(const RobotModel& robot, std::span<const double> angles_deg,
                         std::span<const std::size_t> base_modules, Orientation orientation,
                         const StaticsOptions& options) {
  PoseStatics out;
  const std::size_t links = robot.module_count();
  if (links == 0) return out;
  // In the chain's frame; the body frame only orients the result, as backbone()'s would.
  const kinematics_detail::Chain chain = kinematics_detail::chain(robot, angles_deg, orientation);
  const kinematics_detail::BodyFrame body =
      kinematics_detail::body_frame(chain, robot.module_length_m);
  const std::vector<Vector3d>& pts = chain.points;

  // Every module weighs the same, so the centre of mass is the mean of the links' middles; the
  // mass still weighs them, should modules ever differ.
  Vector3d com = Vector3d::Zero();
  double mass = 0.0;
  const double module_mass = robot.module_mass_kg > 0.0 ? robot.module_mass_kg : 1.0;
  for (std::size_t n = 0; n < links; ++n) {
    com += module_mass * 0.5 * (pts[n] + pts[n + 1]);
    mass += module_mass;
  }
  com /= mass;

  std::vector<std::uint8_t> in_base(links, 0);
  std::vector<Vector3d> base_points;
  std::vector<std::uint8_t> base_point(pts.size(), 0);
  Vector3d base_up = Vector3d::Zero();
  for (std::size_t n : base_modules) {
    if (n >= links || in_base[n]) continue;
    in_base[n] = 1;
    base_up += chain.frames[n].col(2);
    for (std::size_t i : {n, n + 1}) {
      if (!base_point[i]) base_points.push_back(pts[i]);
      base_point[i] = 1;
    }
  }

  Ground ground;
  if (!base_points.empty()) {
    ground = base_ground(base_points, base_up, com, options.contact_tolerance_m);
  } else {
    std::vector<Vector3d> q;
    q.reserve(pts.size());
    for (const Vector3d& p : pts) q.push_back(p - com);
    ground.up = -settle(q, -body.z);
    double lowest = std::numeric_limits<double>::max();
    for (const Vector3d& p : pts) lowest = std::min(lowest, ground.up.dot(p));
    ground.level = lowest;
  }

  // The ground frame: z up, x the body's mean direction laid on the ground, origin under the
  // backbone's centroid.
  Vector3d gx;
  if (!orthonormal_part(ground.up, body.x, gx) && !orthonormal_part(ground.up, body.y, gx)) {
    gx = body.x;
  }
  const Vector3d gy = ground.up.cross(gx);
  const Vector3d origin = body.origin - ground.height(body.origin) * ground.up;
  auto local = [&](const Vector3d& p) {
    const Vector3d r = p - origin;
    return Point3{r.dot(gx), r.dot(gy), ground.height(p)};
  };

  out.points.reserve(pts.size());
  out.lowest_m = std::numeric_limits<double>::max();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    out.points.push_back(local(pts[i]));
    out.lowest_m = std::min(out.lowest_m, out.points.back().z);
    if (base_point[i]) out.base_error_m = std::max(out.base_error_m, std::abs(out.points[i].z));
  }
  out.centre_of_mass = local(com);

  const double tol = options.contact_tolerance_m;
  std::vector<std::uint8_t> on_ground(pts.size(), 0);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    on_ground[i] = (std::abs(out.points[i].z) <= tol || base_point[i]) ? 1 : 0;
  }
  out.contact.assign(links, 0);
  std::vector<Vector2d> support;
  for (std::size_t n = 0; n < links; ++n) {
    out.contact[n] = (in_base[n] || on_ground[n] || on_ground[n + 1]) ? 1 : 0;
  }
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (on_ground[i]) support.emplace_back(out.points[i].x, out.points[i].y);
  }
  const std::vector<Vector2d> hull = convex_hull(support);
  for (const Vector2d& h : hull) out.support.push_back(Point3{h.x(), h.y(), 0.0});
  out.margin_m = signed_margin(Vector2d(out.centre_of_mass.x, out.centre_of_mass.y), hull);
  return out;
}

}  // namespace snake
