// The emulator: simulated servos answering on a pseudo-terminal at the wire's pace.
#include "servo_emulator.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <span>
#include <system_error>
#include <utility>

#include <fmt/core.h>
#include <poll.h>
#include <unistd.h>

namespace snake::servo_sim {

namespace {

/// Big enough for anything a console sends in one go (a 16-servo SYNC_WRITE is 94 bytes).
constexpr std::size_t kReadChunk = 4096;
/// The most the loop wakes before a reply is due (then polls without sleeping until it is).
constexpr double kMaxEarlyWakeS = 100e-6;
/// Timer lateness is averaged over about this many wake-ups.
constexpr double kLatenessSmoothing = 16.0;

timespec timespec_of(double seconds) {
  const double s = std::max(seconds, 0.0);
  timespec ts{};
  ts.tv_sec = static_cast<std::time_t>(s);
  ts.tv_nsec = static_cast<long>((s - static_cast<double>(ts.tv_sec)) * 1e9);
  return ts;
}

void report_errno(const char* what, int err) {
  fmt::print(stderr, "snake-servo-sim: error: {}: {}\n", what,
             std::generic_category().message(err));
}

}  // namespace

ServoEmulator::ServoEmulator(sim::SimulatedServoChain& chain, EmulatorOptions options)
    : chain_(chain),
      options_(std::move(options)),
      start_(std::chrono::steady_clock::now()),
      unplug_at_s_(options_.unplug_after_s),
      rx_(kReadChunk) {
  tx_.reserve(kReadChunk);
}

ServoEmulator::~ServoEmulator() {
  if (!linked_target_.empty()) remove_link(options_.link_path, linked_target_);
  if (sync_write_log_ != nullptr) std::fclose(sync_write_log_);
  if (torque_log_ != nullptr) std::fclose(torque_log_);
}

bool ServoEmulator::open_log(std::string& error) {
  if (!options_.torque_log.empty()) {
    torque_log_ = std::fopen(options_.torque_log.c_str(), "w");
    if (torque_log_ == nullptr) {
      error = "cannot write " + options_.torque_log + ": " + std::generic_category().message(errno);
      return false;
    }
    logged_torque_.assign(chain_.servos().size(), -1);
  }
  if (options_.sync_write_log.empty()) return true;
  sync_write_log_ = std::fopen(options_.sync_write_log.c_str(), "w");
  if (sync_write_log_ == nullptr) {
    error =
        "cannot write " + options_.sync_write_log + ": " + std::generic_category().message(errno);
    return false;
  }
  log_parser_ = std::make_unique<dxl2::StatusParser>(dxl2::Accept::Instructions);
  return true;
}

void ServoEmulator::log_sync_writes(std::span<const std::uint8_t> bytes, std::int64_t received_ns) {
  log_parser_->feed(bytes, [&](const dxl2::PacketView& packet) {
    // SYNC_WRITE parameters: address (2), length per servo (2), then id + data per servo.
    const std::span<const std::uint8_t> p = packet.params();
    if (packet.instruction != dxl2::Instruction::SyncWrite || p.size() < 4) return;
    const unsigned address = p[0] | (p[1] << 8U);
    const unsigned length = p[2] | (p[3] << 8U);
    if (address != dxl2::xseries::kGoalPosition.address || length != 4) return;
    std::fprintf(sync_write_log_, "%lld", static_cast<long long>(received_ns));
    for (std::size_t i = 4; i + 5 <= p.size(); i += 5) {
      const auto ticks = static_cast<std::int32_t>(p[i + 1] | (p[i + 2] << 8U) | (p[i + 3] << 16U) |
                                                   (static_cast<std::uint32_t>(p[i + 4]) << 24U));
      std::fprintf(sync_write_log_, " %d", ticks);
    }
    std::fputc('\n', sync_write_log_);
    std::fflush(sync_write_log_);
  });
}

void ServoEmulator::log_torque(double now_s) {
  if (torque_log_ == nullptr) return;
  const std::span<const sim::SimulatedServo> servos = chain_.servos();
  for (std::size_t i = 0; i < servos.size() && i < logged_torque_.size(); ++i) {
    const int torque = servos[i].torque_enabled() ? 1 : 0;
    if (torque == logged_torque_[i]) continue;
    logged_torque_[i] = torque;
    std::fprintf(torque_log_, "%.6f %d %d\n", now_s, servos[i].id(), torque);
    std::fflush(torque_log_);
  }
}

double ServoEmulator::now_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

bool ServoEmulator::plug(std::string& error) {
  std::unique_ptr<PseudoTerminal> pty = PseudoTerminal::open(error);
  if (!pty) return false;
  if (!make_link(pty->slave_path(), options_.link_path, error)) return false;
  linked_target_ = pty->slave_path();
  pty_ = std::move(pty);
  return true;
}

void ServoEmulator::unplug() {
  ++counters_.unplugs;
  // Closing both ends first is what the console notices (EIO, hang-up); the link goes after.
  pty_.reset();
  remove_link(options_.link_path, linked_target_);
  linked_target_.clear();
  // Replies still on their way died with the adapter.
  tx_.clear();
  chain_.pop_ready(std::numeric_limits<double>::infinity(), tx_);
  counters_.bytes_dropped += tx_.size();
  tx_.clear();
}

bool ServoEmulator::receive() {
  for (;;) {
    const ssize_t n = ::read(pty_->master_fd(), rx_.data(), rx_.size());
    if (n > 0) {
      const auto count = static_cast<std::size_t>(n);
      // The bytes start on the wire now, or when the ones before them are through.
      const double end = std::max(now_s(), rx_line_free_s_) + chain_.wire_time_s(count);
      rx_line_free_s_ = end;
      chain_.feed(std::span<const std::uint8_t>(rx_.data(), count), end);
      log_torque(end);
      counters_.bytes_in += count;
      if (sync_write_log_ != nullptr) {
        timespec received{};
        ::clock_gettime(CLOCK_MONOTONIC, &received);
        log_sync_writes(
            std::span<const std::uint8_t>(rx_.data(), count),
            static_cast<std::int64_t>(received.tv_sec) * 1'000'000'000 + received.tv_nsec);
      }
      return true;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return true;
    // The emulator holds the slave open, so the master never sees end of file or EIO.
    report_errno("reading the pseudo-terminal", n == 0 ? EIO : errno);
    return false;
  }
}

void ServoEmulator::send_due(double now_s) {
  const std::optional<double> next = chain_.next_ready_s();
  if (!next || *next > now_s) return;
  tx_.clear();
  chain_.pop_ready(now_s, tx_);
  if (!pty_) {
    counters_.bytes_dropped += tx_.size();
    return;
  }
  std::size_t done = 0;
  while (done < tx_.size()) {
    const ssize_t n = ::write(pty_->master_fd(), tx_.data() + done, tx_.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    // Full: no console is reading. Those bytes would be stale by the time one does.
    break;
  }
  counters_.bytes_out += done;
  counters_.bytes_dropped += tx_.size() - done;
}

int ServoEmulator::serve(const volatile std::sig_atomic_t& stop, const sigset_t& wait_mask) {
  double next_advance_s = now_s();
  double next_exclusive_check_s = next_advance_s;
  while (stop == 0) {
    const double now = now_s();
    if (unplug_at_s_ && now >= *unplug_at_s_) {
      unplug_at_s_.reset();
      unplug();
      replug_at_s_ = now + options_.unplug_for_s;
      fmt::print("snake-servo-sim: adapter unplugged at {:.3f} s: {} removed, back in {:g} s\n",
                 now, options_.link_path, options_.unplug_for_s);
      std::fflush(stdout);
    }
    if (replug_at_s_ && now >= *replug_at_s_) {
      replug_at_s_.reset();
      std::string error;
      if (!plug(error)) {
        fmt::print(stderr, "snake-servo-sim: error: re-plugging: {}\n", error);
        return 1;
      }
      fmt::print("snake-servo-sim: adapter re-plugged at {:.3f} s on {}, linked at {}\n", now,
                 pty_->slave_path(), options_.link_path);
      std::fflush(stdout);
    }
    send_due(now);
    if (now >= next_advance_s) {
      chain_.advance(now);
      log_torque(now);  // a latched hardware error cuts torque by itself
      next_advance_s = now + options_.advance_period_s;
    }
    if (pty_ && now >= next_exclusive_check_s) {
      if (pty_->release_abandoned_exclusive()) {
        fmt::print(
            "snake-servo-sim: a console quit without releasing {}: cleared its "
            "exclusive mode\n",
            options_.link_path);
        std::fflush(stdout);
      }
      next_exclusive_check_s = now + options_.exclusive_check_period_s;
    }

    double wake_s = next_advance_s;
    const std::optional<double> ready = chain_.next_ready_s();
    if (ready) wake_s = std::min(wake_s, *ready);
    if (unplug_at_s_) wake_s = std::min(wake_s, *unplug_at_s_);
    if (replug_at_s_) wake_s = std::min(wake_s, *replug_at_s_);
    if (pty_) wake_s = std::min(wake_s, next_exclusive_check_s);
    const double asleep_s = now_s();
    double wait_s = wake_s - asleep_s;
    // A reply is due: wake early by what the timer usually adds and poll without sleeping for
    // the rest, so the reply leaves on time (a servo answers when the wire says, and at 4 Mbps
    // the timer's tens of microseconds are several percent of a cycle). Bounded by
    // kMaxEarlyWakeS, so this never turns into a busy loop.
    if (ready && *ready <= wake_s) wait_s -= timer_lateness_s_;
    const timespec timeout = timespec_of(wait_s);
    pollfd pfd{};
    pfd.fd = pty_ ? pty_->master_fd() : -1;
    pfd.events = POLLIN;
    const int rc = ::ppoll(&pfd, pty_ ? 1 : 0, &timeout, &wait_mask);
    if (rc < 0) {
      if (errno == EINTR) continue;
      report_errno("waiting on the pseudo-terminal (ppoll)", errno);
      return 1;
    }
    if (rc == 0 && wait_s > 0.0) {
      const double late_s = std::clamp(now_s() - (asleep_s + wait_s), 0.0, kMaxEarlyWakeS);
      timer_lateness_s_ += (late_s - timer_lateness_s_) / kLatenessSmoothing;
    }
    if (rc == 0) continue;
    if ((pfd.revents & (POLLERR | POLLHUP | POLLNVAL)) != 0) {
      // Cannot happen while the slave is held; carrying on would spin on the hang-up.
      fmt::print(stderr, "snake-servo-sim: error: the pseudo-terminal {} failed (revents {:#x})\n",
                 pty_->slave_path(), pfd.revents);
      return 1;
    }
    if ((pfd.revents & POLLIN) != 0 && !receive()) return 1;
  }
  return 0;
}

}  // namespace snake::servo_sim
