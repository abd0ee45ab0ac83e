#include "snake/serial/termios_transport.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <fcntl.h>
#include <grp.h>
#include <poll.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "../temp_dir.hpp"
#include "snake/serial/open_transport.hpp"
#include "snake/serial/serial_port_transport.hpp"

namespace Catch {
template <>
struct StringMaker<snake::TransportStatus> {
  static std::string convert(snake::TransportStatus s) {
    switch (s) {
      case snake::TransportStatus::Ok:
        return "Ok";
      case snake::TransportStatus::Timeout:
        return "Timeout";
      case snake::TransportStatus::Disconnected:
        return "Disconnected";
      case snake::TransportStatus::Error:
        return "Error";
    }
    return "?";
  }
};
}  // namespace Catch

namespace {

using snake::OpenErrorKind;
using snake::TermiosTransport;
using snake::TransportKind;
using snake::TransportStatus;
using snake::test::TempDir;
using Bytes = std::vector<std::uint8_t>;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr int kBaud = 1'000'000;

/// A pseudo-terminal pair: the test plays the servos on the master side, the transport under test
/// opens the slave, as with the servo emulator.
class PtyPair {
 public:
  PtyPair() {
    master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
    REQUIRE(master_ >= 0);
    REQUIRE(::grantpt(master_) == 0);
    REQUIRE(::unlockpt(master_) == 0);
    std::array<char, 128> name{};
    REQUIRE(::ptsname_r(master_, name.data(), name.size()) == 0);
    slave_path_ = name.data();
    REQUIRE(::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK) == 0);
  }
  ~PtyPair() { close_master(); }
  PtyPair(const PtyPair&) = delete;
  PtyPair& operator=(const PtyPair&) = delete;

  const std::string& slave_path() const { return slave_path_; }

  void close_master() {
    if (master_ >= 0) ::close(master_);
    master_ = -1;
  }

  void write_master(const Bytes& bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(master_, bytes.data() + done, bytes.size() - done);
      if (n > 0) {
        done += static_cast<std::size_t>(n);
      } else {
        pollfd pfd{master_, POLLOUT, 0};
        REQUIRE(::poll(&pfd, 1, 1000) == 1);
      }
    }
  }

  /// Reads from the master until `count` bytes came or `limit` passed.
  Bytes read_master(std::size_t count, std::chrono::milliseconds limit = 2000ms) {
    Bytes out;
    const auto deadline = Clock::now() + limit;
    while (out.size() < count && Clock::now() < deadline) {
      pollfd pfd{master_, POLLIN, 0};
      if (::poll(&pfd, 1, 10) != 1) continue;
      std::array<std::uint8_t, 512> buf{};
      const ssize_t n = ::read(master_, buf.data(), buf.size());
      if (n > 0) out.insert(out.end(), buf.begin(), buf.begin() + n);
    }
    return out;
  }

 private:
  int master_ = -1;
  std::string slave_path_;
};

/// A fresh directory under the system temp directory, removed afterwards.

std::unique_ptr<TermiosTransport> open_termios(const std::string& path, int baud = kBaud) {
  auto result = TermiosTransport::open(path, baud);
  INFO(result.error.message);
  REQUIRE(result);
  return std::move(result.transport);
}

/// Reads through `t` until `count` bytes came or `limit` passed.
Bytes read_all(snake::Transport& t, std::size_t count, std::chrono::milliseconds limit = 2000ms) {
  Bytes out;
  const auto deadline = Clock::now() + limit;
  while (out.size() < count && Clock::now() < deadline) {
    std::array<std::uint8_t, 512> buf{};
    std::size_t got = 0;
    const TransportStatus s = t.read(buf, 10ms, got);
    REQUIRE((s == TransportStatus::Ok || s == TransportStatus::Timeout));
    out.insert(out.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(got));
  }
  return out;
}

Bytes all_byte_values() {
  Bytes b(256);
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = static_cast<std::uint8_t>(i);
  return b;
}

const Bytes kPing{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x03, 0x00, 0x01, 0x19, 0x4E};

/// Runs `child` in a forked process and returns its exit status (or -1 when it did not exit).
template <class F>
int in_child_process(F child) {
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) ::_exit(child());
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Runs `f` in a child process as user and group nobody; returns its exit status.
template <class F>
int as_nobody(F f) {
  return in_child_process([&f] {
    if (::setgroups(0, nullptr) != 0 || ::setresgid(65534, 65534, 65534) != 0 ||
        ::setresuid(65534, 65534, 65534) != 0) {
      return 10;
    }
    return f();
  });
}

}  // namespace

