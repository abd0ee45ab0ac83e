// Saving a tuned gait: values edited in place, everything else kept byte for byte, the result
// loads with the same doubles, and the saved file replays the tuned run's angles.

#include <sys/stat.h>
#include <unistd.h>
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "../control/loop_rig.hpp"
#include "../temp_dir.hpp"
#include "snake/config/file_check.hpp"
#include "snake/config/gait_loader.hpp"
#include "snake/config/gait_writer.hpp"
#include "snake/config/robot_loader.hpp"
#include "snake/gait/gait_params.hpp"

using namespace snake;
namespace fs = std::filesystem;

namespace {

const std::string kRoot = SNAKE_SOURCE_DIR;

// Comments, blank lines, odd spacing, an integer, underscores, a sign and an exponent, a
// component and a segment with its own values.
const std::string kWavy =
    "# A gait for the writer's tests.\n"
    "\n"
    "schema = 1\n"
    "name = \"wavy\"   # the name\n"
    "description = \"Test gait.\"\n"
    "transition_s = 1.5\n"
    "\n"
    "[vertical]\n"
    "offset_deg = 0.0\n"
    "amplitude_deg   =   30   # an integer, spaced out\n"
    "spatial_freq_deg = +45.0\n"
    "temporal_freq_deg_s = 1.8e2\n"
    "phase_deg = 0.0\n"
    "\n"
    "# Lateral comes second.\n"
    "[lateral]\n"
    "  offset_deg = 0.0\n"
    "  amplitude_deg = 1_0.2_5\n"
    "  spatial_freq_deg = 45.0\n"
    "  temporal_freq_deg_s = -180.0\n"
    "  phase_deg = 45.0 # delta\n"
    "\n"
    "[[lateral.component]]\n"
    "amplitude_deg = 5.0\n"
    "spatial_freq_deg = 90.0\n"
    "temporal_freq_deg_s = 360.0\n"
    "phase_deg = 0.0\n"
    "\n"
    "[[segment]]\n"
    "name = \"rear\"\n"
    "from_fraction = 0.5\n"
    "to_fraction = 1.0\n"
    "[segment.vertical]\n"
    "amplitude_deg = 20.0\n"
    "\n"
    "# Tuning ranges.\n"
    "[tuning.lateral]\n"
    "amplitude_deg = { min = 0.0, max = 60.0, step = 1.0 }\n";

/// `text` with its one occurrence of `from` replaced by `to`.
std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  REQUIRE(text.find(from, at + 1) == std::string::npos);
  return text.replace(at, from.size(), to);
}

GaitSpec load_text(const std::string& text, const std::string& name = "test.toml") {
  Loaded<GaitSpec> g = load_gait_text(text, name);
  for (const Diagnostic& d : g.diagnostics) UNSCOPED_INFO(format_diagnostic(d));
  REQUIRE(g.ok());
  return *g.value;
}

double param(GaitSpec gait, const std::string& path) {
  const auto p = find_gait_param(gait, path);
  REQUIRE(p);
  return *p->value;
}

bool same_double(double a, double b) {
  return a == b && std::signbit(a) == std::signbit(b);
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  REQUIRE(out.good());
}

GaitRewrite rewrite(const std::string& text, const std::vector<std::string>& paths,
                    const std::vector<double>& values, const std::string& note = "") {
  return rewrite_gait_text(text, "wavy.toml", paths, values, "wavy_tuned", note);
}

/// Files of `dir` whose names are not in `keep`: what a save left behind.
/// Whether the text is a sequence file (a top-level `kind` key), which the gait writer does not
/// rewrite.
bool is_sequence_text(const std::string& text) {
  return text.starts_with("kind") || text.find("\nkind") != std::string::npos;
}

std::vector<std::string> other_files(const fs::path& dir, const std::vector<std::string>& keep) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (std::find(keep.begin(), keep.end(), name) == keep.end()) out.push_back(name);
  }
  return out;
}

}  // namespace

