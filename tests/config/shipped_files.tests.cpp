// Every file the repository ships must load cleanly, and every shipped gait must show the
// signature property that makes it the gait the paper describes.

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "snake/config/file_check.hpp"
#include "snake/config/gait_loader.hpp"
#include "snake/config/robot_loader.hpp"
#include "snake/config/terrain_loader.hpp"
#include "snake/gait/gait_sampler.hpp"
#include "snake/gait/preflight.hpp"

using namespace snake;
using Catch::Matchers::WithinAbs;

namespace {

const std::string kRoot = SNAKE_SOURCE_DIR;

RobotModel snake16() {
  Loaded<RobotModel> r = load_robot_file(kRoot + "/robots/snake16.toml");
  REQUIRE(r.ok());
  return *r.value;
}

GaitSpec shipped(const std::string& name) {
  Loaded<GaitSpec> g = load_gait_file(kRoot + "/gaits/" + name + ".toml");
  for (const Diagnostic& d : g.diagnostics) UNSCOPED_INFO(format_diagnostic(d));
  REQUIRE(g.ok());
  REQUIRE(g.value->name == name);
  return *g.value;
}

/// Angles of every module at `samples` instants over one cycle (or 2 s for static gaits).
std::vector<std::vector<double>> sample_cycle(const GaitSpec& gait, const RobotModel& robot,
                                              int samples = 200, double cycles = 1.0) {
  const double cycle = gait_cycle_s(gait) > 0 ? gait_cycle_s(gait) : 2.0;
  GaitSampler sampler(robot);
  // Played back as the tick plays it: the wave phases advanced step by step.
  WavePhase phase;
  phase.reset(gait);
  std::vector<std::vector<double>> out;
  for (int i = 0; i < samples; ++i) {
    if (i > 0) phase.advance(gait, cycles * cycle / samples);
    std::vector<double> row;
    for (std::size_t n = 0; n < robot.module_count(); ++n) {
      row.push_back(sampler.raw_angle(gait, n, phase, Orientation::Upright));
    }
    out.push_back(row);
  }
  return out;
}

/// The raw angle of module n at gait time t (the phases of a gait run at constant frequencies).
double raw_at(const GaitSampler& sampler, const GaitSpec& gait, std::size_t n, double t) {
  WavePhase phase;
  phase.reset(gait, t);
  return sampler.raw_angle(gait, n, phase, Orientation::Upright);
}

/// `git ls-files` of `folders` in the source tree, as "folder/name" paths; nothing when the
/// source tree is not a git checkout or git is missing.
std::optional<std::set<std::string>> git_tracked(const std::vector<std::string>& folders) {
  std::string command = "git -C '" + kRoot + "' ls-files -z --";
  for (const std::string& f : folders) command += " '" + f + "'";
  command += " 2>/dev/null";
  std::FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return std::nullopt;
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) out.append(buf, n);
  if (::pclose(pipe) != 0 || out.empty()) return std::nullopt;
  std::set<std::string> names;
  for (std::size_t at = 0; at < out.size();) {
    const std::size_t end = out.find('\0', at);
    names.insert(out.substr(at, end - at));
    at = end == std::string::npos ? out.size() : end + 1;
  }
  return names;
}

bool is_lateral(const RobotModel& robot, std::size_t n) {
  return robot.axis_of(n, Orientation::Upright) == Axis::Lateral;
}

}  // namespace

TEST_CASE("Every shipped robot, gait, keymap and terrain file passes --check", "[config]") {
  // Every entry of each shipped folder is read (no count is assumed): each must be a .toml file
  // of its folder's kind that passes --check, and the set found must be the set git tracks.
  const std::vector<std::pair<std::string, FileKind>> folders = {
      {"robots", FileKind::Robot},
      {"robots/terrains", FileKind::Terrain},
      {"gaits", FileKind::Gait},
      {"keymaps", FileKind::Keymap}};
  std::set<std::string> found;
  for (const auto& [dir, kind] : folders) {
    INFO(dir);
    REQUIRE(std::filesystem::is_directory(kRoot + "/" + dir));
    std::size_t in_folder = 0;
    for (const auto& entry : std::filesystem::directory_iterator(kRoot + "/" + dir)) {
      const std::string name = dir + "/" + entry.path().filename().string();
      // The terrains' folder is read as a folder of its own.
      if (name == "robots/terrains") continue;
      INFO(name);
      found.insert(name);
      ++in_folder;
      CHECK(entry.is_regular_file());
      CHECK(entry.path().extension() == ".toml");
      const FileCheck check = check_file(entry.path().string());
      for (const Diagnostic& d : check.diagnostics) INFO(format_diagnostic(d));
      CHECK(check.diagnostics.empty());
      // The gait folder holds the sequences too.
      CHECK((check.kind == kind || (kind == FileKind::Gait && check.kind == FileKind::Sequence)));
    }
    CHECK(in_folder > 0);
  }
  const std::optional<std::set<std::string>> tracked = git_tracked({"robots", "gaits", "keymaps"});
  if (!tracked) {
    WARN("not a git checkout (or no git): the folders are checked without git's list");
    return;
  }
  CHECK(found == *tracked);
}

