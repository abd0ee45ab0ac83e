#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace snake {

/// The last known state of one servo, in the program's units: joint angles in degrees (zero
/// offset and direction already applied), milliamperes, volts, degrees C.
struct ServoFeedback {
  double position_deg = 0.0;
  double velocity_deg_s = 0.0;
  double current_ma = 0.0;
  double voltage_v = 0.0;
  double temperature_c = 0.0;
  /// Hardware Error Status bits (address 70; dxl2::describe_hardware_error names them).
  std::uint8_t hardware_error = 0;
  bool alert = false;  ///< the last status packet had its Alert bit set
  bool moving = false;
  /// True when the latest attempt to read this servo failed: the values above are the last good
  /// ones, kept, never zeroed. Also true before the first successful read.
  bool stale = true;
  bool ever_read = false;
  double last_ok_s = -1.0;  ///< bus time of the last successful read (seconds)

  std::uint32_t timeouts = 0;    ///< reads that got no reply in time
  std::uint32_t crc_errors = 0;  ///< replies that arrived damaged
  std::uint32_t alerts = 0;      ///< replies with the Alert bit
};

/// How a bus call went.
enum class BusStatus {
  Ok,
  Partial,  ///< the transaction went out but some servos did not answer (see their feedback)
  Fault,    ///< the bus itself failed: write error, adapter unplugged, not open
};

const char* bus_status_name(BusStatus status);

struct BusResult {
  BusStatus status = BusStatus::Ok;
  std::string message;  ///< empty when Ok

  bool ok() const { return status == BusStatus::Ok; }
  static BusResult success() { return {}; }
};

/// What the start-up scan found, one line per finding, for the operator.
struct ScanReport {
  struct Finding {
    enum class Level { Info, Warning, Error } level = Level::Info;
    std::string message;
  };
  std::vector<Finding> findings;
  std::size_t servos_expected = 0;
  std::size_t servos_found = 0;

  bool all_found() const { return servos_found == servos_expected; }
  void info(std::string m) { findings.push_back({Finding::Level::Info, std::move(m)}); }
  void warning(std::string m) { findings.push_back({Finding::Level::Warning, std::move(m)}); }
  void error(std::string m) { findings.push_back({Finding::Level::Error, std::move(m)}); }
};

/// Counters of the bus as a whole, for the status bar.
struct BusHealth {
  std::uint64_t transactions = 0;
  std::uint64_t replies = 0;
  std::uint64_t timeouts = 0;
  std::uint64_t crc_errors = 0;
  std::uint64_t faults = 0;  ///< write failures and disconnects
  bool connected = false;
  std::uint64_t reconnects = 0;
};

/// The one interface between the console and its servos, in module order (index 0 = head, as
/// in the robot model). Real Dynamixel servos, simulated servos in process (the dry run) and the
/// emulator on a pseudo-terminal all sit behind it. Called from the control thread only.
class ServoBus {
 public:
  virtual ~ServoBus() = default;

  /// Opens the bus and checks every servo the robot profile lists: found, model, settings.
  virtual ScanReport open() = 0;

  /// Puts every servo in the state the console needs (position mode, profile from the robot
  /// model). Torque must be off.
  virtual BusResult configure() = 0;

  /// Torque on or off for every servo.
  virtual BusResult set_torque(bool on) = 0;

  /// Sends one goal per module (joint degrees) in a single transaction.
  virtual BusResult write_goals(std::span<const double> goal_deg) = 0;

  /// Reads every servo's state in as few transactions as the servos allow. `now_s` is the
  /// caller's clock (seconds), stamped on successful readings. A servo that does not answer keeps
  /// its old values, marked stale; the result is then Partial, without a message (the feedback
  /// says which): this runs every control tick and must not allocate.
  virtual BusResult read_feedback(double now_s) = 0;

  /// The state of every module after the last read_feedback().
  virtual std::span<const ServoFeedback> feedback() const = 0;

  /// Reboots one module's servo (clears latched hardware errors; torque comes back off).
  virtual BusResult reboot(std::size_t module) = 0;

  /// Tries to re-open a bus that faulted (adapter unplugged). Cheap to call every tick: it only
  /// retries every so often. Returns true once the bus is usable again.
  virtual bool try_reconnect(double now_s) = 0;

  virtual void close() = 0;

  virtual BusHealth health() const = 0;

  /// What the operator sees in the status bar: "DRY RUN: 16 simulated servos" or the port.
  virtual std::string describe() const = 0;
  virtual bool simulated() const = 0;
};

}  // namespace snake
