#include "snake/kinematics/backbone.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

using namespace snake;
using Catch::Matchers::WithinAbs;

namespace {

constexpr double kLength = 0.057;
constexpr std::size_t kModules = 16;
constexpr double kPi = 3.14159265358979323846;

/// A robot like the paper's: 16 modules of 57 mm, even ones vertical when upright.
RobotModel robot(Axis even_axis = Axis::Vertical) {
  RobotModel r;
  r.name = "test";
  for (std::size_t n = 0; n < kModules; ++n) {
    r.modules.push_back(ModuleSpec{static_cast<int>(n + 1), 0.0, 1, -90.0, 90.0});
  }
  r.even_module_axis = even_axis;
  r.module_length_m = kLength;
  return r;
}

/// `deg` on every module of one parity (0: even, 1: odd), 0 elsewhere.
std::vector<double> on_parity(std::size_t parity, double deg) {
  std::vector<double> angles(kModules, 0.0);
  for (std::size_t n = parity; n < kModules; n += 2) angles[n] = deg;
  return angles;
}

/// A fixed-seed generator for property checks: the same sequence on every platform (the standard
/// distributions' are not).
struct Lcg {
  std::uint64_t state;
  double uniform(double lo, double hi) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    const double unit = static_cast<double>(state >> 11) / 9007199254740992.0;  // 2^53
    return lo + (hi - lo) * unit;
  }
};

std::vector<double> random_angles(Lcg& rng) {
  std::vector<double> angles(kModules);
  for (double& a : angles) a = rng.uniform(-90.0, 90.0);
  return angles;
}

double distance(const Point3& a, const Point3& b) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) +
                   (a.z - b.z) * (a.z - b.z));
}

Point3 minus(const Point3& a, const Point3& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}

Point3 cross(const Point3& a, const Point3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

double dot(const Point3& a, const Point3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

/// Radius of a regular polygon with sides `side` that turns by `turn_deg` at each corner.
double circumradius(double side, double turn_deg) {
  return side / (2.0 * std::sin(turn_deg * kPi / 360.0));
}

/// Checks that `points[first], points[first + 2], ...` up to `last` lie on one circle of
/// `radius`, whose centre is found from the first three.
void check_on_circle(const std::vector<Point3>& points, std::size_t first, std::size_t last,
                     double radius) {
  const Point3& a = points[first];
  const Point3& b = points[first + 2];
  const Point3& c = points[first + 4];
  // Circumcentre of a triangle in 3-D.
  const Point3 ab = minus(b, a);
  const Point3 ac = minus(c, a);
  const Point3 n = cross(ab, ac);
  const double n2 = dot(n, n);
  const Point3 t1 = cross(n, ab);
  const Point3 t2 = cross(ac, n);
  const double s1 = dot(ac, ac) / (2.0 * n2);
  const double s2 = dot(ab, ab) / (2.0 * n2);
  const Point3 centre{a.x + t1.x * s1 + t2.x * s2, a.y + t1.y * s1 + t2.y * s2,
                      a.z + t1.z * s1 + t2.z * s2};
  for (std::size_t i = first; i <= last; i += 2) {
    CHECK_THAT(distance(points[i], centre), WithinAbs(radius, 1e-9));
  }
}

}  // namespace

TEST_CASE("A straight body is a line along x with the head at half its length", "[kinematics]") {
  const std::vector<double> angles(kModules, 0.0);
  const std::vector<Point3> points = backbone(robot(), angles);
  REQUIRE(points.size() == kModules + 1);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double expected =
        (static_cast<double>(kModules) / 2.0 - static_cast<double>(i)) * kLength;
    CHECK_THAT(points[i].x, WithinAbs(expected, 1e-12));
    CHECK_THAT(points[i].y, WithinAbs(0.0, 1e-12));
    CHECK_THAT(points[i].z, WithinAbs(0.0, 1e-12));
  }
  CHECK_THAT(points.front().x, WithinAbs(8 * kLength, 1e-12));
}

TEST_CASE("Consecutive points are one module length apart for any angles", "[kinematics]") {
  Lcg rng{GENERATE(1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u, 9u, 10u, 11u, 12u)};
  const Orientation orientation = GENERATE(Orientation::Upright, Orientation::OnSide);
  const std::vector<double> angles = random_angles(rng);
  const std::vector<Point3> points = backbone(robot(), angles, orientation);
  REQUIRE(points.size() == kModules + 1);
  Point3 sum;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    CHECK_THAT(distance(points[i], points[i + 1]), WithinAbs(kLength, 1e-12));
  }
  for (const Point3& p : points) {
    sum = {sum.x + p.x, sum.y + p.y, sum.z + p.z};
  }
  // The origin is the centroid.
  CHECK_THAT(sum.x, WithinAbs(0.0, 1e-12));
  CHECK_THAT(sum.y, WithinAbs(0.0, 1e-12));
  CHECK_THAT(sum.z, WithinAbs(0.0, 1e-12));
}