TEST_CASE("The gait library holds the paper's eleven gaits", "[config]") {
  Loaded<GaitLibrary> lib = load_gait_dir(kRoot + "/gaits");
  REQUIRE(lib.ok());
  std::vector<std::string> gaits;  // names() lists the sequences too
  for (const GaitSpec& g : lib.value->gaits) gaits.push_back(g.name);
  const std::vector<std::string> expected = {"corner_bend",
                                             "double_linear_progression",
                                             "helix_rolling",
                                             "lateral_undulation",
                                             "linear_progression",
                                             "linear_progression_arc",
                                             "linear_progression_s",
                                             "rolling",
                                             "rotate_in_place",
                                             "sidewinding",
                                             "slithering"};
  CHECK(gaits == expected);
}

TEST_CASE("snake16 is the paper's robot", "[config]") {
  const RobotModel robot = snake16();
  CHECK(robot.module_count() == 16);
  CHECK(robot.modules.front().servo_id == 1);
  CHECK(robot.modules.back().servo_id == 16);
  CHECK(robot.axis_of(0, Orientation::Upright) == Axis::Vertical);
  CHECK(robot.modules[5].min_deg == -90.0);
  CHECK(robot.modules[5].max_deg == 90.0);
  CHECK_THAT(robot.module_length_m, WithinAbs(0.057, 1e-12));
  CHECK(robot.module_mass_kg == 0.16);
  CHECK(robot.servo_model == "xm430-w350");
  CHECK(robot.baud == 1000000);
  CHECK(robot.protocol_version == 2.0);
  CHECK(robot.stop_policy == StopPolicy::Hold);
  CHECK_THAT(robot.module_radius_m, WithinAbs(0.0255, 1e-12));  // 51 mm across
  CHECK(robot.friction_along == 0.5);
  CHECK(robot.friction_across == 0.5);
}

TEST_CASE("snake32 is snake16's modules, twice as many, on two buses", "[config][bus]") {
  const Loaded<RobotModel> loaded = load_robot_file(kRoot + "/robots/snake32.toml");
  for (const Diagnostic& d : loaded.diagnostics) INFO(format_diagnostic(d));
  REQUIRE(loaded.ok());
  const RobotModel& robot = *loaded.value;
  const RobotModel short_one = snake16();
  REQUIRE(robot.module_count() == 32);
  CHECK(robot.module_length_m == short_one.module_length_m);
  CHECK(robot.module_radius_m == short_one.module_radius_m);
  CHECK(robot.module_footprint_m == short_one.module_footprint_m);
  CHECK(robot.module_mass_kg == short_one.module_mass_kg);
  CHECK(robot.servo_model == short_one.servo_model);
  CHECK(robot.even_module_axis == short_one.even_module_axis);
  // Servo ids 1..32, head first: unique over the whole robot, not only per bus.
  for (std::size_t m = 0; m < 32; ++m) CHECK(robot.modules[m].servo_id == static_cast<int>(m) + 1);
  REQUIRE(robot.buses.size() == 2);
  const std::vector<std::string> ports = {"/dev/ttyUSB0", "/dev/ttyUSB1"};
  for (std::size_t b = 0; b < 2; ++b) {
    INFO("bus " << b);
    const BusSpec& bus = robot.buses[b];
    CHECK(bus.port == ports[b]);
    CHECK(bus.baud == 4000000);
    CHECK(bus.protocol_version == 2.0);
    REQUIRE(bus.modules.size() == 16);
    for (std::size_t i = 0; i < 16; ++i) CHECK(bus.modules[i] == 16 * b + i);
    // Each bus's own driver sees 16 modules at 4 Mbps.
    const RobotModel half = robot.part_for_bus(bus);
    CHECK(half.module_count() == 16);
    CHECK(half.modules.front().servo_id == static_cast<int>(16 * b) + 1);
    CHECK(half.baud == 4000000);
  }
  CHECK(robot.baud == 4000000);
}

