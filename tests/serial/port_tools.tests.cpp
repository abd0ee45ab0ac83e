#include "snake/serial/latency_timer.hpp"
#include "snake/serial/port_list.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include <fcntl.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

namespace {

/// A fake /sys with usb-serial latency timers, so the tests need no adapter.
class FakeSysfs {
 public:
  FakeSysfs() {
    static std::atomic<int> counter{0};
    root_ = std::filesystem::temp_directory_path() /
            ("snake-sysfs-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::create_directories(root_);
  }
  ~FakeSysfs() {
    std::error_code ec;
    std::filesystem::remove_all(root_, ec);
  }
  FakeSysfs(const FakeSysfs&) = delete;
  FakeSysfs& operator=(const FakeSysfs&) = delete;

  void set_latency(const std::string& tty, const std::string& contents) {
    const auto dir = root_ / "bus/usb-serial/devices" / tty;
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "latency_timer") << contents;
  }
  std::string root() const { return root_.string(); }

 private:
  std::filesystem::path root_;
};

/// "0403:6014": vendor and product, four lower-case hex digits each.
bool is_usb_id(const std::string& s) {
  if (s.size() != 9 || s[4] != ':') return false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (i != 4 && std::string_view("0123456789abcdef").find(s[i]) == std::string_view::npos) {
      return false;
    }
  }
  return true;
}

/// A pseudo-terminal slave: Unix98 (majors 136-143) or a legacy BSD one (major 3).
bool is_pty_slave(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISCHR(st.st_mode)) return false;
  const unsigned m = major(st.st_rdev);
  return (m >= 136 && m <= 143) || m == 3;
}

}  // namespace

TEST_CASE("The latency timer is read from the sysfs tree of the adapter", "[serial]") {
  FakeSysfs sys;
  sys.set_latency("ttyUSB0", "16\n");
  sys.set_latency("ttyUSB1", "1\n");
  CHECK(snake::ftdi_latency_timer_ms("/dev/ttyUSB0", sys.root()) == 16);
  CHECK(snake::ftdi_latency_timer_ms("/dev/ttyUSB1", sys.root()) == 1);
}

TEST_CASE("A device without a latency timer has none", "[serial]") {
  FakeSysfs sys;
  sys.set_latency("ttyUSB0", "16\n");
  CHECK_FALSE(snake::ftdi_latency_timer_ms("/dev/ttyACM0", sys.root()).has_value());
  CHECK_FALSE(snake::latency_warning("/dev/ttyACM0", sys.root()).has_value());
}

TEST_CASE("A latency timer file that does not hold a number is ignored", "[serial]") {
  FakeSysfs sys;
  sys.set_latency("ttyUSB0", "sixteen\n");
  sys.set_latency("ttyUSB1", "");
  sys.set_latency("ttyUSB2", "16 ms\n");
  sys.set_latency("ttyUSB3", "-4\n");
  for (const char* tty : {"/dev/ttyUSB0", "/dev/ttyUSB1", "/dev/ttyUSB2", "/dev/ttyUSB3"}) {
    INFO(tty);
    CHECK_FALSE(snake::ftdi_latency_timer_ms(tty, sys.root()).has_value());
  }
}

TEST_CASE("A latency timer above 1 ms gives a warning with the fix", "[serial]") {
  FakeSysfs sys;
  sys.set_latency("ttyUSB0", "16\n");
  const auto warning = snake::latency_warning("/dev/ttyUSB0", sys.root());
  REQUIRE(warning.has_value());
  CHECK(*warning ==
        "USB latency timer of ttyUSB0 is 16 ms (caps the loop near 60 Hz); fix: echo 1 "
        "| sudo tee " +
            sys.root() + "/bus/usb-serial/devices/ttyUSB0/latency_timer");
}

TEST_CASE("The default sysfs root names the real latency timer file", "[serial]") {
  CHECK(snake::latency_warning_for("ttyUSB0", 16) ==
        "USB latency timer of ttyUSB0 is 16 ms (caps the loop near 60 Hz); fix: echo 1 | sudo tee "
        "/sys/bus/usb-serial/devices/ttyUSB0/latency_timer");
  CHECK_THAT(*snake::latency_warning_for("ttyUSB0", 4), Catch::Contains("near 250 Hz"));
  CHECK_THAT(*snake::latency_warning_for("ttyUSB0", 255), Catch::Contains("near 4 Hz"));
}

