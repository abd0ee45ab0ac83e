// Hostile input at the edge: only regular files of bounded size are read (a device, a FIFO or a
// folder named as a file is a diagnostic, never a hang or a crash), and no number in any file is
// NaN, infinite or outside its range.

#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <string>
#include <thread>

#include "../temp_dir.hpp"
#include "diagnostic_text.hpp"
#include "snake/config/file_check.hpp"
#include "snake/config/gait_loader.hpp"
#include "snake/config/keymap_loader.hpp"
#include "snake/config/robot_loader.hpp"
#include "snake/config/script_loader.hpp"

using namespace snake;
using namespace snake::testing;

namespace {

namespace fs = std::filesystem;
using test::TempDir;

const std::string kRoot = SNAKE_SOURCE_DIR;

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  REQUIRE(out.good());
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Every way the console reads a file by name, each returning its diagnostics.
struct Reader {
  const char* name;
  std::function<Diagnostics(const std::string&)> read;
};

const std::vector<Reader>& readers() {
  static const std::vector<Reader> all = {
      {"robot", [](const std::string& p) { return load_robot_file(p).diagnostics; }},
      {"gait", [](const std::string& p) { return load_gait_file(p).diagnostics; }},
      {"sequence", [](const std::string& p) { return load_sequence_file(p, 16).diagnostics; }},
      {"keymap", [](const std::string& p) { return load_keymap_file(p).diagnostics; }},
      {"script", [](const std::string& p) { return load_script_file(p).diagnostics; }},
      {"--check", [](const std::string& p) { return check_file(p).diagnostics; }},
  };
  return all;
}

/// The one diagnostic a refused file gives, from every reader.
void check_refused(const std::string& path, const std::string& expected) {
  for (const Reader& r : readers()) {
    INFO(r.name);
    const Errors errors = messages(r.read(path));
    CHECK(errors == Errors{path + ": error: " + expected});
  }
}

/// A gait file with `key = value` added at the end of its [lateral] table.
const std::string kGait = R"(schema = 1
name = "wave"
description = "a test gait"
transition_s = 1.0

[vertical]
offset_deg = 0.0
amplitude_deg = 30.0
spatial_freq_deg = 45.0
temporal_freq_deg_s = 180.0
phase_deg = 0.0

[lateral]
offset_deg = 0.0
amplitude_deg = 30.0
spatial_freq_deg = 45.0
temporal_freq_deg_s = 180.0
phase_deg = 45.0
)";

// The hostile values TOML can spell, and one it reads as a finite number far out of range.
const std::vector<std::string> kHostile = {"nan",  "+nan", "-nan",  "inf",
                                           "+inf", "-inf", "1e308", "-1e308"};

}  // namespace

TEST_CASE("A folder named as a file is refused by every reader", "[config]") {
  TempDir dir;
  check_refused(dir.path.string(), "is a folder, not a file");
}

TEST_CASE("/dev/zero is refused by every reader without reading it", "[config]") {
  // Reading it to the end never ends: today it exhausts memory (std::bad_alloc).
  REQUIRE(fs::exists("/dev/zero"));
  check_refused("/dev/zero", "is a device, not a regular file");
}

TEST_CASE("A FIFO is refused by every reader without blocking", "[config]") {
  TempDir dir;
  const std::string fifo = dir.file("pipe.toml");
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  for (const Reader& r : readers()) {
    INFO(r.name);
    auto result = std::async(std::launch::async, [&] { return messages(r.read(fifo)); });
    if (result.wait_for(std::chrono::seconds(10)) != std::future_status::ready) {
      // Release the blocked reader (a writer that closes at once is an end of file) so that the
      // test can end, then fail.
      const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
      if (fd >= 0) ::close(fd);
      result.wait();
      FAIL("reading a FIFO blocked");
    }
    CHECK(result.get() == Errors{fifo + ": error: is a FIFO (named pipe), not a regular file"});
  }
}

TEST_CASE("A file above the size limit is refused, one at the limit is read", "[config]") {
  TempDir dir;
  const std::string gait = read_file(kRoot + "/gaits/sidewinding.toml");
  REQUIRE_FALSE(gait.empty());
  // A comment pads the gait to exactly the limit: still a good gait.
  std::string padded = gait + "#";
  padded += std::string(kMaxFileBytes - padded.size() - 1, 'x') + "\n";
  REQUIRE(padded.size() == kMaxFileBytes);
  const std::string at_limit = dir.file("at_limit.toml");
  write_file(at_limit, padded);
  const Loaded<GaitSpec> loaded = load_gait_file(at_limit);
  for (const Diagnostic& d : loaded.diagnostics) UNSCOPED_INFO(format_diagnostic(d));
  CHECK(loaded.ok());
  CHECK(check_file(at_limit).diagnostics.empty());

  const std::string over = dir.file("over.toml");
  write_file(over, padded + "\n");
  check_refused(over, "is 1048577 bytes; files larger than 1 MiB (1048576 bytes) are not read");
}

TEST_CASE("A missing file says why it cannot be opened", "[config]") {
  TempDir dir;
  check_refused(dir.file("nothing.toml"), "cannot open file: No such file or directory");
}

TEST_CASE("A gait folder skips what is not a regular file and loads the rest", "[config]") {
  TempDir dir;
  write_file(dir.file("wave.toml"), kGait);
  // A FIFO and a folder named like gait files: neither is read, neither blocks.
  REQUIRE(::mkfifo(dir.file("pipe.toml").c_str(), 0600) == 0);
  fs::create_directory(dir.file("folder.toml"));
  auto result = std::async(std::launch::async, [&] { return load_gait_dir(dir.path.string()); });
  REQUIRE(result.wait_for(std::chrono::seconds(10)) == std::future_status::ready);
  const Loaded<GaitLibrary> lib = result.get();
  for (const Diagnostic& d : lib.diagnostics) UNSCOPED_INFO(format_diagnostic(d));
  REQUIRE(lib.ok());
  CHECK(lib.value->names() == std::vector<std::string>{"wave"});
}