TEST_CASE("a rewrite changes only the values' characters and the name", "[gait_writer]") {
  const GaitRewrite r = rewrite(
      kWavy,
      {"vertical.amplitude_deg", "vertical.temporal_freq_deg_s", "lateral.amplitude_deg",
       "vertical.spatial_freq_deg", "lateral.component1.phase_deg", "rear.vertical.amplitude_deg"},
      {35.0, 200.0, 12.5, -45.0, 10.0, 22.25});
  INFO(r.error);
  REQUIRE(r.ok());
  std::string expected = kWavy;
  expected = replace_once(expected, "name = \"wavy\"   # the name\n",
                          "name = \"wavy_tuned\"   # the name\n");
  // The integer stays an integer; the spacing and the comment after it stay.
  expected = replace_once(expected, "=   30   #", "=   35   #");
  expected = replace_once(expected, "+45.0", "-45.0");
  expected = replace_once(expected, "1.8e2", "200.0");
  expected = replace_once(expected, "1_0.2_5", "12.5");
  expected = replace_once(expected, "360.0\nphase_deg = 0.0", "360.0\nphase_deg = 10.0");
  expected = replace_once(expected, "[segment.vertical]\namplitude_deg = 20.0",
                          "[segment.vertical]\namplitude_deg = 22.25");
  CHECK(r.text == expected);
  REQUIRE(r.changes.size() == 6);
  // In the console's parameter order, each with the file's old value.
  CHECK(r.changes[0] == "vertical.amplitude_deg 30 -> 35");
  CHECK(r.changes[1] == "vertical.spatial_freq_deg 45 -> -45");
  CHECK(r.changes[2] == "vertical.temporal_freq_deg_s 180 -> 200");
  CHECK(r.changes[3] == "lateral.amplitude_deg 10.25 -> 12.5");
  CHECK(r.changes[4] == "lateral.component1.phase_deg 0 -> 10");
  CHECK(r.changes[5] == "rear.vertical.amplitude_deg 20 -> 22.25");

  const GaitSpec g = load_text(r.text);
  CHECK(g.name == "wavy_tuned");
  CHECK(param(g, "vertical.amplitude_deg") == 35.0);
  CHECK(param(g, "rear.vertical.amplitude_deg") == 22.25);
  CHECK(param(g, "lateral.phase_deg") == 45.0);
}

TEST_CASE("a value equal to the file's is left as written", "[gait_writer]") {
  const GaitRewrite r =
      rewrite(kWavy, {"lateral.amplitude_deg", "vertical.temporal_freq_deg_s"}, {10.25, 180.0});
  REQUIRE(r.ok());
  CHECK(r.changes.empty());
  CHECK(r.text == replace_once(kWavy, "\"wavy\"", "\"wavy_tuned\""));
}

TEST_CASE("the tuning note goes after the name line, once", "[gait_writer]") {
  const GaitRewrite r =
      rewrite(kWavy, {"lateral.amplitude_deg"}, {11.0}, "tuned from wavy.toml on 2026-12-12");
  REQUIRE(r.ok());
  std::string expected = replace_once(kWavy, "name = \"wavy\"   # the name\n",
                                      "name = \"wavy_tuned\"   # the name\n"
                                      "# tuned from wavy.toml on 2026-12-12\n");
  expected = replace_once(expected, "1_0.2_5", "11.0");
  CHECK(r.text == expected);
  // Tuning the tuned file again replaces its note instead of stacking a second one.
  const GaitRewrite again = rewrite_gait_text(r.text, "wavy-tuned.toml", {}, {}, "wavy_tuned",
                                              "tuned from wavy-tuned.toml on 2026-12-13");
  REQUIRE(again.ok());
  CHECK(again.text ==
        replace_once(expected, "wavy.toml on 2026-12-12", "wavy-tuned.toml on 2026-12-13"));
}

TEST_CASE("a scale the file leaves at its default gets a line at the end of its table",
          "[gait_writer]") {
  const GaitRewrite r =
      rewrite(kWavy, {"lateral.amplitude_scale_head", "vertical.offset_scale_tail"}, {0.4, -0.5});
  INFO(r.error);
  REQUIRE(r.ok());
  std::string expected = replace_once(kWavy, "\"wavy\"", "\"wavy_tuned\"");
  expected = replace_once(expected, "phase_deg = 0.0\n\n# Lateral",
                          "phase_deg = 0.0\noffset_scale_tail = -0.5\n\n# Lateral");
  // Indented like the line before it, after that line's comment.
  expected = replace_once(expected, "  phase_deg = 45.0 # delta\n",
                          "  phase_deg = 45.0 # delta\n  amplitude_scale_head = 0.4\n");
  CHECK(r.text == expected);
  REQUIRE(r.changes.size() == 2);
  CHECK(r.changes[1] == "lateral.amplitude_scale_head 1 -> 0.4");
  const GaitSpec g = load_text(r.text);
  CHECK(param(g, "lateral.amplitude_scale_head") == 0.4);
  CHECK(param(g, "vertical.offset_scale_tail") == -0.5);
}