TEST_CASE("The shipped terrains: the reference floor, a slippery one, an anisotropic one",
          "[config][terrain]") {
  auto terrain = [](const std::string& name) {
    const Loaded<Terrain> t = load_terrain_file(kRoot + "/robots/terrains/" + name + ".toml");
    for (const Diagnostic& d : t.diagnostics) UNSCOPED_INFO(format_diagnostic(d));
    REQUIRE(t.ok());
    CHECK(t.value->name == name);
    return *t.value;
  };
  const RobotModel robot = snake16();
  const Terrain floor = terrain("floor");
  // The floor is the profile's own ground: loading it changes nothing.
  CHECK(floor.friction_along == robot.friction_along);
  CHECK(floor.friction_across == robot.friction_across);
  const Terrain tile = terrain("smooth_tile");
  CHECK(tile.friction_along == tile.friction_across);
  CHECK(tile.friction_along < floor.friction_along);
  // Slithering's case (locomotion.md): slides along, grips across.
  const Terrain scales = terrain("skin_with_scales");
  CHECK(scales.friction_along == 0.3);
  CHECK(scales.friction_across == 0.9);
}

TEST_CASE("Every shipped gait passes pre-flight on snake16", "[config]") {
  const RobotModel robot = snake16();
  Loaded<GaitLibrary> lib = load_gait_dir(kRoot + "/gaits");
  REQUIRE(lib.ok());
  for (const GaitSpec& g : lib.value->gaits) {
    INFO(g.name);
    const PreflightReport r = preflight(g, robot);
    CHECK(r.speed_ok());
    CHECK(r.clamped.empty());
    CHECK(r.peak_speed_deg_s > 0.0);
  }
}

TEST_CASE("Linear progression keeps every lateral module constant", "[config]") {
  const RobotModel robot = snake16();
  for (const std::string name : {"linear_progression", "linear_progression_arc"}) {
    INFO(name);
    const auto frames = sample_cycle(shipped(name), robot);
    double vertical_range = 0.0;
    for (std::size_t n = 0; n < 16; ++n) {
      for (const auto& f : frames) {
        if (is_lateral(robot, n)) {
          CHECK_THAT(f[n], WithinAbs(frames[0][n], 1e-12));
        } else {
          vertical_range = std::max(vertical_range, std::abs(f[n] - frames[0][n]));
        }
      }
    }
    CHECK(vertical_range > 30.0);
  }
}

TEST_CASE("The arc bends every lateral module the same way", "[config]") {
  const RobotModel robot = snake16();
  const auto frames = sample_cycle(shipped("linear_progression_arc"), robot, 10);
  for (std::size_t n = 1; n < 16; n += 2) CHECK_THAT(frames[3][n], WithinAbs(10.0, 1e-12));
}

TEST_CASE("The S footprint bends the two halves in opposite directions", "[config]") {
  const RobotModel robot = snake16();
  const auto frames = sample_cycle(shipped("linear_progression_s"), robot, 10);
  for (std::size_t n = 1; n < 8; n += 2) CHECK_THAT(frames[3][n], WithinAbs(10.0, 1e-12));
  for (std::size_t n = 9; n < 16; n += 2) CHECK_THAT(frames[3][n], WithinAbs(-10.0, 1e-12));
}

TEST_CASE("Rolling gives all modules of an axis the same angle at every instant", "[config]") {
  const RobotModel robot = snake16();
  for (const auto& f : sample_cycle(shipped("rolling"), robot)) {
    for (std::size_t n = 2; n < 16; ++n) CHECK_THAT(f[n], WithinAbs(f[n % 2], 1e-9));
  }
}

TEST_CASE("Rolling's two axes are a quarter period apart", "[config]") {
  const RobotModel robot = snake16();
  const auto frames = sample_cycle(shipped("rolling"), robot, 200);
  // When the vertical arc peaks, the lateral arc crosses zero (delta = 90 deg).
  std::size_t peak = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i][0] > frames[peak][0]) peak = i;
  }
  CHECK_THAT(frames[peak][1], WithinAbs(0.0, 0.5));
}

TEST_CASE("Double linear progression gives both axes the same wave", "[config]") {
  const RobotModel robot = snake16();
  const GaitSpec g = shipped("double_linear_progression");
  GaitSpec swapped = g;
  std::swap(swapped.axes[0], swapped.axes[1]);
  const auto frames = sample_cycle(g, robot);
  const auto swapped_frames = sample_cycle(swapped, robot);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    for (std::size_t n = 0; n < 16; ++n)
      CHECK_THAT(frames[i][n], WithinAbs(swapped_frames[i][n], 1e-9));
  }
}

