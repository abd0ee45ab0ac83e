#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "snake/bus/dynamixel_bus.hpp"
#include "snake/bus/protocol1.hpp"
#include "snake/bus/servo_bus.hpp"
#include "snake/bus/transport.hpp"
#include "snake/model/robot_model.hpp"
#include "snake/model/servo_model.hpp"

namespace snake {

/// Dynamixel Protocol 1.0 servos (AX-12A, AX-18A, MX series in 1.0) over a Transport, with the
/// console and safety behaviour of DynamixelBus: the same scan findings, goal = present before
/// torque, torque confirmed by read-back, stale (never zeroed) feedback of a silent servo, reply
/// timeouts sized from the bytes and the baud rate, bounded reconnect steps.
///
/// Per cycle: one SYNC_WRITE of Goal Position (2 bytes per servo, clamped to the model's tick
/// range) and one READ of Present Position..Present Temperature (36..43) per servo, or one
/// BULK_READ of them on MX models (with a READ for each servo it missed: in a BULK_READ each
/// servo answers after the one before it, so one silent servo silences those after it). The
/// status error byte is the servo's state: input voltage, overheating and overload go to
/// ServoFeedback::hardware_error (bits 0, 2, 5, as the X-series Hardware Error Status) and
/// alert; an overload or overheating (the factory Alarm Shutdown) means the firmware cut torque.
///
/// What Protocol 1.0 servos cannot do: they have no Bus Watchdog (set_bus_watchdog() with a
/// timeout is Partial: the firmware cannot stop them when the console is lost), no REBOOT
/// (reboot() and start_reboot() refuse), no Operating Mode (a servo in wheel mode, both Angle
/// Limits 0, is an Error finding of the scan). Readings are stamped with the caller's `now_s`.
/// Called from the control thread only.
class Protocol1Bus : public ServoBus {
 public:
  Protocol1Bus(const RobotModel& robot, TransportOpener opener, BusClock clock,
               DynamixelBusOptions options = {});

  /// Blocking: opens the transport and checks every servo of the profile: PING, Model Number
  /// and firmware (address 0, checked against the profile's model), Return Delay Time, the
  /// Angle Limits (wheel mode), Torque Enable, and the Goal Position of one found holding; then
  /// one read of every servo. Protocol 1.0 has no broadcast PING: two servos sharing an id show
  /// as a garbled reply (an Error finding), and ids the profile does not list are not looked
  /// for. Also in last_scan().
  ScanReport open() override;
  /// Return Delay Time 0 when options.fix_return_delay (torque off first unless the servo was
  /// found holding) and Moving Speed from the profile's joint speed limit. Partial, with a
  /// message, while a servo is in wheel mode.
  BusResult configure() override;
  /// On: refused unless every position was freshly read and plausible; goal = present, torque
  /// on, Torque Enable read back per servo: ServoFeedback::torque_enabled follows what each
  /// servo confirmed.
  BusResult set_torque(bool on) override;
  /// One SYNC_WRITE of Goal Position; a non-finite goal is refused (Fault), nothing sent.
  BusResult write_goals(std::span<const double> goal_deg) override;
  BusResult read_feedback(double now_s) override;
  std::span<const ServoFeedback> feedback() const override { return feedback_; }
  /// Refused: Protocol 1.0 has no REBOOT.
  BusResult reboot(std::size_t module) override;
  bool start_reboot(std::size_t module, double now_s, std::string& why) override;
  std::optional<BusResult> step_reboot(double now_s) override;
  /// 0: Ok, nothing sent (there is nothing to clear). A positive timeout: Partial, nothing
  /// sent, saying the firmware cannot stop the servos on a lost console. Non-finite or
  /// negative: Fault.
  BusResult set_bus_watchdog(double timeout_s) override;
  BusResult ping(std::size_t module, PingReply& reply) override;
  BusResult set_led(std::size_t module, bool on) override;
  BusResult set_servo_torque(std::size_t module, bool on) override;
  /// Reads the whole Protocol 1.0 table (0..49 on AX, 0..73 on MX) in one READ, a lost reply
  /// asked again up to twice; the detail view lists it under the e-manual's names.
  bool start_inspect(std::size_t module, double now_s, std::string& why) override;
  std::optional<BusResult> step_inspect(double now_s, ServoDetails& details) override;
  /// One open attempt per reconnect_interval_s, then one short transaction per call (torque
  /// off, then each servo's scan steps, then one read of every servo).
  bool try_reconnect(double now_s) override;
  const ScanReport& last_scan() const override { return last_scan_; }
  void close() override;
  BusHealth health() const override { return health_; }
  /// The transport and "(Protocol 1.0)".
  std::string describe() const override;
  bool simulated() const override { return false; }

  /// Whether the feedback read is one BULK_READ (MX models; false on AX, and for a while after
  /// a BULK_READ missed a servo).
  bool using_bulk_read() const { return bulk_supported_ && bulk_backoff_ <= 0; }
  /// The profile's servo model (a Protocol 1.0 model of the table).
  const ServoModelInfo& model() const { return model_; }

