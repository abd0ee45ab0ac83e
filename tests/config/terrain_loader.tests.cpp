// Terrain files (robots/terrains/*.toml): strict loading, every problem located, and --check.

#include "snake/config/terrain_loader.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <string>

#include "../temp_dir.hpp"
#include "diagnostic_text.hpp"
#include "snake/config/file_check.hpp"

using namespace snake;
using namespace snake::testing;

namespace {

const std::string kTerrain = R"(# a test terrain
schema = 1
kind = "terrain"
name = "grooved"
description = "grooves along the body"
friction_along = 0.3
friction_across = 0.9
)";

Errors terrain_errors(const std::string& text) {
  return errors_of(load_terrain_text(text, "t.toml"));
}

/// --check of `text` written to a file: its kind and its diagnostics relative to the folder.
std::pair<FileKind, Errors> checked(const std::string& text) {
  test::TempDir dir("snake-terrain-check");
  const std::string path = dir.file("t.toml");
  std::ofstream(path) << text;
  const FileCheck check = check_file(path);
  Errors out;
  for (std::string m : messages(check.diagnostics))
    out.push_back(m.substr(dir.path.string().size() + 1));
  return {check.kind, out};
}

}  // namespace

TEST_CASE("A terrain file loads", "[config][terrain]") {
  const Loaded<Terrain> t = load_terrain_text(kTerrain, "t.toml");
  for (const Diagnostic& d : t.diagnostics) INFO(format_diagnostic(d));
  REQUIRE(t.ok());
  CHECK(t.value->name == "grooved");
  CHECK(t.value->description == "grooves along the body");
  CHECK(t.value->source_path == "t.toml");
  CHECK(t.value->friction_along == 0.3);
  CHECK(t.value->friction_across == 0.9);

  // What the dry run does with it: the robot's friction replaced, nothing else.
  RobotModel robot;
  robot.module_radius_m = 0.03;
  const RobotModel on = on_terrain(robot, *t.value);
  CHECK(on.friction_along == 0.3);
  CHECK(on.friction_across == 0.9);
  CHECK(on.module_radius_m == 0.03);
}

TEST_CASE("A terrain file's missing keys are each reported", "[config][terrain]") {
  CHECK(terrain_errors(edit(kTerrain, "friction_across = 0.9\n", "")) ==
        Errors{"t.toml:1:1: error: missing key 'friction_across' in the top level"});
  CHECK(terrain_errors("schema = 1\nkind = \"terrain\"\n") ==
        Errors{"t.toml:1:1: error: missing key 'name' in the top level",
               "t.toml:1:1: error: missing key 'description' in the top level",
               "t.toml:1:1: error: missing key 'friction_along' in the top level",
               "t.toml:1:1: error: missing key 'friction_across' in the top level"});
  CHECK(terrain_errors(edit(kTerrain, "schema = 1\n", "")) ==
        Errors{"t.toml:1:1: error: missing key 'schema' in the top level"});
}

TEST_CASE("A terrain file's unknown key is reported with a suggestion", "[config][terrain]") {
  CHECK(terrain_errors(edit(kTerrain, "friction_along", "friction_alnog")) ==
        Errors{"t.toml:1:1: error: missing key 'friction_along' in the top level",
               "t.toml:6:1: error: unknown key 'friction_alnog' in the top level (did you mean "
               "'friction_along'?)"});
  // Nothing else belongs in a terrain: not even the robot profile's [ground] table.
  CHECK(terrain_errors(kTerrain + "[ground]\nfriction_along = 0.3\n") ==
        Errors{"t.toml:8:2: error: unknown key 'ground' in the top level"});
}

TEST_CASE("A terrain file's bad numbers are located at the value", "[config][terrain]") {
  CHECK(terrain_errors(edit(kTerrain, "friction_along = 0.3", "friction_along = nan")) ==
        Errors{"t.toml:6:18: error: 'friction_along' in the top level is nan, outside [0.01, 3]"});
  CHECK(terrain_errors(edit(kTerrain, "friction_across = 0.9", "friction_across = inf")) ==
        Errors{"t.toml:7:19: error: 'friction_across' in the top level is inf, outside [0.01, 3]"});
  CHECK(terrain_errors(edit(kTerrain, "friction_across = 0.9", "friction_across = 3.5")) ==
        Errors{"t.toml:7:19: error: 'friction_across' in the top level is 3.5, outside [0.01, 3]"});
  CHECK(terrain_errors(edit(kTerrain, "friction_along = 0.3", "friction_along = 0.0")) ==
        Errors{"t.toml:6:18: error: 'friction_along' in the top level is 0, outside [0.01, 3]"});
  CHECK(terrain_errors(edit(kTerrain, "friction_along = 0.3", "friction_along = true")) ==
        Errors{"t.toml:6:18: error: 'friction_along' in the top level must be a number, not a "
               "boolean"});
  CHECK(terrain_errors(edit(kTerrain, "schema = 1", "schema = 2")) ==
        Errors{"t.toml:2:10: error: 'schema' in the top level is 2, outside [1, 1]"});
}

TEST_CASE("A terrain file's name and kind are checked", "[config][terrain]") {
  CHECK(terrain_errors(edit(kTerrain, "name = \"grooved\"", "name = \"Grooved floor\"")) ==
        Errors{"t.toml:4:8: error: 'name' must be lower case letters, digits and '_', starting "
               "with a letter (the console shows it as one word)"});
  CHECK(terrain_errors(edit(kTerrain, "kind = \"terrain\"", "kind = \"sequence\"")) ==
        Errors{"t.toml:3:8: error: 'kind' is 'sequence'; a terrain file has kind = \"terrain\" (a "
               "sequence file has kind = \"sequence\")"});
  CHECK(terrain_errors(edit(kTerrain, "kind = \"terrain\"\n", "")) ==
        Errors{"t.toml:1:1: error: missing key 'kind' in the top level"});
}

TEST_CASE("check_file (--check) tells a terrain file by its kind and checks it",
          "[config][terrain]") {
  CHECK(checked(kTerrain) == std::pair{FileKind::Terrain, Errors{}});
  CHECK(std::string(file_kind_name(FileKind::Terrain)) == "terrain");
  CHECK(checked(edit(kTerrain, "friction_along = 0.3", "friction_along = nan")) ==
        std::pair{FileKind::Terrain,
                  Errors{"t.toml:6:18: error: 'friction_along' in the top level is nan, outside "
                         "[0.01, 3]"}});
  CHECK(checked(edit(kTerrain, "friction_across", "friction_acros")) ==
        std::pair{FileKind::Terrain,
                  Errors{"t.toml:1:1: error: missing key 'friction_across' in the top level",
                         "t.toml:7:1: error: unknown key 'friction_acros' in the top level (did "
                         "you mean 'friction_across'?)"}});
  // A misspelt kind is taken for the kind it is closest to, and the loader says what is wrong.
  CHECK(checked(edit(kTerrain, "kind = \"terrain\"", "kind = \"terain\"")) ==
        std::pair{FileKind::Terrain,
                  Errors{"t.toml:3:8: error: 'kind' is 'terain'; a terrain file has kind = "
                         "\"terrain\" (a sequence file has kind = \"sequence\")"}});
  // Without a kind, a terrain's keys do not say what the file is: the message lists the kinds.
  const auto [kind, errors] = checked(edit(kTerrain, "kind = \"terrain\"\n", ""));
  CHECK(kind == FileKind::Unknown);
  REQUIRE(errors.size() == 1);
  CHECK_THAT(errors[0], Catch::Matchers::Contains("a terrain kind = \"terrain\""));
}
