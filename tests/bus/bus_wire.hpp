// A wire to simulated servos under a test's control, for the DynamixelBus tests: virtual time,
// every packet counted, replies lost or arriving late.
#pragma once

#include <catch2/catch.hpp>

#include <algorithm>
#include <deque>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "snake/bus/dynamixel_bus.hpp"
#include "snake/sim/servo_chain.hpp"
#include "snake/sim/sim_bus.hpp"

namespace snake::bus_test {

inline RobotModel robot(std::size_t modules = 16) {
  RobotModel r;
  r.name = "test";
  for (std::size_t n = 0; n < modules; ++n) {
    r.modules.push_back(ModuleSpec{static_cast<int>(n + 1), 0.0, 1, -90.0, 90.0});
  }
  return r;
}

inline std::string findings(const ScanReport& report) {
  std::string all;
  for (const auto& f : report.findings) all += f.message + "\n";
  return all;
}

/// Simulated servos behind a wire the test controls: virtual time, every packet the bus writes
/// kept, replies that can be lost, and packets that arrive late (as a previous cycle's reply does
/// on a loaded machine).
struct Wire {
  explicit Wire(sim::ChainConfig config) : chain(std::move(config)) {}

  sim::SimulatedServoChain chain;
  double now_s = 0.0;
  bool plugged = true;
  int opens = 0;
  std::vector<std::vector<std::uint8_t>> written;  ///< every packet the bus sent, in order
  /// The replies to the next request with this instruction are lost on the wire.
  std::optional<dxl2::Instruction> lose_replies_to;
  /// Right after the next request with this instruction, `late` arrives (before any reply).
  std::optional<dxl2::Instruction> late_after;
  std::optional<std::uint8_t> late_after_id;  ///< ... sent to this id (any when unset)
  std::vector<std::uint8_t> late;
  /// While lagged_replies > 0, every reply arrives reply_lag_s after the servo sends it (a
  /// loaded machine, a USB adapter's latency timer); each reply taken counts one.
  double reply_lag_s = 0.0;
  int lagged_replies = 0;
  /// Called with every request just before the servos hear it: a test sets the chain's faults
  /// for that request's replies here (extra_latency_s: a reply made late by a loaded machine).
  std::function<void(std::span<const std::uint8_t>)> before_request;
  std::deque<std::pair<double, std::vector<std::uint8_t>>> injected;
  std::vector<std::uint8_t> pending;

  std::size_t count(dxl2::Instruction instruction) const {
    return static_cast<std::size_t>(
        std::count_if(written.begin(), written.end(), [&](const std::vector<std::uint8_t>& p) {
          return p.size() > 7 && p[7] == static_cast<std::uint8_t>(instruction);
        }));
  }
};

class WireTransport : public Transport {
 public:
  explicit WireTransport(Wire& wire) : w_(wire) {}

  TransportStatus write(std::span<const std::uint8_t> bytes) override {
    if (!w_.plugged) return TransportStatus::Disconnected;
    w_.written.emplace_back(bytes.begin(), bytes.end());
    w_.now_s += w_.chain.wire_time_s(bytes.size());
    if (w_.before_request) w_.before_request(bytes);
    w_.chain.feed(bytes, w_.now_s);
    const auto instruction = static_cast<dxl2::Instruction>(bytes[7]);
    if (w_.lose_replies_to == instruction) {
      while (w_.chain.pop_reply()) {
      }
      w_.lose_replies_to.reset();
    }
    if (w_.late_after == instruction && (!w_.late_after_id || *w_.late_after_id == bytes[4])) {
      w_.injected.emplace_back(w_.now_s + 1e-6, w_.late);
      w_.late_after.reset();
    }
    return TransportStatus::Ok;
  }

