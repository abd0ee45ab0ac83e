#include "snake/serial/latency_timer.hpp"
#include "snake/serial/port_list.hpp"

#include "../temp_dir.hpp"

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
        "/dev/ttyUSB0  FTDI FT232H, the U2D2's chip: a U2D2, or usable for Dynamixel with a "
        "half-duplex converter -- USB <-> Serial Converter  [usb 0403:6014, FTDI, serial FT4TCRKE, "
        "latency timer 16 ms]");
  CHECK(lines[1] ==
        "  warning: USB latency timer of ttyUSB0 is 16 ms (caps the loop near 60 Hz); fix: echo 1 "
        "| sudo tee /sys/bus/usb-serial/devices/ttyUSB0/latency_timer");
  CHECK(lines[2] == "/dev/ttyS0    ttyS0");
}

namespace {

/// A fake sysfs root in a temporary folder: `timers` maps tty names to latency_timer contents.
struct FakeTree {
  snake::test::TempDir dir{"snake-sysfs"};
  void timer(const std::string& tty, const std::string& contents) const {
    const auto folder = dir.path / "bus/usb-serial/devices" / tty;
    std::filesystem::create_directories(folder);
    std::ofstream(folder / "latency_timer") << contents;
  }
  std::string root() const { return dir.path.string(); }
};

snake::PortInfo usb_port(const std::string& path, const std::string& usb_id,
                         const std::string& product) {
  snake::PortInfo p;
  p.path = path;
  p.description = product;
  p.product = product;
  p.usb_id = usb_id;
  return p;
}

}  // namespace

TEST_CASE("The Dynamixel adapters are known by USB vendor:product", "[serial][adapters]") {
  using snake::adapter_kind;
  // A U2D2 that says so in its product string; the same chip under FTDI's default string may be
  // a U2D2 or a bare FT232H, and the line says both.
  CHECK(adapter_kind(usb_port("/dev/ttyUSB0", "0403:6014", "U2D2")) == "U2D2 (Dynamixel adapter)");
  CHECK(adapter_kind(usb_port("/dev/ttyUSB0", "0403:6014", "USB <-> Serial Converter")) ==
        "FTDI FT232H, the U2D2's chip: a U2D2, or usable for Dynamixel with a half-duplex "
        "converter");
  const std::vector<std::pair<std::string, std::string>> ftdi = {{"0403:6001", "FT232R"},
                                                                 {"0403:6010", "FT2232"},
                                                                 {"0403:6011", "FT4232"},
                                                                 {"0403:6015", "FT-X"}};
  for (const auto& [id, chip] : ftdi) {
    INFO(id);
    CHECK(adapter_kind(usb_port("/dev/ttyUSB1", id, "")) ==
          "FTDI " + chip + ": usable for Dynamixel with a half-duplex converter");
    CHECK(snake::is_ftdi(usb_port("/dev/ttyUSB1", id, "")));
  }
  CHECK(adapter_kind(usb_port("/dev/ttyACM0", "2f5d:2202", "OpenRB-150")) ==
        "ROBOTIS OpenRB-150 (Dynamixel controller board): a USB-to-Dynamixel bridge only with "
        "pass-through firmware");
  CHECK_THAT(*adapter_kind(usb_port("/dev/ttyACM1", "0483:5740", "")),
             Catch::StartsWith("STM32 virtual COM port, as on a ROBOTIS OpenCR"));
  // "U2D2" in the product string of another chip names nothing: the id decides.
  CHECK_FALSE(adapter_kind(usb_port("/dev/ttyUSB2", "10c4:ea60", "U2D2")).has_value());
  // Anything else is not an adapter: a CP2102, another FTDI product, a UART, a port with no id.
  CHECK_FALSE(adapter_kind(usb_port("/dev/ttyUSB2", "10c4:ea60", "CP2102 USB to UART")));
  CHECK_FALSE(adapter_kind(usb_port("/dev/ttyUSB3", "0403:6002", "")));
  CHECK_FALSE(snake::is_ftdi(usb_port("/dev/ttyUSB2", "10c4:ea60", "")));
  snake::PortInfo uart;
  uart.path = "/dev/ttyS0";
  CHECK_FALSE(adapter_kind(uart));
  CHECK_FALSE(snake::is_ftdi(uart));
}