TEST_CASE("Bytes written to a pty slave arrive at the master", "[serial]") {
  PtyPair pty;
  auto t = open_termios(pty.slave_path());
  REQUIRE(t->write(kPing) == TransportStatus::Ok);
  CHECK(pty.read_master(kPing.size()) == kPing);
}

TEST_CASE("Bytes written to the pty master are read back from the slave without echo", "[serial]") {
  PtyPair pty;
  auto t = open_termios(pty.slave_path());
  pty.write_master(kPing);
  CHECK(read_all(*t, kPing.size()) == kPing);
  // Raw mode: nothing was echoed back towards the servos.
  CHECK(pty.read_master(1, 50ms).empty());
}

TEST_CASE("All 256 byte values pass through unchanged in both directions", "[serial]") {
  // Catches any leftover cooked-mode processing: CR/LF translation, XON/XOFF, Ctrl-C, EOF, parity.
  PtyPair pty;
  auto t = open_termios(pty.slave_path());
  const Bytes bytes = all_byte_values();
  REQUIRE(t->write(bytes) == TransportStatus::Ok);
  CHECK(pty.read_master(bytes.size()) == bytes);
  pty.write_master(bytes);
  CHECK(read_all(*t, bytes.size()) == bytes);
}

TEST_CASE("A read returns what has arrived without waiting to fill the buffer", "[serial]") {
  PtyPair pty;
  auto t = open_termios(pty.slave_path());
  pty.write_master({0x01, 0x02, 0x03});
  std::array<std::uint8_t, 64> buf{};
  std::size_t got = 0;
  // A long timeout that must not be used up: the read returns as soon as bytes are there.
  const auto start = Clock::now();
  REQUIRE(t->read(buf, 10s, got) == TransportStatus::Ok);
  CHECK(got >= 1);
  CHECK(got <= 3);
  CHECK(Clock::now() - start < 5s);
}

TEST_CASE("A read with no data times out after its timeout with nothing received", "[serial]") {
  PtyPair pty;
  auto t = open_termios(pty.slave_path());
  std::array<std::uint8_t, 16> buf{};
  std::size_t got = 99;
  const auto start = Clock::now();
  const TransportStatus s = t->read(buf, 2ms, got);
  const auto elapsed = Clock::now() - start;
  CHECK(s == TransportStatus::Timeout);
  CHECK(got == 0);
  CHECK(elapsed >= 2ms);
}

TEST_CASE("A zero timeout read polls once and returns", "[serial]") {
  PtyPair pty;
  auto t = open_termios(pty.slave_path());
  std::array<std::uint8_t, 16> buf{};
  std::size_t got = 99;
  CHECK(t->read(buf, 0us, got) == TransportStatus::Timeout);
  CHECK(got == 0);
}

TEST_CASE(
    "Closing the master makes the next read report Disconnected and later calls return at once",
    "[serial]") {
  PtyPair pty;
  auto t = open_termios(pty.slave_path());
  REQUIRE(t->connected());
  pty.close_master();

  std::array<std::uint8_t, 16> buf{};
  std::size_t got = 99;
  CHECK(t->read(buf, 1s, got) == TransportStatus::Disconnected);
  CHECK(got == 0);
  CHECK_FALSE(t->connected());
  CHECK_FALSE(t->last_error().empty());

  // No spinning on a dead device: later calls come back at once, whatever their timeout.
  const auto start = Clock::now();
  for (int i = 0; i < 1000; ++i) {
    REQUIRE(t->read(buf, 30s, got) == TransportStatus::Disconnected);
    REQUIRE(t->write(kPing) == TransportStatus::Disconnected);
    t->discard_input();
  }
  CHECK(Clock::now() - start < 10s);
}

TEST_CASE("Closing the master makes the next write report Disconnected", "[serial]") {
  PtyPair pty;
  auto t = open_termios(pty.slave_path());
  pty.close_master();
  CHECK(t->write(kPing) == TransportStatus::Disconnected);
  CHECK_FALSE(t->connected());
  std::array<std::uint8_t, 16> buf{};
  std::size_t got = 99;
  CHECK(t->read(buf, 30s, got) == TransportStatus::Disconnected);
  CHECK(got == 0);
}