TEST_CASE("No gait number is NaN, infinite or out of range", "[config]") {
  // Each key once per hostile value; the diagnostic points at the value (line:column).
  struct Place {
    std::string from;
    std::string key;
    int line;
    int column;
  };
  const std::vector<Place> places = {
      {"transition_s = 1.0", "transition_s", 4, 16},
      {"amplitude_deg = 30.0\nspatial_freq_deg = 45.0\ntemporal_freq_deg_s = 180.0\nphase_deg = 45",
       "amplitude_deg", 15, 17},
      {"phase_deg = 45.0", "phase_deg", 18, 13},
  };
  for (const Place& p : places) {
    for (const std::string& v : kHostile) {
      std::string to = p.key + " = " + v;
      if (p.key == "amplitude_deg") {
        to += "\nspatial_freq_deg = 45.0\ntemporal_freq_deg_s = 180.0\nphase_deg = 45";
      }
      const std::string text = edit(kGait, p.from, to);
      INFO(text);
      const Errors errors = errors_of(load_gait_text(text, "g.toml"));
      REQUIRE(errors.size() == 1);
      const std::string where =
          "g.toml:" + std::to_string(p.line) + ":" + std::to_string(p.column) + ": error: ";
      CHECK(errors[0].starts_with(where));
      CHECK(errors[0].find("outside") != std::string::npos);
    }
  }
}

TEST_CASE("No number in a tuning range, segment or corner bend is NaN or infinite", "[config]") {
  const std::vector<std::string> tails = {
      "\n[tuning]\n\"lateral.amplitude_deg\" = { min = 0, max = VALUE, step = 1 }\n",
      "\n[tuning]\n\"lateral.amplitude_deg\" = { min = 0, max = 60, step = VALUE }\n",
      "\n[[segment]]\nname = \"rear\"\nfrom_fraction = VALUE\nto_fraction = 1.0\n",
      "\n[corner_bend]\nangle_deg = VALUE\nstart_module = 0\nmodules_per_cycle = 1\n",
  };
  for (const std::string& tail : tails) {
    for (const std::string& v : kHostile) {
      const std::string text = kGait + edit(tail, "VALUE", v);
      INFO(text);
      const Errors errors = errors_of(load_gait_text(text, "g.toml"));
      REQUIRE_FALSE(errors.empty());
      CHECK(errors[0].starts_with("g.toml:2"));
    }
  }
}

TEST_CASE("No robot number is NaN, infinite or out of range", "[config]") {
  const std::string robot = read_file(kRoot + "/robots/snake16.toml");
  for (const std::string key : {"joint_max_deg", "max_joint_speed_deg_s", "module_length_mm",
                                "current_limit_ma", "zero_offset_deg"}) {
    const auto at = robot.find("\n" + key + " = ");
    REQUIRE(at != std::string::npos);
    const auto eol = robot.find('\n', at + 1);
    const std::string line = robot.substr(at + 1, eol - at - 1);
    for (const std::string& v : kHostile) {
      const std::string text = edit(robot, line, key + " = " + v);
      INFO(key << " = " << v);
      const Errors errors = errors_of(load_robot_text(text, "r.toml"));
      REQUIRE(errors.size() == 1);
      CHECK(errors[0].find("r.toml:") == 0);
      CHECK(errors[0].find(": error: '" + key + "'") != std::string::npos);
    }
  }
}

TEST_CASE("No script time or gait.set value is NaN or infinite", "[config]") {
  const std::string base =
      "schema = 1\n[[step]]\nat_s = TIME\naction = \"gait.set\"\n"
      "args = [\"lateral.amplitude_deg\", VALUE]\n";
  for (const std::string& v : kHostile) {
    INFO(v);
    const Errors bad_time =
        errors_of(load_script_text(edit(edit(base, "TIME", v), "VALUE", "30"), "s.toml"));
    REQUIRE(bad_time.size() == 1);
    CHECK(bad_time[0].starts_with("s.toml:3:8: error: "));
    if (v.find("nan") != std::string::npos || v.find("inf") != std::string::npos) {
      const Errors bad_value =
          errors_of(load_script_text(edit(edit(base, "TIME", "1"), "VALUE", v), "s.toml"));
      REQUIRE(bad_value.size() == 1);
      CHECK(bad_value[0].starts_with("s.toml:5:8: error: 'gait.set' VALUE must be a number"));
    }
  }
}

TEST_CASE("No keymap gait.set value is NaN or infinite", "[config]") {
  const std::string base =
      "schema = 1\nname = \"k\"\n"
      "[[bind]]\nkey = \"space\"\naction = \"motion.estop\"\n"
      "[[bind]]\nkey = \"q\"\naction = \"app.quit\"\n"
      "[[bind]]\nkey = \"a\"\naction = \"gait.set\"\nargs = [\"lateral.amplitude_deg\", VALUE]\n";
  for (const char* v : {"nan", "-nan", "inf", "-inf"}) {
    INFO(v);
    const Errors errors = errors_of(load_keymap_text(edit(base, "VALUE", v), "k.toml"));
    REQUIRE(errors.size() == 1);
    CHECK(errors[0].starts_with("k.toml:12:8: error: 'gait.set' VALUE must be a number"));
  }
}
