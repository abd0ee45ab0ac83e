// config.toml under the command line: precedence, where each value came from, --print-config's
// text (a config.toml again), and where a bare --record writes.

#include "user_settings.hpp"

#include <catch2/catch.hpp>

#include <fstream>

#include "../temp_dir.hpp"

using namespace snake;
using namespace snake::app;

namespace {

UserConfig lab_config() {
  const Loaded<UserConfig> c = load_user_config_text(
      "robot = \"snake32\"\nport = \"/dev/ttyUSB0\"\nbaud = 3000000\nkeymap = \"vim\"\n"
      "rate_hz = 200\nrecording_folder = \"/data/runs\"\n",
      "/home/op/.config/snake-console/config.toml");
  REQUIRE(c.ok());
  return *c.value;
}

const SettingRow& row(const std::vector<SettingRow>& rows, const std::string& key) {
  for (const SettingRow& r : rows) {
    if (r.key == key) return r;
  }
  FAIL("no row " << key);
  return rows.front();
}

}  // namespace

TEST_CASE("config.toml fills in what the command line did not say", "[user_settings]") {
  Options o;
  const std::vector<SettingRow> rows = merge_user_config(o, lab_config(), {}, "/state/rec");
  CHECK(o.robot == "snake32");
  REQUIRE(o.port);
  CHECK(*o.port == "/dev/ttyUSB0");
  CHECK(o.ports == std::vector<std::string>{"/dev/ttyUSB0"});
  CHECK(o.baud == 3000000);
  CHECK(o.keymap == "vim");
  CHECK(o.rate_hz == 200.0);
  CHECK(o.recording_folder == "/data/runs");
  CHECK(row(rows, "robot").source == "/home/op/.config/snake-console/config.toml:1:9");
  CHECK(row(rows, "rate_hz").source == "/home/op/.config/snake-console/config.toml:5:11");
  CHECK(row(rows, "port").value == "[\"/dev/ttyUSB0\"]");
}

TEST_CASE("the command line overrides config.toml, key by key", "[user_settings]") {
  Options o;
  o.rate_hz = 50.0;
  o.keymap = "keymaps/default.toml";
  o.ports = {"/dev/ttyACM1"};
  o.port = o.ports.front();
  const std::vector<SettingRow> rows =
      merge_user_config(o, lab_config(), {"--rate", "--keymap", "--port"}, "/state/rec");
  CHECK(o.rate_hz == 50.0);
  CHECK(o.keymap == "keymaps/default.toml");
  CHECK(*o.port == "/dev/ttyACM1");
  CHECK(o.robot == "snake32");  // not given: config.toml's
  CHECK(row(rows, "rate_hz").source == "command line");
  CHECK(row(rows, "keymap").source == "command line");
  CHECK(row(rows, "port").source == "command line");
  CHECK(row(rows, "robot").source != "command line");
}

TEST_CASE("without config.toml the defaults stay, and say so", "[user_settings]") {
  Options o;
  const Options before = o;
  const std::vector<SettingRow> rows = merge_user_config(o, UserConfig{}, {}, "/state/rec");
  CHECK(o.robot == before.robot);
  CHECK(o.keymap == before.keymap);
  CHECK(o.rate_hz == before.rate_hz);
  CHECK_FALSE(o.port);
  CHECK_FALSE(o.baud);
  CHECK(o.recording_folder == "/state/rec");
  for (const SettingRow& r : rows) CHECK(r.source == "default");
  CHECK_THAT(row(rows, "port").note, Catch::Contains("dry run"));
}

TEST_CASE("config.toml's port never turns a dry run into a real one", "[user_settings]") {
  const auto port_after = [](auto set) {
    Options o;
    set(o);
    const std::vector<SettingRow> rows = merge_user_config(o, lab_config(), {}, "/r");
    CHECK_THAT(row(rows, "port").note, Catch::Contains("not used"));
    return o.port;
  };
  CHECK_FALSE(port_after([](Options& o) { o.dry_run = true; }));
  CHECK_FALSE(port_after([](Options& o) { o.fast = true; }));
  CHECK_FALSE(port_after([](Options& o) { o.evaluate = true; }));
  CHECK_FALSE(port_after([](Options& o) { o.replay = "run.csv"; }));
  CHECK_FALSE(port_after([](Options& o) { o.terrain = "floor"; }));
  CHECK_FALSE(port_after([](Options& o) { o.check = {"gaits/rolling.toml"}; }));
}

TEST_CASE("the printed configuration is a config.toml that reads back the same",
          "[user_settings]") {
  Options o;
  std::vector<SettingRow> rows = merge_user_config(o, lab_config(), {}, "/state/rec");
  const std::string text =
      config_report(rows, "/home/op/.config/snake-console/config.toml",
                    {{".", FileOrigin::Here}, {"/usr/share/snake-console", FileOrigin::Shipped}});
  CHECK_THAT(text, Catch::Contains("rate_hz          = 200"));
  CHECK_THAT(text, Catch::Contains("# /home/op/.config/snake-console/config.toml:5:11"));
  CHECK_THAT(text, Catch::Contains("#   shipped  /usr/share/snake-console"));
  const Loaded<UserConfig> back = load_user_config_text(text, "printed.toml");
  REQUIRE(back.ok());
  CHECK(back.value->robot->value == "snake32");
  CHECK(back.value->ports->value == std::vector<std::string>{"/dev/ttyUSB0"});
  CHECK(back.value->baud->value == 3000000);
  CHECK(back.value->keymap->value == "vim");
  CHECK(back.value->rate_hz->value == 200.0);
  CHECK(back.value->recording_folder->value == "/data/runs");
  // Unset values are comments: the defaults' text reads back as well.
  Options d;
  rows = merge_user_config(d, UserConfig{}, {}, "/state/rec");
  const Loaded<UserConfig> defaults = load_user_config_text(config_report(rows, "", {}), "d.toml");
  REQUIRE(defaults.ok());
  CHECK_FALSE(defaults.value->ports);
}

TEST_CASE("TOML strings are escaped, ~ is the home folder", "[user_settings]") {
  CHECK(toml_string("a\"b\\c") == "\"a\\\"b\\\\c\"");
  CHECK(toml_string("tab\there") == "\"tab\\u0009here\"");
  CHECK(expand_home("~/runs", "/home/op") == "/home/op/runs");
  CHECK(expand_home("~", "/home/op") == "/home/op");
  CHECK(expand_home("/data/~x", "/home/op") == "/data/~x");
}

TEST_CASE("a bare --record gets a new timestamped file, never an existing one", "[user_settings]") {
  const test::TempDir dir("snake-rec");
  const std::string folder = dir.path.string();
  const std::string first = auto_recording_path(folder, "sidewinding", "20261212-210000");
  CHECK(first == dir.file("20261212-210000-sidewinding.csv"));
  std::ofstream(first) << "x";
  const std::string second = auto_recording_path(folder, "sidewinding", "20261212-210000");
  CHECK(second == dir.file("20261212-210000-sidewinding-2.csv"));
}