TEST_CASE("A constant lateral angle curves the body right in the x-y plane", "[kinematics]") {
  const double turn = 20.0;
  const std::vector<Point3> points = backbone(robot(), on_parity(1, turn));
  for (const Point3& p : points) CHECK_THAT(p.z, WithinAbs(0.0, 1e-12));
  // Lateral joints 1, 3 ... 13 sit at points 2, 4 ... 14 (the tail joint 15 turns nothing):
  // points 0, 2 ... 16 are the corners of a regular polygon with sides of two modules.
  const double radius = circumradius(2 * kLength, turn);
  check_on_circle(points, 0, kModules, radius);
  CHECK_THAT(distance(points.front(), points.back()),
             WithinAbs(2.0 * radius * std::sin(4.0 * turn * kPi / 180.0), 1e-12));
  // Followed head first (from point i + 2 through i to i - 2) it turns clockwise seen from above.
  for (std::size_t i = 2; i + 2 <= kModules; i += 2) {
    const Point3 turn_axis =
        cross(minus(points[i], points[i + 2]), minus(points[i - 2], points[i]));
    CHECK(turn_axis.z < 0.0);
  }
  // The ends lie toward the centre of curvature, on the right of the middle.
  CHECK(points.front().y < points[kModules / 2].y);
  CHECK(points.back().y < points[kModules / 2].y);
  CHECK(points.front().x > 0.0);
}

TEST_CASE("A constant vertical angle bends the body concave up in the x-z plane", "[kinematics]") {
  const double turn = 15.0;
  const std::vector<Point3> points = backbone(robot(), on_parity(0, turn));
  for (const Point3& p : points) CHECK_THAT(p.y, WithinAbs(0.0, 1e-12));
  // Vertical joints 0, 2 ... 14 sit at points 1, 3 ... 15, the corners of a regular polygon.
  const double radius = circumradius(2 * kLength, turn);
  check_on_circle(points, 1, kModules - 1, radius);
  CHECK_THAT(distance(points[1], points[kModules - 1]),
             WithinAbs(2.0 * radius * std::sin(3.5 * turn * kPi / 180.0), 1e-12));
  CHECK(points.front().z > points[kModules / 2].z);
  CHECK(points.back().z > points[kModules / 2].z);
  CHECK(points.front().x > 0.0);
}

TEST_CASE("On its side the same angles bend the body in the swapped planes", "[kinematics]") {
  const std::vector<Point3> even = backbone(robot(), on_parity(0, 20.0), Orientation::OnSide);
  const std::vector<Point3> odd = backbone(robot(), on_parity(1, 20.0), Orientation::OnSide);
  for (const Point3& p : even) CHECK_THAT(p.z, WithinAbs(0.0, 1e-12));
  for (const Point3& p : odd) CHECK_THAT(p.y, WithinAbs(0.0, 1e-12));
  CHECK(std::abs(even[kModules / 2].y) > 0.01);
  CHECK(std::abs(odd[kModules / 2].z) > 0.01);
  // A module keeps the signs of its role: the same as an upright robot built the other way.
  const std::vector<Point3> built = backbone(robot(Axis::Lateral), on_parity(0, 20.0));
  for (std::size_t i = 0; i < even.size(); ++i) {
    CHECK_THAT(even[i].x, WithinAbs(built[i].x, 1e-12));
    CHECK_THAT(even[i].y, WithinAbs(built[i].y, 1e-12));
    CHECK_THAT(even[i].z, WithinAbs(built[i].z, 1e-12));
  }
}

TEST_CASE("Equal angles on both axes make a nearly planar arc tilted between the planes",
          "[kinematics]") {
  const double turn = GENERATE(5.0, 10.0, 15.0, -10.0);
  std::vector<double> angles(kModules, turn);
  const std::vector<Point3> points = backbone(robot(), angles);
  const Point3& head = points.front();
  const Point3& middle = points[kModules / 2];
  const Point3& tail = points.back();
  Point3 normal = cross(minus(head, middle), minus(tail, middle));
  const double norm = std::sqrt(dot(normal, normal));
  normal = {normal.x / norm, normal.y / norm, normal.z / norm};
  // Neither the lateral arc's plane (normal z) nor the vertical one's (normal y).
  CHECK(std::abs(normal.y) > 0.4);
  CHECK(std::abs(normal.z) > 0.4);
  // Alternating pitch and yaw twist it into a flat helix: off its plane by a few per cent of
  // the arc's depth.
  const double depth =
      std::abs(dot(minus(middle, head), cross(normal, minus(tail, head)))) / distance(tail, head);
  for (const Point3& p : points) {
    CHECK(std::abs(dot(minus(p, middle), normal)) < 0.1 * depth);
  }
}