TEST_CASE("A second TermiosTransport on the same path is refused as in use", "[serial]") {
  PtyPair pty;
  auto first = open_termios(pty.slave_path());
  const auto second = TermiosTransport::open(pty.slave_path(), kBaud);
  REQUIRE_FALSE(second);
  CHECK(second.transport == nullptr);
  CHECK(second.error.kind == OpenErrorKind::InUse);
  CHECK_THAT(second.error.message,
             Catch::Contains(pty.slave_path() + " is in use by another program"));
  // The first one keeps working.
  REQUIRE(first->write(kPing) == TransportStatus::Ok);
  CHECK(pty.read_master(kPing.size()) == kPing);
}

TEST_CASE("Another process is refused the port while this one holds it", "[serial]") {
  PtyPair pty;
  auto held = open_termios(pty.slave_path());
  const std::string path = pty.slave_path();
  const int status = in_child_process([&path] {
    const auto r = snake::open_transport(path, kBaud);
    if (r) return 1;
    if (r.error.kind != OpenErrorKind::InUse) return 2;
    if (r.error.message.find("is in use by another program") == std::string::npos) return 3;
    // Root passes TIOCEXCL; only the lock can have refused it.
    if (::geteuid() == 0 && r.error.message.find("(lock held)") == std::string::npos) return 4;
    return 0;
  });
  CHECK(status == 0);
}

TEST_CASE("Programs that ignore the lock are kept out by exclusive mode until the transport closes",
          "[serial]") {
  PtyPair pty;
  REQUIRE(::chmod(pty.slave_path().c_str(), 0666) == 0);
  const std::string path = pty.slave_path();
  // A plain open(2) by an unprivileged process, like a terminal program that knows nothing of
  // flock. Root ignores exclusive mode, so as root the open runs as user nobody; any other user
  // is unprivileged already and opens its own pty from a child process.
  const auto plain_open = [&path] {
    const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (fd >= 0) {
      ::close(fd);
      return 0;
    }
    return errno == EBUSY ? 1 : 11;
  };
  const auto open_unprivileged = [&plain_open] {
    return ::geteuid() == 0 ? as_nobody(plain_open) : in_child_process(plain_open);
  };
  {
    auto held = open_termios(path);
    CHECK(open_unprivileged() == 1);
  }
  // The exclusive flag belongs to the pty, which outlives our fd: it must have been cleared.
  CHECK(open_unprivileged() == 0);
}

namespace {

/// A group other than root's for the permission hint when run as root: dialout where it exists.
const group* device_group_for_test() {
  if (const group* dialout = ::getgrnam("dialout")) return dialout;
  ::setgrent();
  const group* found = nullptr;
  while (const group* g = ::getgrent()) {
    if (g->gr_gid != 0) {
      found = g;
      break;
    }
  }
  ::endgrent();
  return found;
}

}  // namespace

TEST_CASE("Permission denied on a device tells the operator which group to join", "[serial]") {
  // A stand-in for /dev/ttyUSB0; the open fails before its type matters.
  TempDir dir;
  REQUIRE(::chmod(dir.path.c_str(), 0755) == 0);
  const std::string device = (dir.path / "ttyUSB0").string();
  {
    std::FILE* f = std::fopen(device.c_str(), "w");
    REQUIRE(f != nullptr);
    std::fclose(f);
  }
  const auto hint = [&device](const std::string& group_name) {
    return "permission denied opening " + device + ": add yourself to the " + group_name +
           " group: sudo usermod -aG " + group_name + " $USER, then log in again";
  };
  if (::geteuid() == 0) {
    // As on a real machine: root:dialout, mode 0660, tried by a user outside the group.
    const group* g = device_group_for_test();
    REQUIRE(g != nullptr);
    const std::string group_name = g->gr_name;
    REQUIRE(::chown(device.c_str(), 0, g->gr_gid) == 0);
    REQUIRE(::chmod(device.c_str(), 0660) == 0);
    const std::string expected = hint(group_name);
    const int status = as_nobody([&device, &expected] {
      const auto r = TermiosTransport::open(device, kBaud);
      if (r || r.error.kind != OpenErrorKind::PermissionDenied) return 1;
      return r.error.message == expected ? 0 : 2;
    });
    CHECK(status == 0);
  } else {
    // Unprivileged: a file of our own that nobody may open; the hint names its group.
    REQUIRE(::chmod(device.c_str(), 0000) == 0);
    struct stat st {};
    REQUIRE(::stat(device.c_str(), &st) == 0);
    const group* g = st.st_gid == 0 ? nullptr : ::getgrgid(st.st_gid);
    const std::string group_name = g != nullptr ? g->gr_name : "dialout";
    const auto r = TermiosTransport::open(device, kBaud);
    REQUIRE_FALSE(r);
    CHECK(r.error.kind == OpenErrorKind::PermissionDenied);
    CHECK(r.error.message == hint(group_name));
  }
}

