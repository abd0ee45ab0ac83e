// A gait folder holds gaits and sequences: told apart by `kind`, names unique across both, every
// gait phase resolved against the folder's gaits; --check knows sequences.

#include <catch2/catch.hpp>

#include <fstream>
#include <string>

#include "../temp_dir.hpp"
#include "diagnostic_text.hpp"
#include "sequence_text.hpp"
#include "snake/config/file_check.hpp"
#include "snake/config/gait_loader.hpp"
#include "snake/config/robot_loader.hpp"

using namespace snake;
using namespace snake::testing;

namespace {

void write(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

/// The diagnostics with the folder's path taken off, so that expectations need not know it.
Errors relative(const Diagnostics& diags, const test::TempDir& dir) {
  Errors out;
  for (std::string m : messages(diags)) {
    const std::string prefix = dir.path.string() + "/";
    if (m.starts_with(prefix)) m.erase(0, prefix.size());
    out.push_back(m);
  }
  return out;
}

/// A robot profile of `modules` modules, from the shipped one.
RobotModel robot_of(std::size_t modules, Axis even) {
  const Loaded<RobotModel> shipped =
      load_robot_file(std::string(SNAKE_SOURCE_DIR) + "/robots/snake16.toml");
  REQUIRE(shipped.ok());
  RobotModel robot = *shipped.value;
  robot.modules.resize(modules);
  robot.even_module_axis = even;
  return robot;
}

}  // namespace

TEST_CASE("A folder with a gait and a sequence loads both, the gait phase resolved",
          "[config][sequence]") {
  test::TempDir dir("snake-seq-folder");
  write(dir.file("wave.toml"), kWaveGait);
  write(dir.file("steps.toml"), kSequence);
  const Loaded<GaitLibrary> lib = load_gait_dir(dir.path.string(), 6);
  for (const std::string& e : messages(lib.diagnostics)) INFO(e);
  REQUIRE(lib.ok());
  REQUIRE(lib.value->gaits.size() == 1);
  REQUIRE(lib.value->sequences.size() == 1);
  CHECK(lib.value->names() == std::vector<std::string>{"wave", "steps"});
  CHECK(lib.value->find("steps") == nullptr);
  CHECK(lib.value->find_sequence("wave") == nullptr);
  const SequenceSpec* steps = lib.value->find_sequence("steps");
  REQUIRE(steps != nullptr);
  CHECK(steps->source_path == dir.file("steps.toml"));
  REQUIRE(steps->phases[0].gait.has_value());
  CHECK(steps->phases[0].gait->name == "wave");
  CHECK(steps->phases[0].gait->axis(Axis::Lateral).base.phase_deg == 45.0);
  CHECK_FALSE(steps->phases[1].gait.has_value());  // a keyframe phase
}

TEST_CASE("The folder's sequences are loaded for the robot given", "[config][sequence]") {
  test::TempDir dir("snake-seq-robot");
  write(dir.file("wave.toml"), kWaveGait);
  write(dir.file("steps.toml"), kSequence);
  // Keyframes of six angles are another robot's: a robot of sixteen modules runs the folder's
  // gaits and says which sequences it left out (the shipped stairs and snake32, issue 13).
  const Loaded<GaitLibrary> sixteen = load_gait_dir(dir.path.string(), 16);
  REQUIRE(sixteen.ok());
  CHECK(sixteen.value->sequences.empty());
  CHECK(sixteen.value->gaits.size() == 1);
  REQUIRE(sixteen.value->skipped.size() == 1);
  CHECK(sixteen.value->skipped[0] ==
        dir.file("steps.toml") + ": keyframes for 6 modules, the robot has 16: not loaded");
  // Keyframes that disagree among themselves are a mistake in the file, whatever the robot.
  write(dir.file("steps.toml"), kSequence +
                                    "  [[phase.keyframe]]\n  name = \"again\"\n  move_s = 1.0\n"
                                    "  angles = [0, 0, 0, 0, 0]\n");
  CHECK_FALSE(load_gait_dir(dir.path.string(), 16).ok());
  CHECK_FALSE(load_gait_dir(dir.path.string(), 6).ok());
  write(dir.file("steps.toml"), kSequence);
  const Loaded<GaitLibrary> lateral = load_gait_dir(dir.path.string(), 6, Axis::Lateral);
  REQUIRE(lateral.ok());
  // Even modules lateral: head's vertical module is module 1.
  CHECK(lateral.value->sequences[0].phases[1].keyframes[1].angles_deg[1].text() ==
        "30 + height_mm / 10");
}

TEST_CASE("Names are unique across the gaits and sequences of a folder", "[config][sequence]") {
  test::TempDir dir("snake-seq-dupes");
  write(dir.file("a_wave.toml"), kWaveGait);
  write(dir.file("b_steps.toml"), edit(kSequence, "name = \"steps\"", "name = \"wave\""));
  write(dir.file("c_steps.toml"), kSequence);
  write(dir.file("d_steps.toml"), kSequence);
  const Loaded<GaitLibrary> lib = load_gait_dir(dir.path.string(), 6);
  CHECK_FALSE(lib.value);
  CHECK(relative(lib.diagnostics, dir) ==
        Errors{"b_steps.toml: error: sequence name 'wave' is already used by " +
                   dir.file("a_wave.toml"),
               "d_steps.toml: error: sequence name 'steps' is already used by " +
                   dir.file("c_steps.toml")});
}

TEST_CASE("A gait phase naming no gait of the folder is an error at its name",
          "[config][sequence]") {
  test::TempDir dir("snake-seq-missing");
  write(dir.file("wave.toml"), kWaveGait);
  write(dir.file("steps.toml"), edit(kSequence, "gait = \"wave\"", "gait = \"wav\""));
  write(dir.file("other.toml"), edit(edit(kSequence, "gait = \"wave\"", "gait = \"steps\""),
                                     "name = \"steps\"", "name = \"other\""));
  const Loaded<GaitLibrary> lib = load_gait_dir(dir.path.string(), 6);
  CHECK_FALSE(lib.value);
  // A sequence is not a gait a phase can run.
  CHECK(relative(lib.diagnostics, dir) ==
        Errors{"other.toml:18:8: error: gait phase 'approach' runs gait 'steps', which is not a "
               "gait of the folder",
               "steps.toml:18:8: error: gait phase 'approach' runs gait 'wav', which is not a gait "
               "of the folder (did you mean 'wave'?)"});

  // A file loaded on its own is resolved the same way.
  Loaded<SequenceSpec> alone = load_sequence_file(dir.file("steps.toml"), 6);
  REQUIRE(alone.ok());
  const Loaded<GaitSpec> wave = load_gait_text(kWaveGait, "wave.toml");
  REQUIRE(wave.ok());
  CHECK(relative(resolve_sequence_gaits(*alone.value, {*wave.value}), dir) ==
        Errors{"steps.toml:18:8: error: gait phase 'approach' runs gait 'wav', which is not a gait "
               "of the folder (did you mean 'wave'?)"});
  alone.value->phases[0].gait_name = "wave";
  CHECK(resolve_sequence_gaits(*alone.value, {*wave.value}).empty());
  CHECK(alone.value->phases[0].gait->name == "wave");
}

TEST_CASE("A bad sequence file is reported with the folder", "[config][sequence]") {
  test::TempDir dir("snake-seq-bad");
  write(dir.file("wave.toml"), kWaveGait);
  write(dir.file("steps.toml"), edit(kSequence, "kind = \"sequence\"", "kind = \"gait\""));
  const Loaded<GaitLibrary> lib = load_gait_dir(dir.path.string(), 6);
  CHECK_FALSE(lib.value);
  CHECK(relative(lib.diagnostics, dir) ==
        Errors{"steps.toml:1:8: error: 'kind' is 'gait'; the only kind is 'sequence' (a gait "
               "file has no 'kind', but [vertical] and [lateral] tables)"});
}

TEST_CASE("check_file (--check) tells a sequence by its kind and checks it against the run",
          "[config][sequence]") {
  test::TempDir dir("snake-seq-check");
  write(dir.file("wave.toml"), kWaveGait);
  write(dir.file("steps.toml"), kSequence);
  write(dir.file("bad.toml"), edit(kSequence, "gait = \"wave\"", "gait = \"wav\""));
  const RobotModel six = robot_of(6, Axis::Vertical);

  // Without a robot: the shipped sixteen modules.
  FileCheck alone = check_file(dir.file("steps.toml"));
  CHECK(alone.kind == FileKind::Sequence);
  CHECK(std::string(file_kind_name(alone.kind)) == "sequence");
  CHECK(relative(alone.diagnostics, dir) ==
        Errors{"steps.toml:28:12: error: 'angles' in [[phase.keyframe]] #1 of [[phase]] #2 has 6 "
               "angles; the robot has 16 modules (one angle each, head first)"});

  CHECK(check_file(dir.file("steps.toml"), RunTarget{nullptr, &six, {}}).diagnostics.empty());
  // The gait phase is checked only when the gait folder is known.
  CHECK(check_file(dir.file("bad.toml"), RunTarget{nullptr, &six, {}}).diagnostics.empty());
  const Loaded<GaitSpec> wave = load_gait_text(kWaveGait, "wave.toml");
  REQUIRE(wave.ok());
  const GaitLibrary gaits{{*wave.value}, {}, {}, {}, {}};
  const FileCheck bad = check_file(dir.file("bad.toml"), RunTarget{&gaits, &six, {}});
  CHECK(bad.kind == FileKind::Sequence);
  CHECK(relative(bad.diagnostics, dir) ==
        Errors{"bad.toml:18:8: error: gait phase 'approach' runs gait 'wav', which is not a gait "
               "of the folder (did you mean 'wave'?)"});
  CHECK(check_file(dir.file("steps.toml"), RunTarget{&gaits, &six, {}}).diagnostics.empty());

  // Lateral even modules: a single-module segment's role changes with the robot.
  write(dir.file("roles.toml"), edit(kSequence, "head = [0, 1]", "head = [0, 0]"));
  const RobotModel lateral = robot_of(6, Axis::Lateral);
  CHECK(relative(check_file(dir.file("roles.toml"), RunTarget{nullptr, &six, {}}).diagnostics,
                 dir) == Errors{"roles.toml:35:56: error: segment 'head' has no lateral module"});
  CHECK(relative(check_file(dir.file("roles.toml"), RunTarget{nullptr, &lateral, {}}).diagnostics,
                 dir) == Errors{"roles.toml:35:23: error: segment 'head' has no vertical module"});
}

TEST_CASE("check_file (--check) of a keymap knows the folder's sequences and their parameters",
          "[config][sequence]") {
  // gait.select selects any motion source of the folder, and gait.set reaches a sequence's own
  // parameters: a keymap naming them is not wrong.
  test::TempDir dir("snake-seq-keymap");
  const Loaded<GaitSpec> wave = load_gait_text(kWaveGait, "wave.toml");
  REQUIRE(wave.ok());
  const Loaded<SequenceSpec> steps = load_sequence_text(kSequence, "steps.toml", 6);
  REQUIRE(steps.ok());
  const GaitLibrary library{{*wave.value}, {*steps.value}, {}, {}, {}};
  auto check = [&](const std::string& binding) {
    const std::string path = dir.file("k.toml");
    std::ofstream(path) << "schema = 1\nname = \"test\"\n[[bind]]\nkey = \"space\"\n"
                           "action = \"motion.estop\"\n[[bind]]\nkey = \"q\"\n"
                           "action = \"app.quit\"\n[[bind]]\nkey = \"g\"\n"
                        << binding << "\n";
    const FileCheck c = check_file(path, RunTarget{&library, nullptr, {}});
    CHECK(c.kind == FileKind::Keymap);
    return relative(c.diagnostics, dir);
  };
  CHECK(check("action = \"gait.select\"\nargs = [\"steps\"]") == Errors{});
  CHECK(check("action = \"gait.select\"\nargs = [\"step\"]") ==
        Errors{"k.toml:12:8: error: no gait named 'step' in the gait folder (did you mean "
               "'steps'?)"});
  CHECK(check("action = \"gait.set\"\nargs = [\"height_mm\", 100]") == Errors{});
  CHECK(check("action = \"gait.increase\"\nargs = [\"height_m\"]") ==
        Errors{"k.toml:12:8: error: no gait has a parameter 'height_m' (did you mean "
               "'height_mm'?)"});
  CHECK(check("action = \"gait.set\"\nargs = [\"height_mm\", 200]") ==
        Errors{"k.toml:12:8: error: 'gait.set height_mm' value 200 is outside [40, 120], the "
               "widest range a gait gives it"});
}