TEST_CASE("Negating the angles of one axis mirrors the body", "[kinematics]") {
  Lcg rng{GENERATE(21u, 22u, 23u, 24u, 25u, 26u)};
  const std::size_t mirrored_parity = GENERATE(std::size_t{0}, std::size_t{1});
  const std::vector<double> angles = random_angles(rng);
  std::vector<double> mirrored = angles;
  for (std::size_t n = mirrored_parity; n < kModules; n += 2) mirrored[n] = -mirrored[n];
  const std::vector<Point3> a = backbone(robot(), angles);
  const std::vector<Point3> b = backbone(robot(), mirrored);
  // Odd modules are lateral: negating them mirrors y; negating the vertical ones mirrors z.
  const double sy = mirrored_parity == 1 ? -1.0 : 1.0;
  const double sz = -sy;
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK_THAT(b[i].x, WithinAbs(a[i].x, 1e-9));
    CHECK_THAT(b[i].y, WithinAbs(sy * a[i].y, 1e-9));
    CHECK_THAT(b[i].z, WithinAbs(sz * a[i].z, 1e-9));
  }
}

TEST_CASE("No angles in the joint range give a NaN", "[kinematics]") {
  Lcg rng{GENERATE(31u, 32u, 33u, 34u)};
  std::vector<std::vector<double>> poses{std::vector<double>(kModules, 90.0),
                                         std::vector<double>(kModules, -90.0), on_parity(0, 90.0),
                                         on_parity(1, -90.0)};
  std::vector<double> corners(kModules);
  for (double& a : corners) a = rng.uniform(0.0, 1.0) < 0.5 ? -90.0 : 90.0;
  poses.push_back(corners);
  poses.push_back(random_angles(rng));
  for (const Orientation orientation : {Orientation::Upright, Orientation::OnSide}) {
    for (const std::vector<double>& angles : poses) {
      for (const Point3& p : backbone(robot(), angles, orientation)) {
        CHECK(std::isfinite(p.x));
        CHECK(std::isfinite(p.y));
        CHECK(std::isfinite(p.z));
      }
    }
  }
}

TEST_CASE("Missing and non-finite angles are drawn straight", "[kinematics]") {
  std::vector<double> angles = on_parity(1, 20.0);
  const std::vector<Point3> expected = backbone(robot(), angles);
  angles[0] = std::numeric_limits<double>::quiet_NaN();
  angles[2] = std::numeric_limits<double>::infinity();
  angles.push_back(45.0);  // one more than there are modules: ignored
  const std::vector<Point3> got = backbone(robot(), angles);
  REQUIRE(got.size() == expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    CHECK_THAT(got[i].x, WithinAbs(expected[i].x, 1e-12));
    CHECK_THAT(got[i].y, WithinAbs(expected[i].y, 1e-12));
  }
  const std::vector<Point3> straight = backbone(robot(), std::vector<double>(3, 0.0));
  REQUIRE(straight.size() == kModules + 1);
  CHECK_THAT(straight.front().x, WithinAbs(8 * kLength, 1e-12));
  CHECK_THAT(straight.back().y, WithinAbs(0.0, 1e-12));
}

TEST_CASE("The tail module's angle does not change the shape", "[kinematics]") {
  Lcg rng{41u};
  std::vector<double> angles = random_angles(rng);
  const std::vector<Point3> before = backbone(robot(), angles);
  angles.back() = -angles.back();
  const std::vector<Point3> after = backbone(robot(), angles);
  for (std::size_t i = 0; i < before.size(); ++i) {
    CHECK_THAT(after[i].x, WithinAbs(before[i].x, 1e-12));
    CHECK_THAT(after[i].y, WithinAbs(before[i].y, 1e-12));
    CHECK_THAT(after[i].z, WithinAbs(before[i].z, 1e-12));
  }
}

TEST_CASE("A robot without modules is one point at the origin", "[kinematics]") {
  RobotModel empty;
  const std::vector<Point3> points = backbone(empty, {});
  REQUIRE(points.size() == 1);
  CHECK(points[0].x == 0.0);
  CHECK(points[0].y == 0.0);
  CHECK(points[0].z == 0.0);
}