 private:
  struct ServoInfo {
    bool found = false;
    std::uint16_t model_number = 0;
    std::uint8_t firmware = 0;
    std::uint8_t return_delay = 0;  ///< 2 us units
    bool wheel_mode = false;        ///< CW and CCW Angle Limit both 0
    int torque = -1;                ///< Torque Enable as the scan read it: 1, 0, -1 unknown
    std::optional<std::int32_t> goal_ticks;
  };
  enum class Step : std::uint8_t {
    Ping,
    ReadIdentity,
    ReadAngleLimits,
    ReadTorque,
    ReadGoal,
    WriteReturnDelay,
    WriteMovingSpeed,
    Done,
  };
  struct ServoJob {
    std::size_t module = 0;
    Step step = Step::Done;
    int attempts = 0;
    bool scan = false;
    bool configure = false;
    BusResult result;
  };
  enum class Advance : std::uint8_t { Working, Done, Failed, Fault };
  enum class ReconnectPhase : std::uint8_t { Idle, TorqueOff, Servos, FirstRead };

  // protocol1_bus.cpp: the wire.
  template <typename OnStatus>
  bool transact(std::size_t expected, double timeout_s, OnStatus&& on_status);
  double wire_s(std::size_t bytes) const;
  double reply_timeout_s(std::size_t reply_bytes, std::size_t repliers) const;
  BusResult fault(std::string message);
  bool usable() const { return transport_ != nullptr && link_up_; }
  std::size_t module_of(std::uint8_t id) const;
  std::string refusal(std::size_t module) const;
  BusResult read_once(std::size_t module, ControlItem item, std::vector<std::uint8_t>& data,
                      double extra_timeout_s = 0.0);
  BusResult read_retried(std::size_t module, ControlItem item, std::vector<std::uint8_t>& data);
  BusResult write_once(std::size_t module, ControlItem item, std::uint32_t value);
  BusResult sync_write(ControlItem item, std::span<const std::uint32_t> values);
  BusResult sync_write_all(ControlItem item, std::uint32_t value);
  BusResult confirm_torque(bool on, std::vector<std::uint8_t>& unconfirmed);

  // protocol1_feedback.cpp: the per-cycle read.
  BusResult read_all(double now_s);
  bool read_servo(std::size_t module, double now_s);
  bool read_bulk(double now_s);
  void apply_block(std::size_t module, std::uint8_t error, std::span<const std::uint8_t> data,
                   double now_s);

  // protocol1_scan.cpp: the scan, configuration and reconnect.
  ServoJob make_job(std::size_t module, bool scan, bool configure);
  bool applies(const ServoJob& job, Step step) const;
  Step next_step(const ServoJob& job, Step after) const;
  Advance advance(ServoJob& job);
  Advance run_job(ServoJob& job);
  void report_servo(const ServoJob& job, std::uint64_t checksum_before, ScanReport& report) const;
  void finish_scan(ScanReport& report);
  void report_implausible(ScanReport& report) const;
  void reset_reconnect();
  bool holding(std::size_t module) const { return feedback_[module].torque_enabled; }
  std::uint32_t goal_ticks(std::size_t module, double joint_deg) const;
  double joint_deg(std::size_t module, std::int32_t ticks) const;

  const RobotModel& robot_;
  const ServoModelInfo& model_;
  TransportOpener opener_;
  BusClock clock_;
  DynamixelBusOptions options_;
  std::unique_ptr<Transport> transport_;
  bool link_up_ = false;
  std::string transport_name_;
  dxl1::PacketParser parser_;
  std::vector<std::uint8_t> ids_;
  std::vector<ServoInfo> info_;
  std::vector<ServoFeedback> feedback_;
  std::vector<std::uint8_t> answered_;
  std::vector<std::int32_t> raw_ticks_;
  std::vector<std::uint8_t> tx_;
  std::vector<std::uint8_t> rx_;
  std::vector<std::uint8_t> data_;
  std::vector<dxl1::BulkReadEntry> bulk_;
  bool bulk_supported_ = false;
  int bulk_backoff_ = 0;
  double last_now_s_ = 0.0;
  double last_reconnect_attempt_s_ = -1e9;
  double wire_busy_until_s_ = 0.0;
  BusHealth health_;
  ScanReport last_scan_;

  // servo.inspect (protocol1_inspect.cpp).
  void fill_details(std::size_t module, double now_s, ServoDetails& details) const;
  bool inspecting_ = false;
  std::size_t inspect_module_ = 0;
  int inspect_attempts_ = 0;
  std::vector<std::uint8_t> inspect_image_;

  ReconnectPhase reconnect_phase_ = ReconnectPhase::Idle;
  ServoJob reconnect_job_;
  ScanReport reconnect_report_;
  std::uint64_t reconnect_checksum_before_ = 0;
};

}  // namespace snake
