// The user's config.toml: strict reading, every problem at file:line:col, a missing file empty.

#include "snake/config/user_config.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <string>

#include "../temp_dir.hpp"
#include "diagnostic_text.hpp"
#include "snake/config/file_check.hpp"

using namespace snake;
using namespace snake::testing;

namespace {

const std::string kConfig = R"(# the robot laptop's defaults
robot = "snake32"
port = ["/dev/ttyUSB0", "/dev/ttyUSB1"]
baud = 3000000
keymap = "vim"
rate_hz = 200
recording_folder = "~/snake-runs"
)";

Errors config_errors(const std::string& text) {
  return errors_of(load_user_config_text(text, "config.toml"));
}

}  // namespace

TEST_CASE("config.toml: every key read, with where it was written", "[user_config]") {
  const Loaded<UserConfig> c = load_user_config_text(kConfig, "config.toml");
  REQUIRE(c.ok());
  CHECK(c.value->path == "config.toml");
  REQUIRE(c.value->robot);
  CHECK(c.value->robot->value == "snake32");
  CHECK(c.value->robot->line == 2);
  CHECK(c.value->robot->column == 9);
  REQUIRE(c.value->ports);
  CHECK(c.value->ports->value == std::vector<std::string>{"/dev/ttyUSB0", "/dev/ttyUSB1"});
  CHECK(c.value->ports->line == 3);
  REQUIRE(c.value->baud);
  CHECK(c.value->baud->value == 3000000);
  REQUIRE(c.value->keymap);
  CHECK(c.value->keymap->value == "vim");
  REQUIRE(c.value->rate_hz);
  CHECK(c.value->rate_hz->value == 200.0);
  CHECK(c.value->rate_hz->line == 6);
  REQUIRE(c.value->recording_folder);
  CHECK(c.value->recording_folder->value == "~/snake-runs");
}

TEST_CASE("config.toml: every key is optional, one port is a string", "[user_config]") {
  const Loaded<UserConfig> empty = load_user_config_text("# nothing set\n", "config.toml");
  REQUIRE(empty.ok());
  CHECK_FALSE(empty.value->robot);
  CHECK_FALSE(empty.value->ports);
  CHECK_FALSE(empty.value->baud);
  CHECK_FALSE(empty.value->rate_hz);
  const Loaded<UserConfig> one = load_user_config_text("port = \"/dev/ttyUSB3\"\n", "c.toml");
  REQUIRE(one.ok());
  CHECK(one.value->ports->value == std::vector<std::string>{"/dev/ttyUSB3"});
}

TEST_CASE("config.toml: each mistake is an error at its line and column", "[user_config]") {
  CHECK(config_errors(edit(kConfig, "rate_hz = 200", "rate_hz = nan")) ==
        Errors{"config.toml:6:11: error: 'rate_hz' in the top level is nan, outside [1, 1000]"});
  CHECK(config_errors(edit(kConfig, "rate_hz = 200", "rate_hz = inf")).size() == 1);
  CHECK(config_errors(edit(kConfig, "rate_hz = 200", "rate_hz = 5000")) ==
        Errors{"config.toml:6:11: error: 'rate_hz' in the top level is 5000, outside [1, 1000]"});
  CHECK(config_errors(edit(kConfig, "rate_hz = 200", "rat_hz = 200")) ==
        Errors{"config.toml:6:1: error: unknown key 'rat_hz' in the top level (did you mean "
               "'rate_hz'?)"});
  const Errors baud = config_errors(edit(kConfig, "baud = 3000000", "baud = 250000"));
  REQUIRE(baud.size() == 1);
  CHECK_THAT(baud[0], Catch::StartsWith("config.toml:4:8: error: 'baud' in the top level is "
                                        "250000; Dynamixel X-series support 9600"));
  CHECK(config_errors(edit(kConfig, "robot = \"snake32\"", "robot = 32")) ==
        Errors{"config.toml:2:9: error: 'robot' in the top level must be a string, not an "
               "integer"});
  CHECK(config_errors(edit(kConfig, "keymap = \"vim\"", "keymap = \"\"")) ==
        Errors{"config.toml:5:10: error: 'keymap' is empty"});
  CHECK(config_errors(edit(kConfig, "\"/dev/ttyUSB1\"", "1")) ==
        Errors{"config.toml:3:25: error: 'port' must be a serial port's path (a string), or an "
               "array of them, one per bus; this is an integer"});
  CHECK(config_errors(edit(kConfig, "[\"/dev/ttyUSB0\", \"/dev/ttyUSB1\"]", "[]")) ==
        Errors{"config.toml:3:8: error: 'port' is an empty array: name at least one port"});
  CHECK(config_errors(edit(kConfig, "\"~/snake-runs\"", "\"runs\"")) ==
        Errors{"config.toml:7:20: error: 'recording_folder' must be an absolute path or start "
               "with ~/ (the home folder), e.g. \"~/snake-runs\""});
  const Errors syntax = config_errors(edit(kConfig, "keymap = \"vim\"", "keymap = vim"));
  REQUIRE(syntax.size() == 1);
  CHECK_THAT(syntax[0], Catch::StartsWith("config.toml:5:"));
  // Several mistakes are all reported, in file order.
  CHECK(config_errors(edit(edit(kConfig, "rate_hz = 200", "rate_hz = 0"), "robot = \"snake32\"",
                           "robot = true"))
            .size() == 2);
}

TEST_CASE("config.toml: a missing file is no configuration, an unreadable one an error",
          "[user_config]") {
  const test::TempDir dir("snake-config");
  const Loaded<UserConfig> none = load_user_config_file(dir.file("config.toml"));
  REQUIRE(none.ok());
  CHECK(none.value->path.empty());
  CHECK_FALSE(none.value->robot);
  std::ofstream(dir.file("config.toml")) << "rate_hz = \"fast\"\n";
  const Loaded<UserConfig> bad = load_user_config_file(dir.file("config.toml"));
  REQUIRE_FALSE(bad.ok());
  CHECK(format_diagnostic(bad.diagnostics.at(0)) ==
        dir.file("config.toml") +
            ":1:11: error: 'rate_hz' in the top level must be a number, "
            "not a string");
}

TEST_CASE("check_file (--check) tells a user configuration by its name or its keys",
          "[user_config]") {
  const test::TempDir dir("snake-config-check");
  std::ofstream(dir.file("config.toml")) << "rate_hz = 2000\n";
  const FileCheck bad = check_file(dir.file("config.toml"), {});
  CHECK(bad.kind == FileKind::UserConfig);
  REQUIRE(bad.diagnostics.size() == 1);
  CHECK(format_diagnostic(bad.diagnostics[0]) ==
        dir.file("config.toml") +
            ":1:11: error: 'rate_hz' in the top level is 2000, outside [1, "
            "1000]");
  std::ofstream(dir.file("lab.toml")) << "robot = \"snake32\"\nkeymap = \"vim\"\n";
  const FileCheck copy = check_file(dir.file("lab.toml"), {});
  CHECK(copy.kind == FileKind::UserConfig);
  CHECK(copy.diagnostics.empty());
  CHECK(std::string(file_kind_name(copy.kind)) == "user configuration");
  // A file with other keys too is not one: --check says it cannot tell.
  std::ofstream(dir.file("other.toml")) << "robot = \"snake32\"\nspeed = 3\n";
  CHECK(check_file(dir.file("other.toml"), {}).kind == FileKind::Unknown);
}
