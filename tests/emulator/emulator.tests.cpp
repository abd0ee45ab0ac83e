// The real Dynamixel path end to end: snake-servo-sim on a pseudo-terminal, the console's
// DynamixelBus over open_transport and the steady clock, built as snake-console builds it. Real
// time, so the checks count cycles and allow generous margins; they never bound wall time
// tightly.

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <signal.h>
#include <sys/ioctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "emulator_process.hpp"
#include "snake/bus/dynamixel_bus.hpp"
#include "snake/bus/protocol.hpp"
#include "snake/bus/status_parser.hpp"
#include "snake/config/robot_loader.hpp"
#include "snake/serial/open_transport.hpp"

using namespace snake;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using Clock = std::chrono::steady_clock;

namespace {

constexpr auto kPeriod = std::chrono::milliseconds(10);  // 100 Hz, the console's default rate
/// A reading this recent counts as fresh: 200 ticks, so a loaded machine's stall cannot fail it
/// while a servo that stopped updating still does.
constexpr double kFreshS = 2.0;

RobotModel snake16() {
  Loaded<RobotModel> loaded =
      load_robot_file(std::string(SNAKE_SOURCE_DIR) + "/robots/snake16.toml");
  REQUIRE(loaded.ok());
  return *loaded.value;
}

/// snake-servo-sim with `args`, its link up.
struct Emulator : testing::EmulatorProcess {
  explicit Emulator(const std::vector<std::string>& args = {})
      : EmulatorProcess(SNAKE_SERVO_SIM, args) {
    INFO(error());
    REQUIRE(ok());
  }
};

/// A console's side: the bus exactly as snake-console's make_bus() builds it for --port, and
/// the same clock for the timestamps it is given.
class Console {
 public:
  explicit Console(const std::string& port) : robot_(snake16()), start_(Clock::now()) {
    const int baud = robot_.baud;
    const auto start = start_;
    bus_ = std::make_unique<DynamixelBus>(
        robot_,
        [port, baud](std::string& error) -> std::unique_ptr<Transport> {
          OpenResult<Transport> opened = open_transport(port, baud);
          if (!opened) error = opened.error.message;
          return std::move(opened.transport);
        },
        [start] { return std::chrono::duration<double>(Clock::now() - start).count(); },
        relaxed_timing());
  }

  /// A generous reply margin: these tests check what the bus does, and a test machine busy with
  /// other tests can deliver a reply a few milliseconds late (the benchmark measures timing).
  static DynamixelBusOptions relaxed_timing() {
    DynamixelBusOptions options;
    options.reply_margin_s = 0.02;
    return options;
  }

  DynamixelBus& bus() { return *bus_; }
  double now_s() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  const ServoFeedback& feedback(std::size_t module) const { return bus_->feedback()[module]; }

  /// One 100 Hz tick as the console's loop does it: wait for the tick, read, then write.
  BusResult tick(const std::vector<double>* goals = nullptr) {
    next_tick_ = std::max(next_tick_ + kPeriod, Clock::now());
    std::this_thread::sleep_until(next_tick_);
    BusResult read = bus_->read_feedback(now_s());
    if (goals != nullptr && read.status != BusStatus::Fault) {
      const BusResult written = bus_->write_goals(*goals);
      if (written.status == BusStatus::Fault) return written;
    }
    return read;
  }

 private:
  RobotModel robot_;
  Clock::time_point start_;
  Clock::time_point next_tick_ = Clock::now();
  std::unique_ptr<DynamixelBus> bus_;
};

std::string findings(const ScanReport& report) {
  std::string all;
  for (const auto& f : report.findings) all += f.message + "\n";
  return all;
}

bool has_overheating(const ServoFeedback& f) {
  return (f.hardware_error & static_cast<std::uint8_t>(dxl2::HardwareError::Overheating)) != 0;
}

}  // namespace

TEST_CASE("The emulator links a pseudo-terminal and names its servos", "[emulator]") {
  Emulator sim;
  CHECK_THAT(sim.link_target(), StartsWith("/dev/pts/"));
  REQUIRE(sim.wait_for_output("\n"));
  CHECK_THAT(sim.output(), StartsWith("snake-servo-sim: 16 servos (ids 1-16, xm430-w350) at "
                                      "1000000 baud on /dev/pts/") &&
                               Contains(", linked at " + sim.link()));
}

