#include "snake/kinematics/statics.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

using namespace snake;
using Catch::Matchers::WithinAbs;

namespace {

constexpr double kLength = 0.057;
constexpr std::size_t kModules = 16;

/// The paper's robot: 16 modules of 57 mm and 0.16 kg, even ones vertical when upright.
RobotModel robot() {
  RobotModel r;
  r.name = "test";
  for (std::size_t n = 0; n < kModules; ++n) {
    r.modules.push_back(ModuleSpec{static_cast<int>(n + 1), 0.0, 1, -90.0, 90.0});
  }
  r.module_length_m = kLength;
  r.module_mass_kg = 0.16;
  return r;
}

std::vector<std::size_t> range(std::size_t first, std::size_t last) {
  std::vector<std::size_t> out;
  for (std::size_t n = first; n <= last; ++n) out.push_back(n);
  return out;
}

/// A flat U lying on the ground: 6 links, a right-angle turn (lateral joint 5), 4 links, another
/// (lateral joint 9), 6 links back: a 6 L by 4 L rectangle open at one end.
std::vector<double> flat_u() {
  std::vector<double> angles(kModules, 0.0);
  angles[5] = 90.0;
  angles[9] = 90.0;
  return angles;
}

double horizontal_distance(const Point3& a, const Point3& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

}  // namespace

TEST_CASE("A straight body lies on a line: every module touches, margin 0 and not stable",
          "[statics]") {
  const RobotModel r = robot();
  const std::vector<double> straight(kModules, 0.0);
  const PoseStatics s = pose_statics(r, straight);
  REQUIRE(s.points.size() == kModules + 1);
  for (std::size_t n = 0; n < kModules; ++n) CHECK(s.contact[n] == 1);
  for (const Point3& p : s.points) CHECK_THAT(p.z, WithinAbs(0.0, 1e-12));
  // The support is the line from head to tail: two corners, the centre of mass on it.
  REQUIRE(s.support.size() == 2);
  CHECK_THAT(horizontal_distance(s.support[0], s.support[1]), WithinAbs(16 * kLength, 1e-9));
  CHECK_THAT(s.centre_of_mass.z, WithinAbs(0.0, 1e-12));
  CHECK_THAT(s.margin_m, WithinAbs(0.0, 1e-9));
  CHECK_FALSE(s.stable());  // a line balances, but not robustly
  CHECK_THAT(s.lowest_m, WithinAbs(0.0, 1e-12));
}

TEST_CASE("A flat U rests on its rectangle with the margin worked out by hand", "[statics]") {
  const RobotModel r = robot();
  const PoseStatics s = pose_statics(r, flat_u());
  for (std::size_t n = 0; n < kModules; ++n) CHECK(s.contact[n] == 1);
  // The hull is the rectangle of points 0, 6, 10 and 16: 6 L by 4 L.
  REQUIRE(s.support.size() == 4);
  double area = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    const Point3& a = s.support[i];
    const Point3& b = s.support[(i + 1) % 4];
    area += a.x * b.y - b.x * a.y;
  }
  CHECK_THAT(area / 2.0, WithinAbs(24 * kLength * kLength, 1e-9));  // CCW: positive
  // By hand, along the long sides: 6 links at 0, 4 at 2 L (mean), 6 at 4 L: y = 2 L, the middle;
  // along them: 6 links averaging 3 L, 4 at 6 L, 6 at 3 L: 60 L / 16 = 3.75 L from the open end.
  // The nearest edges are the long sides, 2 L away.
  CHECK_THAT(s.margin_m, WithinAbs(2 * kLength, 1e-9));
  CHECK(s.stable());
  CHECK_THAT(horizontal_distance(s.centre_of_mass, s.points[0]),
             WithinAbs(std::hypot(3.75, 2.0) * kLength, 1e-9));
}

TEST_CASE("A pose that is not flat settles onto its lowest face", "[statics]") {
  const RobotModel r = robot();
  std::vector<double> angles = flat_u();
  angles[10] = 30.0;  // vertical: lifts the last five links 30 degrees off the ground
  const PoseStatics s = pose_statics(r, angles);
  CHECK_THAT(s.lowest_m, WithinAbs(0.0, 1e-12));
  for (std::size_t n = 0; n <= 11; ++n) CHECK(s.contact[n] == 1);  // link 11 touches at its root
  for (std::size_t n = 12; n < kModules; ++n) CHECK(s.contact[n] == 0);
  CHECK_THAT(s.points[16].z, WithinAbs(5 * kLength * std::sin(30.0 * M_PI / 180.0), 1e-9));
  // By hand, in L with the head at (0, 0): the contacts' hull is (0,0) (6,0) (6,4) (5,4); the
  // lifted links' middles reach back 5 - (j + 0.5) cos 30 for j = 0..4, so the centre of mass is
  // at x = (18 + 24 + 5.5 + 25 - 12.5 cos 30) / 16, y = 32 / 16 = 2; the nearest edge is the
  // diagonal from (0,0) to (5,4), at (4 x - 5 y) / sqrt(41).
  const double cx = (72.5 - 12.5 * std::cos(30.0 * M_PI / 180.0)) / 16.0;
  const double cy = 2.0;
  CHECK_THAT(s.margin_m, WithinAbs((4 * cx - 5 * cy) / std::sqrt(41.0) * kLength, 1e-9));
  CHECK(s.support.size() == 4);
}