TEST_CASE("The port list marks the adapters and prints their latency timers from sysfs",
          "[serial][adapters]") {
  const FakeTree sys;
  sys.timer("ttyUSB0", "16\n");
  sys.timer("ttyUSB2", "1\n");
  snake::PortInfo u2d2 = usb_port("/dev/ttyUSB0", "0403:6014", "U2D2");
  u2d2.manufacturer = "FTDI";
  u2d2.serial_number = "FT4TCRKE";
  const snake::PortInfo ft232r = usb_port("/dev/ttyUSB1", "0403:6001", "FT232R USB UART");
  const snake::PortInfo ftx = usb_port("/dev/ttyUSB2", "0403:6015", "FT230X Basic UART");
  const snake::PortInfo cp2102 = usb_port("/dev/ttyUSB3", "10c4:ea60", "CP2102 USB to UART");
  const snake::PortInfo openrb = usb_port("/dev/ttyACM0", "2f5d:2202", "OpenRB-150");
  snake::PortInfo uart;
  uart.path = "/dev/ttyS0";
  uart.description = "ttyS0";
  const auto lines = snake::format_port_list({u2d2, ft232r, ftx, cp2102, openrb, uart}, sys.root());
  REQUIRE(lines.size() == 7);
  CHECK(lines[0] ==
        "/dev/ttyUSB0  U2D2 (Dynamixel adapter) -- U2D2  [usb 0403:6014, FTDI, serial FT4TCRKE, "
        "latency timer 16 ms]");
  // The warning names the fake tree's file: the timer was read there.
  CHECK(lines[1] ==
        "  warning: USB latency timer of ttyUSB0 is 16 ms (caps the loop near 60 Hz); "
        "fix: echo 1 | sudo tee " +
            sys.root() + "/bus/usb-serial/devices/ttyUSB0/latency_timer");
  // An FTDI chip without the sysfs file: its timer is unknown, not absent.
  CHECK(lines[2] ==
        "/dev/ttyUSB1  FTDI FT232R: usable for Dynamixel with a half-duplex converter -- FT232R "
        "USB UART  [usb 0403:6001, latency timer: unknown]");
  // At 1 ms there is nothing to fix.
  CHECK(lines[3] ==
        "/dev/ttyUSB2  FTDI FT-X: usable for Dynamixel with a half-duplex converter -- FT230X "
        "Basic UART  [usb 0403:6015, latency timer 1 ms]");
  // Not an adapter: listed, unmarked, and no timer line for a chip that has none.
  CHECK(lines[4] == "/dev/ttyUSB3  CP2102 USB to UART  [usb 10c4:ea60]");
  CHECK(lines[5] ==
        "/dev/ttyACM0  ROBOTIS OpenRB-150 (Dynamixel controller board): a USB-to-Dynamixel "
        "bridge only with pass-through firmware -- OpenRB-150  [usb 2f5d:2202]");
  CHECK(lines[6] == "/dev/ttyS0    ttyS0");
}

TEST_CASE("A timer list_ports read is the one printed, over the sysfs tree", "[serial][adapters]") {
  const FakeTree sys;
  sys.timer("ttyUSB0", "16\n");
  snake::PortInfo u2d2 = usb_port("/dev/ttyUSB0", "0403:6014", "U2D2");
  u2d2.latency_timer_ms = 1;  // read when listed; the tree's 16 is not asked for
  const auto lines = snake::format_port_list({u2d2}, sys.root());
  REQUIRE(lines.size() == 1);
  CHECK_THAT(lines[0], Catch::EndsWith("[usb 0403:6014, latency timer 1 ms]"));
}
