#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "snake/bus/protocol.hpp"
#include "snake/bus/servo_bus.hpp"
#include "snake/bus/status_parser.hpp"
#include "snake/bus/transport.hpp"
#include "snake/model/robot_model.hpp"

namespace snake {

/// Opens the transport, or says why it cannot (the message goes to the operator).
using TransportOpener = std::function<std::unique_ptr<Transport>(std::string& error)>;

/// Seconds on a monotonic clock. Real buses use the steady clock; the dry run a virtual one, so
/// that simulated runs are deterministic and need not wait.
using BusClock = std::function<double()>;

struct DynamixelBusOptions {
  /// Added to every reply's computed wire time: USB adapter latency and scheduling. Too small
  /// and slow adapters look like silent servos; too large and one silent servo stalls the loop.
  double reply_margin_s = 0.003;
  double reconnect_interval_s = 0.5;
  /// Set Return Delay Time to 0 on servos that have another value (the operator agreed).
  bool fix_return_delay = false;
  /// Use FAST_SYNC_READ where every servo supports it (X430/X540 firmware 45 and later).
  bool allow_fast_sync_read = true;
};

/// Dynamixel Protocol 2.0 servos (X-series) over a Transport: the real hardware path, also used
/// against the emulator and, over a loopback, by the dry run.
///
/// Per cycle: one SYNC_WRITE of the goals and one FAST_SYNC_READ of Present Current through
/// Present Temperature (126..146), with SYNC_READ when a servo lacks FAST support or a FAST reply
/// is lost, so that one silent servo never costs the others their feedback. Reply timeouts come
/// from the packet lengths and the baud rate. Called from the control thread only.
class DynamixelBus : public ServoBus {
 public:
  DynamixelBus(const RobotModel& robot, TransportOpener opener, BusClock clock,
               DynamixelBusOptions options = {});

  ScanReport open() override;
  BusResult configure() override;
  BusResult set_torque(bool on) override;
  BusResult write_goals(std::span<const double> goal_deg) override;
  BusResult read_feedback(double now_s) override;
  std::span<const ServoFeedback> feedback() const override { return feedback_; }
  BusResult reboot(std::size_t module) override;
  bool try_reconnect(double now_s) override;
  void close() override;
  BusHealth health() const override { return health_; }
  std::string describe() const override;
  bool simulated() const override { return false; }

  /// Whether cycles use FAST_SYNC_READ (for tests and the benchmark).
  bool using_fast_sync_read() const { return fast_supported_ && options_.allow_fast_sync_read; }

  /// Seconds one write + read cycle occupies the wire at this baud (the physical limit).
  double wire_time_per_cycle_s() const;

 private:
  struct ServoInfo {
    bool found = false;
    std::uint16_t model_number = 0;
    std::uint8_t firmware = 0;
    std::uint8_t return_delay = 0;  ///< 2 us units
  };

  /// Sends `tx_` and collects replies until `expected` status packets have arrived or the
  /// deadline passes; each reply goes to on_status. Returns false on a transport fault.
  template <typename OnStatus>
  bool transact(std::size_t expected, double timeout_s, OnStatus&& on_status);
  bool send();
  double wire_s(std::size_t bytes) const;
  double reply_timeout_s(std::size_t reply_bytes, std::size_t repliers) const;
  BusResult fault(std::string message);
  /// One READ, retried when the reply is lost (not on a refusal).
  BusResult read_one(std::size_t module, dxl2::ControlItem item, std::vector<std::uint8_t>& data);
  BusResult read_one_once(std::size_t module, dxl2::ControlItem item,
                          std::vector<std::uint8_t>& data);
  /// One WRITE, retried when the reply is lost.
  BusResult write_one(std::size_t module, dxl2::ControlItem item, std::uint32_t value);
  BusResult write_one_once(std::size_t module, dxl2::ControlItem item, std::uint32_t value);
  BusResult sync_write(dxl2::ControlItem item, const std::vector<std::uint32_t>& values);
  BusResult read_block_fast(double now_s);
  BusResult read_block_sync(double now_s);
  void apply_block(std::size_t module, std::uint8_t error, std::span<const std::uint8_t> data,
                   double now_s);
  void mark_missing(std::size_t module);
  void read_hardware_errors();
  BusResult configure_servo(std::size_t module);
  std::size_t module_of(std::uint8_t id) const;

  const RobotModel& robot_;
  TransportOpener opener_;
  BusClock clock_;
  DynamixelBusOptions options_;
  std::unique_ptr<Transport> transport_;
  std::string transport_name_;
  dxl2::StatusParser parser_;
  std::vector<std::uint8_t> ids_;
  std::vector<ServoInfo> info_;
  std::vector<ServoFeedback> feedback_;
  std::vector<std::uint8_t> answered_;  ///< per module, scratch for one read cycle
  std::vector<std::uint8_t> tx_;
  std::vector<std::uint8_t> rx_;
  std::vector<std::uint8_t> data_;
  std::vector<dxl2::FastStatusBlock> blocks_;
  std::vector<std::uint8_t> missing_;
  bool fast_supported_ = false;
  int fast_backoff_ = 0;  ///< cycles left on SYNC_READ after a lost FAST reply
  double last_reconnect_attempt_s_ = -1e9;
  double wire_busy_until_s_ = 0.0;  ///< when our last packet is through the wire (bus clock)
  BusHealth health_;
};

}  // namespace snake
