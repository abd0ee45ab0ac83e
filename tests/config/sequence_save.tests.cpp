// Saving a taught sequence into the gait folder: atomic and proved to load, never over a file
// unasked, never with a name the folder already uses; saving again keeps the operator's notes.

#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <string>

#include "../temp_dir.hpp"
#include "snake/config/gait_loader.hpp"
#include "snake/config/gait_writer.hpp"

using namespace snake;

namespace {

/// Two keyframes of 4 modules, as teach-in builds them.
SequenceSpec taught(const std::string& name, double bend) {
  SequenceSpec s;
  s.name = name;
  s.description = "taught in the console";
  s.module_count = 4;
  SequencePhase p;
  p.name = "taught";
  for (const double a : {0.0, bend}) {
    Keyframe k;
    k.move_s = 2.0;
    for (int m = 0; m < 4; ++m) k.angles_deg.push_back(Expression::constant(a));
    p.keyframes.push_back(k);
  }
  s.phases.push_back(p);
  return s;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST_CASE("A taught sequence is saved into the folder, loads, and is never overwritten unasked",
          "[config][sequence]") {
  const test::TempDir dir("snake-seq-save");
  const std::string folder = dir.path.string();
  const SaveGaitOutcome saved = save_sequence_file(taught("nod", 20.0), folder, false);
  REQUIRE(saved.status == SaveGaitOutcome::Status::Saved);
  CHECK(saved.path == dir.file("nod.toml"));
  CHECK(saved.message == "saved sequence 'nod' to " + dir.file("nod.toml") + " (2 keyframes)");
  const Loaded<SequenceSpec> back = load_sequence_file(saved.path, 4);
  REQUIRE(back.ok());
  CHECK(back.value->phases[0].keyframes[1].angles_deg[2].evaluate({}) == 20.0);
  // Again, without overwrite: Exists, and the file is as it was.
  const std::string before = read(saved.path);
  CHECK(save_sequence_file(taught("nod", 30.0), folder, false).status ==
        SaveGaitOutcome::Status::Exists);
  CHECK(read(saved.path) == before);
  // With it: the new poses.
  REQUIRE(save_sequence_file(taught("nod", 30.0), folder, true).status ==
          SaveGaitOutcome::Status::Saved);
  CHECK(
      load_sequence_file(saved.path, 4).value->phases[0].keyframes[1].angles_deg[0].evaluate({}) ==
      30.0);
  // Nothing else is left in the folder (no temporary file).
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path)) files += e.exists();
  CHECK(files == 1);
}

TEST_CASE("Saving a taught sequence over an earlier one keeps that file's comments",
          "[config][sequence]") {
  const test::TempDir dir("snake-seq-save");
  REQUIRE(save_sequence_file(taught("nod", 20.0), dir.path.string(), false).status ==
          SaveGaitOutcome::Status::Saved);
  // The operator annotates the file by hand...
  const std::string path = dir.file("nod.toml");
  const std::string annotated =
      "# Nod for the camera: checked on the robot on Tuesday.\n" + read(path);
  std::ofstream(path) << annotated;
  REQUIRE(load_sequence_file(path, 4).ok());
  // ...then re-teaches it and saves over it.
  REQUIRE(save_sequence_file(taught("nod", 25.0), dir.path.string(), true).status ==
          SaveGaitOutcome::Status::Saved);
  const std::string text = read(path);
  CHECK(text.starts_with("# Nod for the camera: checked on the robot on Tuesday.\n"));
  const Loaded<SequenceSpec> back = load_sequence_file(path, 4);
  REQUIRE(back.ok());
  CHECK(back.value->phases[0].keyframes[1].angles_deg[0].evaluate({}) == 25.0);
}

TEST_CASE("A taught sequence is refused a name the folder uses, or no name", "[config][sequence]") {
  const test::TempDir dir("snake-seq-save");
  const std::string gait = std::string(SNAKE_SOURCE_DIR) + "/gaits/rolling.toml";
  std::filesystem::copy_file(gait, dir.file("my_roll.toml"));  // the gait named rolling
  const SaveGaitOutcome clash =
      save_sequence_file(taught("rolling", 20.0), dir.path.string(), false);
  CHECK(clash.status == SaveGaitOutcome::Status::Failed);
  CHECK(clash.message.find("the name 'rolling' is already used by") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir.file("rolling.toml")));
  const SaveGaitOutcome bad = save_sequence_file(taught("no good", 20.0), dir.path.string(), false);
  CHECK(bad.status == SaveGaitOutcome::Status::Failed);
  CHECK(bad.message == "not saved: 'no good' is not a name (letters, digits, _)");
}