  TransportStatus read(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout,
                       std::size_t& received) override {
    received = 0;
    if (!w_.plugged) return TransportStatus::Disconnected;
    if (w_.pending.empty()) {
      const double deadline = w_.now_s + static_cast<double>(timeout.count()) * 1e-6;
      const double lag = w_.lagged_replies > 0 ? w_.reply_lag_s : 0.0;
      std::optional<double> reply = w_.chain.next_ready_s();
      if (reply) *reply += lag;
      const std::optional<double> stray =
          w_.injected.empty() ? std::nullopt : std::optional<double>(w_.injected.front().first);
      const bool stray_first = stray && (!reply || *stray <= *reply);
      const std::optional<double> next = stray_first ? stray : reply;
      if (!next || *next > deadline) {
        w_.now_s = deadline;
        return TransportStatus::Timeout;
      }
      w_.now_s = std::max(w_.now_s, *next);
      if (stray_first) {
        w_.pending = w_.injected.front().second;
        w_.injected.pop_front();
      } else {
        w_.chain.pop_ready(w_.now_s - lag, w_.pending);
        if (lag > 0.0) --w_.lagged_replies;
      }
    }
    received = std::min(buffer.size(), w_.pending.size());
    std::copy_n(w_.pending.begin(), received, buffer.begin());
    w_.pending.erase(w_.pending.begin(),
                     w_.pending.begin() + static_cast<std::ptrdiff_t>(received));
    return TransportStatus::Ok;
  }

  void discard_input() override {
    w_.pending.clear();
    w_.chain.pop_ready(w_.now_s, w_.pending);
    w_.pending.clear();
    while (!w_.injected.empty() && w_.injected.front().first <= w_.now_s) w_.injected.pop_front();
  }

  int baud() const override { return w_.chain.baud_bps(); }
  std::string describe() const override { return "test wire"; }

 private:
  Wire& w_;
};

/// A DynamixelBus on a Wire; its clock is the wire's plus `clock_offset_s`.
struct Rig {
  explicit Rig(const RobotModel& r, sim::ChainConfig config, DynamixelBusOptions options = {},
               double clock_offset_s = 0.0)
      : wire(std::move(config)),
        bus(
            r,
            [this](std::string& error) -> std::unique_ptr<Transport> {
              if (!wire.plugged) {
                error = "unplugged";
                return nullptr;
              }
              ++wire.opens;
              return std::make_unique<WireTransport>(wire);
            },
            [this, clock_offset_s] { return wire.now_s + clock_offset_s; }, options) {}

  /// One control tick at caller time t: the servos move on to t, then read and write.
  BusResult tick(double t, const std::vector<double>* goals = nullptr) {
    wire.now_s = std::max(wire.now_s, t);
    wire.chain.advance(wire.now_s);
    const BusResult read = bus.read_feedback(t);
    if (goals != nullptr) bus.write_goals(*goals);
    return read;
  }
  sim::SimulatedServo& servo(std::uint8_t id) { return *wire.chain.servo(id); }

  Wire wire;
  DynamixelBus bus;
};

inline sim::ChainConfig chain_of(const RobotModel& r, std::uint8_t firmware = 46) {
  sim::ChainConfig c = SimBus::chain_config(r, {});
  for (sim::SimulatedServoConfig& s : c.servos) s.firmware_version = firmware;
  return c;
}

/// A valid status packet of a SYNC_READ of the cycle's block (21 bytes), as a late reply is.
inline std::vector<std::uint8_t> block_status(std::uint8_t id) {
  std::vector<std::uint8_t> data(21, 0);
  data[6] = 0x00;  // Present Position 2048
  data[7] = 0x08;
  data[18] = 120;  // 12.0 V
  std::vector<std::uint8_t> out;
  REQUIRE(dxl2::encode_status(id, 0, data, out));
  return out;
}

inline bool has_error(const ScanReport& report, const std::string& text) {
  return std::any_of(report.findings.begin(), report.findings.end(), [&](const auto& f) {
    return f.level == ScanReport::Finding::Level::Error &&
           f.message.find(text) != std::string::npos;
  });
}

}  // namespace snake::bus_test