TEST_CASE("The emulator removes its link and exits 0 on SIGTERM", "[emulator]") {
  Emulator sim;
  CHECK(sim.stop() == 0);
  CHECK_FALSE(sim.link_exists());
  CHECK_THAT(sim.output(), Contains("snake-servo-sim: stopped after"));
}

TEST_CASE("A scan over the emulator finds 16 of 16 servos", "[emulator]") {
  Emulator sim;
  Console console(sim.link());
  const ScanReport report = console.bus().open();
  INFO(findings(report));
  CHECK(report.servos_found == 16);
  CHECK(report.all_found());
  CHECK_THAT(findings(report), Contains("found 16 of 16 servos on " + sim.link()));
  CHECK(console.bus().using_fast_sync_read());
  CHECK(console.bus().health().connected);
}

TEST_CASE("Goals written to the emulator come back as positions within a degree", "[emulator]") {
  Emulator sim;
  Console console(sim.link());
  REQUIRE(console.bus().open().all_found());
  REQUIRE(console.bus().configure().ok());
  REQUIRE(console.bus().set_torque(true).ok());
  std::vector<double> goals;
  for (std::size_t n = 0; n < 16; ++n)
    goals.push_back((n % 2 == 0 ? 1.0 : -1.0) * (10.0 + static_cast<double>(n)));
  int complete = 0;
  for (int tick = 0; tick < 100; ++tick) complete += console.tick(&goals).ok() ? 1 : 0;
  console.tick();
  // A loaded machine may make the odd reply late; most cycles must be complete.
  CHECK(complete >= 50);
  for (std::size_t n = 0; n < 16; ++n) {
    INFO("module " << n);
    CHECK(console.feedback(n).last_ok_s > console.now_s() - kFreshS);
    CHECK_THAT(console.feedback(n).position_deg, Catch::Matchers::WithinAbs(goals[n], 1.0));
  }
  CHECK(console.feedback(0).voltage_v == Approx(12.0).margin(0.2));
}

TEST_CASE("The SYNC_WRITE log has each goal write with its receive time and goals", "[emulator]") {
  // The stop-latency benchmark's clock: CLOCK_MONOTONIC nanoseconds when the packet arrived.
  const std::string log = std::filesystem::temp_directory_path() /
                          ("snake-sync-log-" + std::to_string(::getpid()) + ".log");
  Emulator sim({"--log-sync-writes", log});
  Console console(sim.link());
  REQUIRE(console.bus().open().all_found());
  const std::vector<double> first(16, 10.0);
  const std::vector<double> second(16, -20.0);
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  const long long before_ns = ts.tv_sec * 1'000'000'000LL + ts.tv_nsec;
  REQUIRE(console.bus().write_goals(first).ok());
  REQUIRE(console.bus().write_goals(second).ok());
  REQUIRE(console.bus().write_goals(second).ok());
  // Reads are not logged: only Goal Position SYNC_WRITEs.
  console.bus().read_feedback(console.now_s());
  std::vector<std::vector<long long>> lines;
  const auto give_up = Clock::now() + std::chrono::seconds(10);
  while (lines.size() < 3 && Clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    lines.clear();
    std::ifstream in(log);
    for (std::string line; std::getline(in, line);) {
      std::istringstream words(line);
      std::vector<long long> values;
      for (long long v; words >> v;) values.push_back(v);
      lines.push_back(values);
    }
  }
  sim.stop();
  std::filesystem::remove(log);
  REQUIRE(lines.size() == 3);
  for (const auto& l : lines) REQUIRE(l.size() == 17);
  CHECK(lines[0][0] >= before_ns);
  CHECK(lines[1][0] >= lines[0][0]);
  CHECK(lines[2][0] >= lines[1][0]);
  // The goals in ticks: +10 and -20 degrees about the centre (2048), whatever each module's
  // direction, and the same goals give the same line.
  for (std::size_t n = 1; n <= 16; ++n) {
    CHECK(std::abs(lines[0][n] - 2048) == Approx(10.0 * 4096 / 360).margin(1.0));
    CHECK(std::abs(lines[1][n] - 2048) == Approx(20.0 * 4096 / 360).margin(1.0));
    CHECK(lines[2][n] == lines[1][n]);
  }
}