TEST_CASE("Permission denied on another user's pty says so instead of naming a group", "[serial]") {
  PtyPair pty;
  const std::string path = pty.slave_path();
  // Root opens anything: the open runs as user nobody. Others are refused their own pty once
  // its mode forbids them, which takes the same path through the error handling.
  REQUIRE(::chmod(path.c_str(), ::geteuid() == 0 ? 0600 : 0000) == 0);
  const auto try_open = [&path] {
    const auto r = snake::open_transport(path, kBaud);
    if (r || r.error.kind != OpenErrorKind::PermissionDenied) return 1;
    return r.error.message.find("belongs to another user") != std::string::npos ? 0 : 2;
  };
  CHECK((::geteuid() == 0 ? as_nobody(try_open) : try_open()) == 0);
}

TEST_CASE("The port can be opened again once the transport is destroyed", "[serial]") {
  PtyPair pty;
  open_termios(pty.slave_path()).reset();
  auto again = open_termios(pty.slave_path());
  REQUIRE(again->write(kPing) == TransportStatus::Ok);
  CHECK(pty.read_master(kPing.size()) == kPing);
}

TEST_CASE("discard_input drops bytes that already arrived", "[serial]") {
  PtyPair pty;
  auto t = open_termios(pty.slave_path());
  pty.write_master({0xAA, 0xBB, 0xCC});
  // Make sure the stale bytes really are on the slave side before they are discarded.
  std::array<std::uint8_t, 1> one{};
  std::size_t got = 0;
  REQUIRE(t->read(one, 2s, got) == TransportStatus::Ok);
  t->discard_input();
  std::array<std::uint8_t, 16> buf{};
  CHECK(t->read(buf, 20ms, got) == TransportStatus::Timeout);
  CHECK(got == 0);
  pty.write_master(kPing);
  CHECK(read_all(*t, kPing.size()) == kPing);
}

TEST_CASE("Every Dynamixel baud rate is accepted on a pseudo-terminal", "[serial]") {
  const int baud =
      GENERATE(9600, 57600, 115200, 1'000'000, 2'000'000, 3'000'000, 4'000'000, 4'500'000);
  PtyPair pty;
  auto t = open_termios(pty.slave_path(), baud);
  CHECK(t->baud() == baud);
  CHECK(t->describe() == pty.slave_path() + " at " + std::to_string(baud) + " baud");
}

TEST_CASE("A non-positive baud rate is refused", "[serial]") {
  PtyPair pty;
  const auto r = TermiosTransport::open(pty.slave_path(), 0);
  REQUIRE_FALSE(r);
  CHECK(r.error.kind == OpenErrorKind::BadSetting);
}

TEST_CASE("A regular file is refused as not a serial port", "[serial]") {
  TempDir dir;
  const std::string file = (dir.path / "not-a-tty").string();
  {
    std::FILE* f = std::fopen(file.c_str(), "w");
    REQUIRE(f != nullptr);
    std::fclose(f);
  }
  const auto r = snake::open_transport(file, kBaud);
  REQUIRE_FALSE(r);
  CHECK(r.error.kind == OpenErrorKind::NotSerial);
  CHECK_THAT(r.error.message, Catch::Contains("not a serial port"));
}

TEST_CASE("open_transport picks termios for a pseudo-terminal", "[serial]") {
  PtyPair pty;
  CHECK(snake::choose_transport_kind(pty.slave_path()) == TransportKind::Termios);
  auto r = snake::open_transport(pty.slave_path(), kBaud);
  INFO(r.error.message);
  REQUIRE(r);
  CHECK(r.kind == TransportKind::Termios);
  CHECK(r.error.kind == OpenErrorKind::None);
  CHECK(r.transport->describe() == pty.slave_path() + " at 1000000 baud");
  CHECK(r.transport->baud() == kBaud);
  REQUIRE(r.transport->write(kPing) == TransportStatus::Ok);
  CHECK(pty.read_master(kPing.size()) == kPing);
}