TEST_CASE("A 1 ms latency timer gives no warning", "[serial]") {
  FakeSysfs sys;
  sys.set_latency("ttyUSB0", "1\n");
  CHECK_FALSE(snake::latency_warning("/dev/ttyUSB0", sys.root()).has_value());
  CHECK_FALSE(snake::latency_warning_for("ttyUSB0", 0).has_value());
}

TEST_CASE("A symlink to the adapter finds the latency timer of its tty", "[serial]") {
  FakeSysfs sys;
  const std::filesystem::path dev = std::filesystem::path(sys.root()) / "dev";
  std::filesystem::create_directories(dev / "serial/by-id");
  std::ofstream(dev / "ttyUSB3") << "";
  std::filesystem::create_symlink("../../ttyUSB3", dev / "serial/by-id/usb-FTDI_U2D2");
  sys.set_latency("ttyUSB3", "16\n");
  CHECK(snake::ftdi_latency_timer_ms((dev / "serial/by-id/usb-FTDI_U2D2").string(), sys.root()) ==
        16);
}

TEST_CASE("list_ports lists existing devices, sorted, with their timers, and never a pty",
          "[serial]") {
  // A pseudo-terminal open while listing: it must not show up (the emulator's never does).
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  REQUIRE(master >= 0);
  REQUIRE(::grantpt(master) == 0);
  REQUIRE(::unlockpt(master) == 0);
  std::array<char, 128> pts{};
  REQUIRE(::ptsname_r(master, pts.data(), pts.size()) == 0);
  const std::vector<snake::PortInfo> ports = snake::list_ports();
  ::close(master);

  // There may be no serial ports at all on a build machine; what is listed must be real.
  for (std::size_t i = 0; i < ports.size(); ++i) {
    const snake::PortInfo& p = ports[i];
    INFO(p.path);
    CHECK_THAT(p.path, Catch::StartsWith("/dev/"));
    CHECK(std::filesystem::exists(p.path));
    CHECK(p.path != pts.data());
    CHECK_FALSE(is_pty_slave(p.path));
    CHECK(p.latency_timer_ms == snake::ftdi_latency_timer_ms(p.path));
    if (!p.usb_id.empty()) CHECK(is_usb_id(p.usb_id));
    if (i > 0) CHECK(ports[i - 1].path < p.path);
  }
  // The text: a line per port (starting with its path) plus a warning under each slow timer, or
  // the one "nothing found" line.
  const std::vector<std::string> lines = snake::format_port_list(ports);
  std::size_t warnings = 0;
  for (const auto& p : ports) warnings += p.latency_timer_ms && *p.latency_timer_ms > 1 ? 1 : 0;
  if (ports.empty()) {
    REQUIRE(lines.size() == 1);
    CHECK_THAT(lines[0], Catch::StartsWith("no serial ports found"));
  } else {
    CHECK(lines.size() == ports.size() + warnings);
    std::size_t line = 0;
    for (const auto& p : ports) {
      REQUIRE(line < lines.size());
      CHECK_THAT(lines[line], Catch::StartsWith(p.path + "  "));
      line += p.latency_timer_ms && *p.latency_timer_ms > 1 ? 2 : 1;
    }
  }
}

TEST_CASE("The port list text says when nothing was found", "[serial]") {
  const auto lines = snake::format_port_list({});
  REQUIRE(lines.size() == 1);
  CHECK_THAT(lines[0], Catch::StartsWith("no serial ports found"));
}

TEST_CASE("The port list text shows usb ids and the latency warning", "[serial]") {
  snake::PortInfo u2d2;
  u2d2.path = "/dev/ttyUSB0";
  u2d2.description = "USB <-> Serial Converter";
  u2d2.usb_id = "0403:6014";
  u2d2.manufacturer = "FTDI";
  u2d2.serial_number = "FT4TCRKE";
  u2d2.latency_timer_ms = 16;
  snake::PortInfo uart;
  uart.path = "/dev/ttyS0";
  uart.description = "ttyS0";
  const auto lines = snake::format_port_list({u2d2, uart});
  REQUIRE(lines.size() == 3);
  CHECK(lines[0] ==
        "/dev/ttyUSB0  USB <-> Serial Converter  [usb 0403:6014, FTDI, serial FT4TCRKE, latency "
        "timer 16 ms]");
  CHECK(lines[1] ==
        "  warning: USB latency timer of ttyUSB0 is 16 ms (caps the loop near 60 Hz); fix: echo 1 "
        "| sudo tee /sys/bus/usb-serial/devices/ttyUSB0/latency_timer");
  CHECK(lines[2] == "/dev/ttyS0    ttyS0");
}