TEST_CASE("A silent servo is named in the scan and goes stale while the others update",
          "[emulator]") {
  Emulator sim({"--silent", "9"});
  Console console(sim.link());
  const ScanReport report = console.bus().open();
  CHECK(report.servos_found == 15);
  CHECK_THAT(findings(report), Contains("servo id 9 (module 8) did not answer"));
  int partial = 0;
  std::vector<int> fresh(16, 0);
  for (int tick = 0; tick < 50; ++tick) {
    partial += console.tick().status == BusStatus::Partial ? 1 : 0;
    for (std::size_t n = 0; n < 16; ++n) fresh[n] += console.feedback(n).stale ? 0 : 1;
  }
  CHECK(partial == 50);
  const ServoFeedback& silent = console.feedback(8);
  CHECK(silent.stale);
  CHECK_FALSE(silent.ever_read);
  CHECK(silent.timeouts >= 50);
  for (std::size_t n = 0; n < 16; ++n) {
    if (n == 8) continue;
    INFO("module " << n);
    CHECK(fresh[n] >= 25);
    CHECK(console.feedback(n).last_ok_s > console.now_s() - kFreshS);
  }
}

TEST_CASE("Corrupted replies are counted while feedback keeps arriving", "[emulator]") {
  Emulator sim({"--corrupt", "0.2", "--seed", "3"});
  Console console(sim.link());
  console.bus().open();
  std::size_t fresh = 0;
  for (int tick = 0; tick < 100; ++tick) {
    REQUIRE(console.tick().status != BusStatus::Fault);
    for (std::size_t n = 0; n < 16; ++n) {
      const ServoFeedback& f = console.feedback(n);
      if (f.stale) continue;
      ++fresh;
      CHECK(std::abs(f.position_deg) < 10.0);  // the emulator's seeded start pose, never garbage
    }
  }
  CHECK(console.bus().health().crc_errors >= 10);
  CHECK(fresh >= 100 * 16 / 2);
  for (std::size_t n = 0; n < 16; ++n) CHECK(console.feedback(n).ever_read);
}

TEST_CASE("An overheating servo raises its alert within a cycle and reboot clears it once cool",
          "[emulator]") {
  Emulator sim({"--overheat", "6"});
  Console console(sim.link());
  REQUIRE(console.bus().open().all_found());
  REQUIRE(console.bus().configure().ok());
  // Forced heating takes the servo past its 80 C limit in a little over 2 s.
  const double give_up = console.now_s() + 6.0;
  while (!console.feedback(5).alert && console.now_s() < give_up) console.tick();
  const ServoFeedback& hot = console.feedback(5);
  REQUIRE(hot.alert);
  // Decoded in the cycle that saw the alert unless that extra read was lost.
  for (int tick = 0; tick < 5 && !has_overheating(hot); ++tick) console.tick();
  CHECK(has_overheating(hot));
  // Temperature is a slow item of the compact feedback: a new Alert brings it in the next cycle.
  for (int tick = 0; tick < 5 && hot.temperature_c <= 80.0; ++tick) console.tick();
  CHECK(hot.temperature_c > 80.0);
  for (std::size_t n = 0; n < 16; ++n) {
    if (n != 5) CHECK_FALSE(console.feedback(n).alert);
  }

  // As the firmware does: a servo rebooted while still too hot latches the error again.
  const BusResult hot_reboot = console.bus().reboot(5);
  INFO(hot_reboot.message);
  REQUIRE(hot_reboot.ok());
  console.tick();
  CHECK(console.feedback(5).alert);

  // Cooling with a 300 s time constant takes it under the limit within about 10 s.
  const double cool_by = console.now_s() + 20.0;
  while (console.feedback(5).temperature_c > 80.0 && console.now_s() < cool_by) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    console.tick();
  }
  REQUIRE(console.feedback(5).temperature_c <= 80.0);
  const BusResult rebooted = console.bus().reboot(5);
  INFO(rebooted.message);
  REQUIRE(rebooted.ok());
  console.tick();
  for (int tick = 0; tick < 5 && console.feedback(5).stale; ++tick) console.tick();
  CHECK_FALSE(console.feedback(5).alert);
  CHECK(console.feedback(5).hardware_error == 0);
  CHECK_FALSE(console.feedback(5).stale);
}