TEST_CASE("open_transport reports a missing path with the list-ports hint", "[serial]") {
  TempDir dir;
  const std::string missing = (dir.path / "ttyUSB9").string();
  CHECK(snake::choose_transport_kind(missing) == TransportKind::None);
  const auto r = snake::open_transport(missing, kBaud);
  REQUIRE_FALSE(r);
  CHECK(r.error.kind == OpenErrorKind::NotFound);
  CHECK(r.error.message ==
        missing + " does not exist; snake-console --list-ports lists the serial ports");
}

TEST_CASE("open_transport on a dangling symlink names the missing target", "[serial]") {
  TempDir dir;
  const auto link = dir.path / "snake-emu";
  std::filesystem::create_symlink("/dev/pts/999999", link);
  const auto r = snake::open_transport(link.string(), kBaud);
  REQUIRE_FALSE(r);
  CHECK(r.error.kind == OpenErrorKind::NotFound);
  CHECK(r.error.message == link.string() +
                               " does not exist (it links to /dev/pts/999999, which is gone); "
                               "snake-console --list-ports lists the serial ports");
}

TEST_CASE("A symlink to the pty slave works like the slave itself", "[serial]") {
  PtyPair pty;
  TempDir dir;
  const auto link = dir.path / "snake-emu";
  std::filesystem::create_symlink(pty.slave_path(), link);
  auto r = snake::open_transport(link.string(), kBaud);
  INFO(r.error.message);
  REQUIRE(r);
  CHECK(r.kind == TransportKind::Termios);
  CHECK(r.transport->describe() == link.string() + " at 1000000 baud");
  REQUIRE(r.transport->write(kPing) == TransportStatus::Ok);
  CHECK(pty.read_master(kPing.size()) == kPing);
  pty.write_master(kPing);
  CHECK(read_all(*r.transport, kPing.size()) == kPing);
  // The lock is on the device, not on the name: the slave path itself is refused now.
  const auto direct = TermiosTransport::open(pty.slave_path(), kBaud);
  CHECK(direct.error.kind == OpenErrorKind::InUse);
}

TEST_CASE("A pty that reappears behind the same symlink can be opened again", "[serial]") {
  // The emulator restarted with the same --link: the old pty is gone, a new one sits behind the
  // same name, and the bus simply calls open_transport again.
  TempDir dir;
  const auto link = dir.path / "snake-emu";
  auto first_pty = std::make_unique<PtyPair>();
  std::filesystem::create_symlink(first_pty->slave_path(), link);
  auto first = snake::open_transport(link.string(), kBaud);
  REQUIRE(first);
  first_pty.reset();
  std::array<std::uint8_t, 16> buf{};
  std::size_t got = 0;
  REQUIRE(first.transport->read(buf, 1s, got) == TransportStatus::Disconnected);

  // (Unless another program got the same pty number in the meantime.)
  if (!std::filesystem::exists(link)) {
    const auto while_gone = snake::open_transport(link.string(), kBaud);
    CHECK(while_gone.error.kind == OpenErrorKind::NotFound);
  }

  PtyPair second_pty;
  const auto staging = dir.path / "snake-emu.new";
  std::filesystem::create_symlink(second_pty.slave_path(), staging);
  std::filesystem::rename(staging, link);  // atomic, as an emulator should replace its link

  // The old transport is still alive (not yet dropped by the bus) and must not be in the way.
  auto second = snake::open_transport(link.string(), kBaud);
  INFO(second.error.message);
  REQUIRE(second);
  REQUIRE(second.transport->write(kPing) == TransportStatus::Ok);
  CHECK(second_pty.read_master(kPing.size()) == kPing);
}

TEST_CASE("SerialPortTransport refuses a pseudo-terminal with a clear message", "[serial]") {
  PtyPair pty;
  const auto r = snake::SerialPortTransport::open(pty.slave_path(), kBaud);
  REQUIRE_FALSE(r);
  CHECK(r.error.kind == OpenErrorKind::NotSerial);
  CHECK_THAT(r.error.message, Catch::Contains(pty.slave_path()));
  // Nothing is left locked behind.
  auto t = open_termios(pty.slave_path());
  CHECK(t->connected());
}