TEST_CASE("Sidewinding's lateral wave lags the vertical one by delta", "[config]") {
  const RobotModel robot = snake16();
  const GaitSpec g = shipped("sidewinding");
  const double delta = g.axis(Axis::Lateral).base.phase_deg;
  CHECK(delta == 45.0);
  // The lateral module n at time t equals what a vertical wave would give at the phase delta
  // later: shift time by delta / temporal frequency.
  const double shift_s = delta / g.axis(Axis::Vertical).base.temporal_freq_deg_s;
  const GaitSampler sampler(robot);
  GaitSpec vertical_only = g;
  vertical_only.axes[1] = vertical_only.axes[0];
  for (double t = 0.0; t < 2.0; t += 0.05) {
    for (std::size_t n = 1; n < 16; n += 2) {
      CHECK_THAT(raw_at(sampler, g, n, t),
                 WithinAbs(raw_at(sampler, vertical_only, n, t + shift_s), 1e-9));
    }
  }
}

TEST_CASE("Rotate in place strafes its two halves in opposite directions", "[config]") {
  const GaitSpec g = shipped("rotate_in_place");
  REQUIRE(g.segments.size() == 1);
  const RobotModel robot = snake16();
  const GaitSampler sampler(robot);
  // Rear lateral modules use -delta: the same as sidewinding with the opposite phase.
  GaitSpec reversed = shipped("sidewinding");
  reversed.axis(Axis::Lateral).base.phase_deg = -45.0;
  const GaitSpec forward = shipped("sidewinding");
  for (double t = 0.0; t < 2.0; t += 0.1) {
    CHECK_THAT(raw_at(sampler, g, 3, t), WithinAbs(raw_at(sampler, forward, 3, t), 1e-9));
    CHECK_THAT(raw_at(sampler, g, 13, t), WithinAbs(raw_at(sampler, reversed, 13, t), 1e-9));
  }
}

TEST_CASE("Slithering's lateral period is twice the vertical one", "[config]") {
  const GaitSpec g = shipped("slithering");
  const double vertical_period = 360.0 / std::abs(g.axis(Axis::Vertical).base.temporal_freq_deg_s);
  const double lateral_period = 360.0 / std::abs(g.axis(Axis::Lateral).base.temporal_freq_deg_s);
  CHECK(lateral_period == Approx(2.0 * vertical_period));
  CHECK(gait_cycle_s(g) == Approx(lateral_period));
  // The lateral amplitude dominates and grows toward the tail.
  const RobotModel robot = snake16();
  const auto frames = sample_cycle(g, robot, 400);
  auto peak = [&](std::size_t n) {
    double p = 0;
    for (const auto& f : frames) p = std::max(p, std::abs(f[n]));
    return p;
  };
  CHECK(peak(15) > peak(1));
  CHECK(peak(15) > peak(14));
}

TEST_CASE("Lateral undulation moves the lateral modules only", "[config]") {
  const RobotModel robot = snake16();
  for (const auto& f : sample_cycle(shipped("lateral_undulation"), robot)) {
    for (std::size_t n = 0; n < 16; n += 2) CHECK(f[n] == 0.0);
  }
}

TEST_CASE("Helix rolling is rolling with a spatial frequency", "[config]") {
  const GaitSpec g = shipped("helix_rolling");
  CHECK(g.axis(Axis::Vertical).base.spatial_freq_deg != 0.0);
  CHECK(std::abs(g.axis(Axis::Lateral).base.phase_deg) == 90.0);
}

TEST_CASE("The corner bend travels from head to tail as the gait runs", "[config]") {
  const GaitSpec g = shipped("corner_bend");
  REQUIRE(g.corner_bend);
  const RobotModel robot = snake16();
  const GaitSampler sampler(robot);
  auto bend_position = [&](double t) {
    // The lateral module with the largest deviation carries the bend.
    std::size_t best = 1;
    for (std::size_t n = 1; n < 16; n += 2) {
      if (std::abs(raw_at(sampler, g, n, t)) > std::abs(raw_at(sampler, g, best, t))) {
        best = n;
      }
    }
    return best;
  };
  CHECK(bend_position(0.0) == 1);
  CHECK(bend_position(3.2) > bend_position(0.0));
  CHECK(bend_position(6.4) > bend_position(3.2));
}