TEST_CASE("inline tables, CRLF line ends and a byte order mark are kept", "[gait_writer]") {
  const std::string text =
      "\xEF\xBB\xBFschema = 1\r\n"
      "name = 'bom'\r\n"
      "description = \"\xC3\xA9t\xC3\xA9\"\r\n"
      "vertical = { offset_deg = 0.0, amplitude_deg = 10.0, spatial_freq_deg = 45.0, "
      "temporal_freq_deg_s = 180.0, phase_deg = 0.0 }\r\n"
      "lateral = { offset_deg = 0.0, amplitude_deg = 10.0, spatial_freq_deg = 45.0, "
      "temporal_freq_deg_s = 180.0, phase_deg = 0.0 }\r\n";
  const GaitRewrite r = rewrite_gait_text(
      text, "bom.toml",
      std::vector<std::string>{"vertical.phase_deg", "lateral.amplitude_scale_tail"},
      std::vector<double>{5.0, 0.5}, "bom_tuned", "tuned from bom.toml on D");
  INFO(r.error);
  REQUIRE(r.ok());
  std::string expected = replace_once(text, "name = 'bom'\r\n",
                                      "name = \"bom_tuned\"\r\n# tuned from bom.toml on D\r\n");
  expected = replace_once(expected, "180.0, phase_deg = 0.0 }\r\nlateral",
                          "180.0, phase_deg = 5.0 }\r\nlateral");
  expected = replace_once(expected, "phase_deg = 0.0 }\r\n",
                          "phase_deg = 0.0, amplitude_scale_tail = 0.5 }\r\n");
  CHECK(r.text == expected);
  CHECK(load_text(r.text).name == "bom_tuned");
}

TEST_CASE("every value is written so that it loads as the same double", "[gait_writer]") {
  // Awkward doubles: thirds, values near the ends of the range, the smallest and a negative
  // zero, and a thousand random ones.
  std::vector<double> values = {1.0 / 3.0,       -2.0 / 3.0, 0.1,  0.1 + 0.2, 89.999999999999986,
                                -89.99999999999, 1e-300,     -0.0, 5e-324,    12345e-5};
  std::mt19937_64 random(42);
  std::uniform_real_distribution<double> offset(-90.0, 90.0);
  for (int i = 0; i < 1000; ++i) values.push_back(offset(random));
  for (double v : values) {
    INFO(v << " written as " << toml_number_text(v));
    const GaitRewrite r = rewrite(kWavy, {"vertical.offset_deg"}, {v});
    INFO(r.error);
    REQUIRE(r.ok());
    const double back = param(load_text(r.text), "vertical.offset_deg");
    REQUIRE(same_double(back, v));
  }
  CHECK(toml_number_text(35.0) == "35.0");
  CHECK(toml_number_text(35.0, true) == "35");
  CHECK(toml_number_text(35.5, true) == "35.5");
  CHECK(toml_number_text(-0.0, true) == "-0.0");
  CHECK(toml_number_text(0.1) == "0.1");
}

TEST_CASE("a rewrite refuses what cannot be saved, saying why", "[gait_writer]") {
  SECTION("a non-finite value") {
    for (double bad : {std::nan(""), HUGE_VAL, -HUGE_VAL}) {
      const GaitRewrite r = rewrite(kWavy, {"lateral.amplitude_deg"}, {bad});
      CHECK_FALSE(r.ok());
      CHECK_THAT(r.error, Catch::Contains("lateral.amplitude_deg"));
      CHECK(r.text.empty());
    }
  }
  SECTION("a value outside its range") {
    const GaitRewrite r = rewrite(kWavy, {"lateral.amplitude_deg"}, {61.0});
    CHECK_FALSE(r.ok());
    CHECK_THAT(r.error, Catch::Contains("outside its range"));
  }
  SECTION("a parameter the file does not have") {
    const GaitRewrite r = rewrite(kWavy, {"lateral.component2.phase_deg"}, {1.0});
    CHECK_FALSE(r.ok());
    CHECK_THAT(r.error, Catch::Contains("not a parameter of wavy.toml"));
  }
  SECTION("paths and values of different lengths") {
    const GaitRewrite r = rewrite(kWavy, {"lateral.amplitude_deg"}, {1.0, 2.0});
    CHECK_FALSE(r.ok());
  }
  SECTION("a name that is not an identifier") {
    const GaitRewrite r = rewrite_gait_text(kWavy, "wavy.toml", {}, {}, "wavy-tuned", "");
    CHECK_FALSE(r.ok());
    CHECK_THAT(r.error, Catch::Contains("would not load"));
  }
  SECTION("a file that does not load") {
    const GaitRewrite r = rewrite(replace_once(kWavy, "schema = 1", "schema = 2"), {}, {});
    CHECK_FALSE(r.ok());
    CHECK_THAT(r.error, Catch::Contains("wavy.toml does not load"));
  }
}