TEST_CASE("An unplugged adapter is a fault within a cycle and the bus reconnects when it is back",
          "[emulator]") {
  // Unplugged 3 s after start, well after the scan (about 0.2 s on an idle machine: the margin is
  // for a loaded one and the sanitizer build); back 1 s later.
  Emulator sim({"--unplug-after", "3", "--unplug-for", "1"});
  Console console(sim.link());
  REQUIRE(console.bus().open().all_found());

  // The emulator closes the pseudo-terminal and then removes the link: the bus must see the
  // fault no later than the cycle after the link is seen gone.
  int fault_at = -1;
  int gone_at = -1;
  const double give_up = console.now_s() + 10.0;
  for (int tick = 0; fault_at < 0 && console.now_s() < give_up; ++tick) {
    if (console.tick().status == BusStatus::Fault) fault_at = tick;
    if (gone_at < 0 && !sim.link_exists()) gone_at = tick;
  }
  REQUIRE(fault_at >= 0);
  INFO("fault at tick " << fault_at << ", link seen gone after tick " << gone_at);
  CHECK(fault_at > 20);  // the scan and the first cycles ran before the unplug
  CHECK((gone_at < 0 || fault_at - gone_at <= 1));
  CHECK_FALSE(console.bus().health().connected);
  for (std::size_t n = 0; n < 16; ++n) CHECK(console.feedback(n).stale);
  CHECK(sim.wait_for_output("adapter unplugged"));

  // While unplugged every call fails at once: nothing blocks, so the loop keeps its rate.
  const auto before = Clock::now();
  for (int i = 0; i < 10; ++i)
    CHECK(console.bus().read_feedback(console.now_s()).status == BusStatus::Fault);
  CHECK(Clock::now() - before < std::chrono::seconds(2));

  bool back = false;
  const double reconnect_by = console.now_s() + 6.0;
  while (!back && console.now_s() < reconnect_by) {
    back = console.bus().try_reconnect(console.now_s());
    if (!back) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  REQUIRE(back);
  CHECK(sim.output().find("adapter re-plugged") != std::string::npos);
  CHECK(console.bus().health().reconnects == 1);
  const double reconnected_s = console.now_s();
  int ok = 0;
  for (int tick = 0; tick < 20; ++tick) ok += console.tick().ok() ? 1 : 0;
  CHECK(ok >= 10);
  for (std::size_t n = 0; n < 16; ++n) CHECK(console.feedback(n).last_ok_s > reconnected_s);
}

TEST_CASE("A second console on the same link is refused while the first is open", "[emulator]") {
  Emulator sim;
  Console console(sim.link());
  REQUIRE(console.bus().open().all_found());
  OpenResult<Transport> second = open_transport(sim.link(), 1000000);
  CHECK_FALSE(second);
  CHECK(second.error.kind == OpenErrorKind::InUse);
  CHECK_THAT(second.error.message, Contains(sim.link() + " is in use by another program"));
  console.bus().close();
  OpenResult<Transport> after = open_transport(sim.link(), 1000000);
  CHECK(after);
}

TEST_CASE("A console killed while holding the link does not lock out the next one", "[emulator]") {
  Emulator sim;
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    // Opened (flock and exclusive mode taken), then killed before it can release them.
    OpenResult<Transport> opened = open_transport(sim.link(), 1000000);
    if (opened) ::raise(SIGKILL);
    ::_exit(1);
  }
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  REQUIRE(WIFSIGNALED(status));

  // The emulator notices the orphaned exclusive mode and clears it. Root may open a tty in
  // exclusive mode anyway, so the mode itself is read back; others are refused (EBUSY) until it
  // is cleared.
  int exclusive = 1;
  // It looks every 0.5 s; the margin is for a loaded machine.
  const auto give_up = Clock::now() + std::chrono::seconds(10);
  while (exclusive != 0 && Clock::now() < give_up) {
    const int fd = ::open(sim.link().c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd >= 0) {
      REQUIRE(::ioctl(fd, TIOCGEXCL, &exclusive) == 0);
      ::close(fd);
    } else {
      REQUIRE(errno == EBUSY);
    }
    if (exclusive != 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  CHECK(exclusive == 0);
  CHECK_THAT(sim.output(), Contains("cleared its exclusive mode"));
  Console console(sim.link());
  CHECK(console.bus().open().all_found());
}

namespace {

/// One request to servo `id` over a raw transport and its status packet (error byte, params),
/// or nothing when no reply came within a generous second.
struct Reply {
  std::uint8_t error = 0;
  std::vector<std::uint8_t> params;
};
std::optional<Reply> request(Transport& port, const std::vector<std::uint8_t>& packet) {
  port.discard_input();
  if (port.write(packet) != TransportStatus::Ok) return std::nullopt;
  dxl2::StatusParser parser;
  std::optional<Reply> reply;
  std::array<std::uint8_t, 256> buffer{};
  const auto give_up = Clock::now() + std::chrono::seconds(1);
  while (!reply && Clock::now() < give_up) {
    std::size_t got = 0;
    if (port.read(buffer, std::chrono::milliseconds(50), got) == TransportStatus::Disconnected)
      break;
    parser.feed(std::span<const std::uint8_t>(buffer.data(), got), [&](const dxl2::PacketView& p) {
      if (p.is_status()) reply = Reply{p.error(), {p.params().begin(), p.params().end()}};
    });
  }
  return reply;
}

std::vector<std::uint8_t> write_packet(std::uint8_t id, dxl2::ControlItem item,
                                       std::uint32_t value) {
  std::vector<std::uint8_t> data;
  for (std::uint16_t b = 0; b < item.size; ++b)
    data.push_back(static_cast<std::uint8_t>(value >> (8 * b)));
  std::vector<std::uint8_t> out;
  REQUIRE(dxl2::encode_write(id, item.address, data, out));
  return out;
}

std::vector<std::uint8_t> read_packet(std::uint8_t id, dxl2::ControlItem item) {
  std::vector<std::uint8_t> out;
  dxl2::encode_read(id, item.address, item.size, out);
  return out;
}

}  // namespace

TEST_CASE("The emulator simulates the --model it is given, whatever the profile says",
          "[emulator]") {
  Emulator sim({"--model", "xl430-w250"});
  REQUIRE(sim.wait_for_output("\n"));
  CHECK_THAT(sim.output(), Contains("(ids 1-16, xl430-w250)"));
  Console console(sim.link());  // its profile says xm430-w350
  const ScanReport report = console.bus().open();
  CHECK(report.blocks_arming());
  CHECK_THAT(findings(report), Contains("is model 1060, but the robot profile says xm430-w350"));
}

TEST_CASE("An emulated servo whose bus goes quiet stops where it is until Bus Watchdog is 0",
          "[emulator]") {
  namespace xs = dxl2::xseries;
  Emulator sim;
  OpenResult<Transport> opened = open_transport(sim.link(), 1000000);
  REQUIRE(opened);
  Transport& port = *opened.transport;
  REQUIRE(request(port, write_packet(1, xs::kProfileVelocity, 20)));  // slow: 27 deg/s
  REQUIRE(request(port, write_packet(1, xs::kBusWatchdog, 5)));       // 100 ms
  REQUIRE(request(port, write_packet(1, xs::kTorqueEnable, 1)));
  REQUIRE(request(port, write_packet(1, xs::kGoalPosition, 4000)));
  // Quiet for five times the watchdog (a loaded machine may run the emulator late, never early).
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const std::optional<Reply> watchdog = request(port, read_packet(1, xs::kBusWatchdog));
  REQUIRE(watchdog);
  CHECK(watchdog->params == std::vector<std::uint8_t>{255});
  const std::optional<Reply> goal = request(port, read_packet(1, xs::kGoalPosition));
  const std::optional<Reply> present = request(port, read_packet(1, xs::kPresentPosition));
  REQUIRE(goal);
  REQUIRE(present);
  const std::int32_t goal_ticks = dxl2::decode_i32(goal->params);
  CHECK(goal_ticks < 4000);
  CHECK(std::abs(goal_ticks - dxl2::decode_i32(present->params)) <= 2);
  const std::optional<Reply> refused = request(port, write_packet(1, xs::kGoalPosition, 3000));
  REQUIRE(refused);
  CHECK(dxl2::status_error(refused->error) == dxl2::StatusError::DataRange);
  REQUIRE(request(port, write_packet(1, xs::kBusWatchdog, 0)));
  const std::optional<Reply> accepted = request(port, write_packet(1, xs::kGoalPosition, 3000));
  REQUIRE(accepted);
  CHECK(accepted->error == 0);
}

TEST_CASE("The emulator answers the servo actions: ping, LED, one servo's torque, the table read",
          "[emulator]") {
  Emulator sim;
  Console console(sim.link());
  REQUIRE(console.bus().open().all_found());
  REQUIRE(console.bus().configure().ok());
  console.tick();
  PingReply ping;
  const BusResult pinged = console.bus().ping(6, ping);
  INFO(pinged.message);
  REQUIRE(pinged.ok());
  CHECK(ping.model_number == 1020);
  CHECK(ping.round_trip_s > 0.0);
  REQUIRE(console.bus().set_led(6, true).ok());
  CHECK(console.feedback(6).led_on);
  const BusResult torque = console.bus().set_servo_torque(6, true);
  INFO(torque.message);
  REQUIRE(torque.ok());
  CHECK(console.feedback(6).torque_enabled);
  CHECK_FALSE(console.feedback(5).torque_enabled);
  std::string why;
  REQUIRE(console.bus().start_inspect(6, console.now_s(), why));
  ServoDetails d;
  std::optional<BusResult> done;
  for (int i = 0; i < 20 && !done; ++i) done = console.bus().step_inspect(console.now_s(), d);
  REQUIRE(done);
  INFO(done->message);
  REQUIRE(done->ok());
  auto value = [&](std::string_view name) {
    for (std::size_t i = 0; i < d.count; ++i) {
      if (d.values[i].name == name) return d.values[i].value;
    }
    FAIL("no " << name);
    return 0.0;
  };
  CHECK(value("ID") == 7);
  CHECK(value("LED") == 1);
  CHECK(value("Torque Enable") == 1);
  CHECK(value("Temperature Limit") == 80);
  REQUIRE(console.bus().set_servo_torque(6, false).ok());
  CHECK_FALSE(console.feedback(6).torque_enabled);
}

TEST_CASE("Servos left holding by one console are still holding for the next one",
          "[emulator][holding]") {
  // A run that ends with --end hold leaves the servos holding; the emulator keeps their state
  // between consoles, as real servos do, and its torque log shows every change.
  const std::string log = std::filesystem::temp_directory_path() /
                          ("snake-torque-log-" + std::to_string(::getpid()) + ".log");
  Emulator sim({"--log-torque", log});
  {
    Console first(sim.link());
    REQUIRE(first.bus().open().all_found());
    REQUIRE(first.bus().configure().ok());
    first.bus().read_feedback(first.now_s());
    REQUIRE(first.bus().set_torque(true).ok());
    first.bus().close();
  }
  Console second(sim.link());
  const ScanReport report = second.bus().open();
  REQUIRE(report.all_found());
  CHECK_FALSE(report.blocks_arming());
  REQUIRE(report.servos.size() == 16);
  for (std::size_t n = 0; n < 16; ++n) {
    CHECK(report.servos[n].torque == 1);
    CHECK(report.servos[n].goal_deg.has_value());
  }
  REQUIRE(second.bus().configure().ok());
  for (int i = 0; i < 20; ++i) second.tick();
  for (std::size_t n = 0; n < 16; ++n) CHECK(second.feedback(n).torque_enabled);
  second.bus().close();
  sim.stop();
  // Each servo: off at power on, on once, never off again.
  std::map<int, std::string> changes;
  std::ifstream in(log);
  double t = 0.0;
  for (int id = 0, torque = 0; in >> t >> id >> torque;) changes[id] += std::to_string(torque);
  std::filesystem::remove(log);
  REQUIRE(changes.size() == 16);
  for (const auto& [id, history] : changes) {
    INFO("servo id " << id);
    CHECK(history == "01");
  }
}

TEST_CASE("Compact feedback is mapped and read back on the emulator, a wrong mapping is refused",
          "[emulator][compact]") {
  SECTION("the emulator keeps the mapping: each cycle reads 8 bytes per servo") {
    Emulator sim;
    Console console(sim.link());
    REQUIRE(console.bus().open().all_found());
    REQUIRE(console.bus().configure().ok());
    CHECK(console.bus().using_compact_feedback());
    CHECK_THAT(console.bus().feedback_plan(), Contains("FAST_SYNC_READ of 8 bytes per servo"));
    int fresh = 0;
    for (int i = 0; i < 20; ++i) {
      console.tick();
      if (std::none_of(console.bus().feedback().begin(), console.bus().feedback().end(),
                       [](const ServoFeedback& f) { return f.stale; })) {
        ++fresh;
      }
    }
    CHECK(fresh >= 15);  // a loaded machine may make the odd reply late
    for (std::size_t m = 0; m < 16; ++m) CHECK(console.feedback(m).voltage_v > 10.0);
  }
  SECTION("a servo that stores another mapping: refused, every cycle reads 126..146") {
    Emulator sim({"--mismap", "3"});
    Console console(sim.link());
    REQUIRE(console.bus().open().all_found());
    console.bus().configure();
    CHECK_FALSE(console.bus().using_compact_feedback());
    CHECK_THAT(console.bus().feedback_plan(),
               Contains("126..146") && Contains("id 3: its Indirect Address 1..14 read back"));
    for (int i = 0; i < 5; ++i) console.tick();
    CHECK(console.feedback(2).voltage_v > 10.0);
    CHECK(console.feedback(2).position_deg > -180.0);
  }
}