TEST_CASE("A head raised high over a narrow base tips, over a wide base it stands", "[statics]") {
  const RobotModel r = robot();
  // The tail (modules 8..15) a narrow zigzag; link 7 swung aside on the ground (lateral joint
  // 7) and the seven modules in front raised from it, leaning out at 60 degrees (vertical
  // joint 6).
  std::vector<double> narrow(kModules, 0.0);
  narrow[9] = 20.0;
  narrow[11] = -20.0;
  narrow[13] = 20.0;
  narrow[7] = 90.0;
  narrow[6] = 60.0;
  const std::vector<std::size_t> base = range(8, 15);
  const PoseStatics tips = pose_statics(r, narrow, base);
  CHECK(tips.margin_m < -0.01);
  CHECK_FALSE(tips.stable());
  CHECK_THAT(tips.base_error_m, WithinAbs(0.0, 1e-9));
  CHECK_THAT(tips.points[0].z, WithinAbs(7 * kLength * std::sin(60.0 * M_PI / 180.0), 1e-9));
  for (std::size_t n : base) CHECK(tips.contact[n] == 1);
  CHECK(tips.contact[7] == 1);
  CHECK(tips.contact[6] == 1);  // its lower end is on the ground
  for (std::size_t n = 0; n < 6; ++n) CHECK(tips.contact[n] == 0);

  // The same raised front over a wide base: the tail as a U under the leaning front.
  std::vector<double> wide = narrow;
  wide[9] = 90.0;
  wide[11] = 0.0;
  wide[13] = 90.0;
  const PoseStatics stands = pose_statics(r, wide, base);
  CHECK_THAT(stands.points[0].z, WithinAbs(tips.points[0].z, 1e-9));
  CHECK(stands.margin_m > 0.01);
  CHECK(stands.stable(0.01));
}

TEST_CASE("A declared base sets the ground even where the pose goes below it", "[statics]") {
  const RobotModel r = robot();
  // The head half flat on top of a step, the tail bent down over its edge (vertical joint 8)
  // and straight again on the floor below (vertical joint 10): two links at 60 degrees.
  std::vector<double> angles(kModules, 0.0);
  angles[8] = -60.0;
  angles[10] = 60.0;
  const std::vector<std::size_t> top = range(0, 7);
  const PoseStatics s = pose_statics(r, angles, top);
  for (std::size_t i = 0; i <= 9; ++i) CHECK_THAT(s.points[i].z, WithinAbs(0.0, 1e-9));
  const double drop = 2 * kLength * std::sin(60.0 * M_PI / 180.0);
  CHECK_THAT(s.lowest_m, WithinAbs(-drop, 1e-9));
  CHECK_THAT(s.points[16].z, WithinAbs(-drop, 1e-9));
  for (std::size_t n = 0; n <= 9; ++n) CHECK(s.contact[n] == 1);  // link 9 touches at the edge
  for (std::size_t n = 10; n < kModules; ++n) CHECK(s.contact[n] == 0);  // no floor modelled
  // Most of the mass hangs below the top, yet up stays the base modules' up.
  CHECK(s.centre_of_mass.z < 0.0);
  // All in one vertical plane: the top's contacts are a line with the centre of mass over it.
  REQUIRE(s.support.size() == 2);
  CHECK_THAT(s.margin_m, WithinAbs(0.0, 1e-9));
  CHECK_FALSE(s.stable());
}

TEST_CASE("The base's own up decides which side is up: a head bent down goes below the ground",
          "[statics]") {
  const RobotModel r = robot();
  std::vector<double> raised(kModules, 0.0);
  raised[9] = 90.0;
  raised[13] = 90.0;
  raised[6] = 60.0;  // vertical: the front lifts (with the tail as a U on the ground)
  std::vector<double> lowered = raised;
  lowered[6] = -60.0;  // the front bends down, as into a gap
  const std::vector<std::size_t> base = range(8, 15);
  const PoseStatics up = pose_statics(r, raised, base);
  CHECK(up.points[0].z > 0.1);
  CHECK_THAT(up.lowest_m, WithinAbs(0.0, 1e-9));
  CHECK_THAT(up.base_error_m, WithinAbs(0.0, 1e-9));
  const PoseStatics down = pose_statics(r, lowered, base);
  CHECK_THAT(down.points[0].z, WithinAbs(-up.points[0].z, 1e-9));
  CHECK_THAT(down.lowest_m, WithinAbs(down.points[0].z, 1e-9));
  // Mirrored through the ground, the centre of mass projects to the same place.
  CHECK_THAT(down.margin_m, WithinAbs(up.margin_m, 1e-9));
}

TEST_CASE("A base that does not lie flat says so", "[statics]") {
  const RobotModel r = robot();
  std::vector<double> angles = flat_u();
  angles[12] = 40.0;  // the last links rise, yet they are declared as the base
  const PoseStatics s = pose_statics(r, angles, range(0, 15));
  CHECK(s.base_error_m > 0.01);
  for (std::size_t n = 0; n < kModules; ++n) CHECK(s.contact[n] == 1);  // declared: in contact
}

TEST_CASE("Any pose comes to rest: on the ground, the centre of mass over its support",
          "[statics]") {
  const RobotModel r = robot();
  // A fixed-seed generator: the same poses on every platform.
  std::uint64_t state = 12345;
  auto uniform = [&](double lo, double hi) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * (static_cast<double>(state >> 11) / 9007199254740992.0);
  };
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<double> angles(kModules);
    const double spread = trial < 150 ? 30.0 : 90.0;
    for (double& a : angles) a = uniform(-spread, spread);
    const PoseStatics s = pose_statics(r, angles);
    INFO("trial " << trial);
    CHECK_THAT(s.lowest_m, WithinAbs(0.0, 1e-9));
    CHECK(s.margin_m >= -1e-9);
    CHECK(s.centre_of_mass.z > 0.0);
    CHECK_FALSE(s.support.empty());
  }
}