TEST_CASE("every parameter of every shipped gait can be changed and reloads", "[gait_writer]") {
  std::mt19937_64 random(7);
  int files = 0;
  for (const auto& entry : fs::directory_iterator(kRoot + "/gaits")) {
    if (entry.path().extension() != ".toml") continue;
    const std::string path = entry.path().string();
    INFO(path);
    const std::string text = read_file(entry.path());
    if (is_sequence_text(text)) continue;
    ++files;
    GaitSpec original = load_text(text, path);
    std::vector<std::string> paths;
    std::vector<double> values;
    for (const ParamRef& p : gait_params(original)) {
      std::uniform_real_distribution<double> in_range(p.range.min, p.range.max);
      double v = in_range(random);
      while (v == *p.value) v = in_range(random);
      paths.push_back(p.path);
      values.push_back(v);
    }
    const GaitRewrite r =
        rewrite_gait_text(text, path, paths, values, original.name + "_tuned", "tuned from a test");
    INFO(r.error);
    REQUIRE(r.ok());
    CHECK(r.changes.size() == paths.size());
    GaitSpec tuned = load_text(r.text, path);
    CHECK(tuned.name == original.name + "_tuned");
    CHECK(tuned.description == original.description);
    const std::vector<ParamRef> back = gait_params(tuned);
    REQUIRE(back.size() == paths.size());
    for (std::size_t i = 0; i < back.size(); ++i) {
      INFO(back[i].path);
      CHECK(back[i].path == paths[i]);
      CHECK(same_double(*back[i].value, values[i]));
    }
    // Every comment line and every table header is still there, in the same order.
    std::vector<std::string> kept;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
      if (line.starts_with("#") || line.starts_with("[")) kept.push_back(line);
    }
    std::size_t found = 0;
    std::istringstream out(r.text);
    for (std::string line; std::getline(out, line) && found < kept.size();) {
      if (line == kept[found]) ++found;
    }
    CHECK(found == kept.size());
  }
  CHECK(files >= 10);
}

namespace {

/// A copy of the shipped gaits folder to save into (its gaits: the counts below are of gaits).
struct TempGaitFolder {
  test::TempDir dir{"snake-gait-save"};
  TempGaitFolder() {
    for (const auto& e : fs::directory_iterator(kRoot + "/gaits")) {
      if (is_sequence_text(read_file(e.path()))) continue;
      fs::copy_file(e.path(), dir.path / e.path().filename());
    }
  }
  GaitSpec gait(const std::string& name) const {
    Loaded<GaitSpec> g = load_gait_file(dir.file(name + ".toml"));
    REQUIRE(g.ok());
    return *g.value;
  }
};

}  // namespace

TEST_CASE("save_tuned_gait writes NAME-tuned.toml beside the original", "[gait_writer]") {
  TempGaitFolder folder;
  const GaitSpec side = folder.gait("sidewinding");
  const std::string original_text = read_file(folder.dir.file("sidewinding.toml"));
  const std::vector<std::string> paths = {"lateral.amplitude_deg", "lateral.phase_deg"};
  const SaveGaitOutcome saved =
      save_tuned_gait(side, paths, std::vector<double>{35.0, 50.0}, false);
  INFO(saved.message);
  REQUIRE(saved.status == SaveGaitOutcome::Status::Saved);
  CHECK(saved.path == folder.dir.file("sidewinding-tuned.toml"));
  CHECK_THAT(saved.message, Catch::Contains("sidewinding_tuned"));
  CHECK(saved.changes ==
        std::vector<std::string>{"lateral.amplitude_deg 29 -> 35", "lateral.phase_deg 45 -> 50"});
  // The original is untouched; the folder still loads, with both gaits, and nothing else.
  CHECK(read_file(folder.dir.file("sidewinding.toml")) == original_text);
  const Loaded<GaitLibrary> lib = load_gait_dir(folder.dir.path.string());
  for (const Diagnostic& d : lib.diagnostics) UNSCOPED_INFO(format_diagnostic(d));
  REQUIRE(lib.ok());
  REQUIRE(lib.value->find("sidewinding") != nullptr);
  const GaitSpec* tuned = lib.value->find("sidewinding_tuned");
  REQUIRE(tuned != nullptr);
  CHECK(param(*tuned, "lateral.amplitude_deg") == 35.0);
  CHECK(param(*tuned, "lateral.phase_deg") == 50.0);
  const std::string text = read_file(saved.path);
  CHECK_THAT(text, Catch::Contains("\n# tuned from sidewinding.toml on 20"));
  CHECK(other_files(folder.dir.path, {}).size() == 12);  // 11 shipped + 1, no temporary file
  // What --check runs on it.
  const FileCheck check = check_file(saved.path, RunTarget{&*lib.value, nullptr, {}});
  CHECK(check.kind == FileKind::Gait);
  CHECK(check.diagnostics.empty());
  // The gait file keeps the original's permissions, not the temporary file's 0600.
  struct stat a {
  }, b{};
  REQUIRE(::stat(side.source_path.c_str(), &a) == 0);
  REQUIRE(::stat(saved.path.c_str(), &b) == 0);
  CHECK((a.st_mode & 0777) == (b.st_mode & 0777));
}

TEST_CASE("an existing tuned file is replaced only with overwrite", "[gait_writer]") {
  TempGaitFolder folder;
  const GaitSpec side = folder.gait("sidewinding");
  const std::vector<std::string> paths = {"lateral.amplitude_deg"};
  REQUIRE(save_tuned_gait(side, paths, std::vector<double>{35.0}, false).status ==
          SaveGaitOutcome::Status::Saved);
  const std::string first = read_file(folder.dir.file("sidewinding-tuned.toml"));

  const SaveGaitOutcome again = save_tuned_gait(side, paths, std::vector<double>{40.0}, false);
  CHECK(again.status == SaveGaitOutcome::Status::Exists);
  CHECK(again.path == folder.dir.file("sidewinding-tuned.toml"));
  CHECK_THAT(again.message, Catch::Contains("exists"));
  CHECK(read_file(again.path) == first);

  const SaveGaitOutcome replaced = save_tuned_gait(side, paths, std::vector<double>{40.0}, true);
  INFO(replaced.message);
  REQUIRE(replaced.status == SaveGaitOutcome::Status::Saved);
  CHECK(param(folder.gait("sidewinding-tuned"), "lateral.amplitude_deg") == 40.0);
  CHECK(other_files(folder.dir.path, {}).size() == 12);

  // Tuning the tuned gait saves over its own file (with the second press), keeping its name.
  const GaitSpec tuned = folder.gait("sidewinding-tuned");
  CHECK(save_tuned_gait(tuned, paths, std::vector<double>{41.0}, false).status ==
        SaveGaitOutcome::Status::Exists);
  const SaveGaitOutcome retuned = save_tuned_gait(tuned, paths, std::vector<double>{41.0}, true);
  INFO(retuned.message);
  REQUIRE(retuned.status == SaveGaitOutcome::Status::Saved);
  const GaitSpec back = folder.gait("sidewinding-tuned");
  CHECK(back.name == "sidewinding_tuned");
  CHECK(param(back, "lateral.amplitude_deg") == 41.0);
  CHECK(load_gait_dir(folder.dir.path.string()).ok());
}

TEST_CASE("a save that would break the folder or cannot be written fails clearly",
          "[gait_writer]") {
  TempGaitFolder folder;
  const GaitSpec side = folder.gait("sidewinding");
  const std::vector<std::string> paths = {"lateral.amplitude_deg"};
  SECTION("another file already holds a gait of the new name") {
    write_file(
        folder.dir.file("mine.toml"),
        replace_once(read_file(side.source_path), "\"sidewinding\"", "\"sidewinding_tuned\""));
    const SaveGaitOutcome out = save_tuned_gait(side, paths, std::vector<double>{35.0}, false);
    CHECK(out.status == SaveGaitOutcome::Status::Failed);
    CHECK_THAT(out.message, Catch::Contains("already used by") && Catch::Contains("mine.toml"));
    CHECK_FALSE(fs::exists(folder.dir.file("sidewinding-tuned.toml")));
  }
  SECTION("a value out of range") {
    const SaveGaitOutcome out = save_tuned_gait(side, paths, std::vector<double>{75.0}, false);
    CHECK(out.status == SaveGaitOutcome::Status::Failed);
    CHECK_THAT(out.message, Catch::Contains("lateral.amplitude_deg"));
    CHECK(other_files(folder.dir.path, {}).size() == 11);
  }
  SECTION("a read-only folder") {
    if (::geteuid() == 0) {
      WARN("running as root: permission bits do not apply, skipped");
      return;
    }
    REQUIRE(::chmod(folder.dir.path.c_str(), 0555) == 0);
    const SaveGaitOutcome out = save_tuned_gait(side, paths, std::vector<double>{35.0}, false);
    ::chmod(folder.dir.path.c_str(), 0755);
    CHECK(out.status == SaveGaitOutcome::Status::Failed);
    CHECK_THAT(out.message, Catch::Contains("cannot write in " + folder.dir.path.string()) &&
                                Catch::Contains(std::strerror(EACCES)));
    CHECK(other_files(folder.dir.path, {}).size() == 11);
  }
}

TEST_CASE("the saved gait reproduces the tuned run's angles", "[gait_writer]") {
  TempGaitFolder folder;
  Loaded<RobotModel> robot = load_robot_file(kRoot + "/robots/snake16.toml");
  REQUIRE(robot.ok());
  for (const char* name : {"sidewinding", "slithering", "corner_bend", "rotate_in_place"}) {
    INFO(name);
    // The tuned run: the file's gait with new values, as --set and live tuning leave it.
    GaitSpec tuned = folder.gait(name);
    std::vector<std::string> paths;
    std::vector<double> values;
    std::mt19937_64 random(3);
    for (const ParamRef& p : gait_params(tuned)) {
      if (p.path.find("amplitude") == std::string::npos &&
          p.path.find("phase") == std::string::npos &&
          p.path.find("corner_bend") == std::string::npos) {
        continue;
      }
      const double v = p.range.min + (p.range.max - p.range.min) *
                                         std::uniform_real_distribution<double>(0.3, 0.7)(random);
      *p.value = v;
      paths.push_back(p.path);
      values.push_back(v);
    }
    REQUIRE(paths.size() >= 3);
    const SaveGaitOutcome saved = save_tuned_gait(folder.gait(name), paths, values, false);
    INFO(saved.message);
    REQUIRE(saved.status == SaveGaitOutcome::Status::Saved);
    const FileCheck check = check_file(saved.path);
    CHECK(check.kind == FileKind::Gait);
    CHECK(check.diagnostics.empty());
    Loaded<GaitSpec> replay = load_gait_file(saved.path);
    REQUIRE(replay.ok());

    test::LoopRig a(*robot.value, {tuned});
    test::LoopRig b(*robot.value, {*replay.value});
    a.send(test::command(ActionId::GaitSelect, tuned.name));
    b.send(test::command(ActionId::GaitSelect, replay.value->name));
    a.arm_and_start();
    b.arm_and_start();
    int moving = 0;
    for (int tick = 0; tick < 600; ++tick) {
      a.tick();
      b.tick();
      const std::vector<double> ga = a.goals();
      const std::vector<double> gb = b.goals();
      REQUIRE(ga.size() == gb.size());
      for (std::size_t m = 0; m < ga.size(); ++m) {
        INFO("tick " << tick << " module " << m);
        REQUIRE(std::fabs(ga[m] - gb[m]) < 0.5e-4);
      }
      if (std::fabs(ga[0] - gb[0]) < 0.5e-4 && std::fabs(ga[0]) > 1.0) ++moving;
    }
    CHECK(a.loop.state() == MotionState::Running);
    CHECK(moving > 0);  // the comparison saw the gait move, not two resting bodies
  }
}

TEST_CASE("save_tuned_gait into another folder: the user's, never the shipped one",
          "[gait_writer]") {
  TempGaitFolder shipped;
  const test::TempDir user("snake-user-gaits");
  const GaitSpec side = shipped.gait("sidewinding");
  const std::vector<std::string> paths = {"lateral.amplitude_deg"};
  const SaveGaitOutcome saved =
      save_tuned_gait(side, paths, std::vector<double>{33.0}, false, user.path.string());
  INFO(saved.message);
  REQUIRE(saved.status == SaveGaitOutcome::Status::Saved);
  CHECK(saved.path == user.file("sidewinding-tuned.toml"));
  CHECK_FALSE(fs::exists(shipped.dir.file("sidewinding-tuned.toml")));
  const Loaded<GaitSpec> back = load_gait_file(saved.path);
  REQUIRE(back.ok());
  CHECK(back.value->name == "sidewinding_tuned");
  CHECK(param(*back.value, "lateral.amplitude_deg") == 33.0);
}
