#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <string_view>
#include <vector>

#include "snake/bus/protocol.hpp"
#include "snake/model/servo_model.hpp"

/// Simulated Dynamixel X-series servos of any model in the servo-model table (its addresses,
/// units, factory values, ranges and motor figures), at the level of their control table: what the
/// dry-run bus and the servo emulator answer with. Deterministic: no wall clock, no global random
/// state; time only moves through step(), noise comes from a generator seeded by the owner.
namespace snake::sim {

namespace detail {
struct ModelLayout;  // a model's items, defaults and ranges (simulated_servo.cpp)
}  // namespace detail

/// The control table of every model simulated (they all have the X-series layout).
inline constexpr const ControlTable& kTable = kXSeriesControlTable;

/// Bits per second of a Baud Rate (address 8) value 0..7, or nothing for other values.
std::optional<int> baud_rate_bps(std::uint8_t code);
/// The Baud Rate (address 8) value for a bit rate, or nothing when no value gives exactly it.
std::optional<std::uint8_t> baud_rate_code(int bps);

/// Addresses 0..251: the X-series table up to Indirect Data 28. The firmware's table goes on to
/// address 661 (Indirect Address/Data 29..56); those are not simulated, and an access past
/// address 251 is answered as one past the end of the table.
inline constexpr std::size_t kControlTableSize = kTable.end();

/// How a servo starts up (power on). Defaults are the factory table with the bus settings a
/// snake robot runs at.
struct SimulatedServoConfig {
  std::uint8_t id = 1;
  /// A name in the servo-model table (model/servo_model.hpp); the constructor throws
  /// std::invalid_argument for another.
  std::string_view model = "xm430-w350";
  /// FAST_SYNC_READ / FAST_BULK_READ need 45 or later; set 44 to test a console's fallback.
  std::uint8_t firmware_version = 46;
  /// Baud Rate (address 8) at power on; nothing means "whatever the bus runs at" (a
  /// SimulatedServoChain fills it in; a servo on its own takes 3 = 1 Mbps).
  std::optional<std::uint8_t> baud_rate_code;
  /// Return Delay Time (address 9) at power on, 2 us units: factory 250 = 500 us.
  std::uint8_t return_delay_2us = 250;
  /// Present Position at power on (Goal Position starts equal to it).
  std::int32_t initial_position_ticks = 2048;
  double ambient_c = 28.0;
  /// Multiplies the I^2 R heating (cooling is unchanged): > 1 makes a loaded servo reach its
  /// limits in minutes, for rehearsing derating and the thermal stop. Finite and >= 0.
  double heat_scale = 1.0;
  /// A steady load the motor holds while torque is on (a gravity-like term), mA, signed.
  double load_ma = 0.0;
  double input_voltage_v = 12.0;
  /// After REBOOT or FACTORY_RESET the servo hears nothing for this long, so a console has to
  /// wait before re-applying its settings; nothing means the model's (ServoMotor::boot_time_s).
  std::optional<double> boot_time_s;
};

/// One simulated X-series servo: a control table with the firmware's access rules, a position
/// controller with the firmware's profiles, a current and thermal model, and hardware errors
/// latched the way the firmware latches them.
///
/// Protocol-level calls (read, write, reboot, ...) return the error byte of the status packet
/// the servo would send: a dxl2::StatusError number in bits 0..6, dxl2::kAlertBit when a hardware
/// error is latched. Time passes only through step(). Not thread-safe: one thread owns a servo.
///
/// Modelling choices (constants in simulated_servo.cpp):
/// - Position control in Operating Modes 3, 4 and 5 (5 behaves as 4, Goal Current is not
///   applied); in modes 0, 1 and 16 torque on only holds the present position.
/// - Profile: Profile Velocity and Acceleration both non-zero give a trapezoidal (triangular for
///   short moves) velocity profile; a new goal mid-move is blended from the present profile
///   velocity, which stays continuous. Profile Velocity 0 means the model's no-load speed
///   (the table's no_load_rpm at 12 V, e.g. 46 rpm for the XM430-W350, capped by Velocity Limit),
///   Profile Acceleration 0 (or Profile Velocity 0) a steep motor limit (40000 ticks/s^2). The
///   time-based profile bit of Drive Mode is stored but not applied.
/// - The measured position follows the profile's position with a first-order lag (15 ms).
/// - Current (mA) = load (set_load_ma() + set_body_load_ma()) + 0.0044 mA per tick/s^2 of profile
/// acceleration + 4 mA per tick of
///   following error (profile position - measured) + uniform noise of +-4 mA drawn once per
///   step(); with torque off only the noise (so Present Current reads 0 or +-1).
/// - Temperature: dT/dt = heat_scale * 0.1 C/(A^2 s) * I^2 - (T - ambient) / 300 s (+25 C/s
///   while a forced overheat lasts). One ampere for a minute warms a servo by about 5 C; a
///   steady ampere settles 30 C above ambient.
/// - Overheating: Present Temperature > Temperature Limit. Overload: |current| above Current
///   Limit (without a current sensor: the stall current) for more than 1 s. Input voltage: outside
///   the voltage limits. A latched error stays until REBOOT; one listed in Shutdown also clears
///   torque.
/// - Bus Watchdog (address 98, 1..127 x 20 ms), as the e-manual describes it: watched only with
///   torque on; no instruction packet for this servo (its id or broadcast) for longer than that
///   stops the servo where it is (Goal Position = Present Position, torque stays on), Bus
///   Watchdog reads 255 (-1) and writes of Goal PWM, Current, Velocity and Position get a data
///   range error until Bus Watchdog is written 0 (a non-zero value is refused first). REBOOT
///   clears it with the rest of the RAM area.
/// - REBOOT: the status goes out first, then the servo ignores the bus for the model's boot time
///   (0.4 s, ServoMotor::boot_time_s) and comes back with the RAM area at its defaults: torque
///   off, Goal Position = Present Position.
/// - Indirect Address 1..28 (RAM here, back to defaults on REBOOT) map Indirect Data 1..28 onto
///   addresses 64..251.
/// - Writes are all or nothing. Bytes of reserved addresses are ignored; a direct write that
///   covers part of an item is a data length error (through Indirect Data any byte goes).
class SimulatedServo {
 public:
  /// `noise_seed` seeds this servo's noise: equal seeds and equal calls give equal tables.
  explicit SimulatedServo(const SimulatedServoConfig& config, std::uint64_t noise_seed = 0);

  // ---- Protocol level ----------------------------------------------------------------------

  /// Appends the `length` bytes at `address` to `out` (Indirect Data resolved), or nothing on an
  /// error: data range when `address` is past the table, data length when the range runs past
  /// it or `length` is 0.
  std::uint8_t read(std::uint16_t address, std::uint16_t length,
                    std::vector<std::uint8_t>& out) const;
  /// Writes `data` at `address` with the firmware's rules: access error for read-only items and
  /// for EEPROM (below 64) with torque on, data range error for values outside an item's range,
  /// data limit error for a Goal Position outside the position limits (Operating Mode 3),
  /// data length error for a partial item or a range past the table. Nothing is applied on an
  /// error. Torque Enable 1 while a Shutdown error is latched is accepted but stays 0.
  std::uint8_t write(std::uint16_t address, std::span<const std::uint8_t> data);
  /// REG_WRITE: keeps the write for action() (checking only that it fits the table).
  std::uint8_t reg_write(std::uint16_t address, std::span<const std::uint8_t> data);
  /// ACTION: applies the registered write, if any.
  void action();
  /// FACTORY_RESET: 0xFF resets everything (ID 1, 57600 baud), 0x01 all but ID, 0x02 all but ID
  /// and Baud Rate; then the servo reboots. Refused with an access error while torque is on,
  /// with a data range error for another option. Returns the error byte sent before the reset.
  std::uint8_t factory_reset(std::uint8_t option);
  /// REBOOT: clears hardware errors; the RAM area (64 and up) is back to its defaults (torque
  /// off, profiles 0, Goal Position = Present Position); EEPROM is kept. The servo then hears
  /// nothing for boot_time_s.
  void reboot();
  /// PING's parameters: model number (2 bytes) and firmware version.
  void ping_data(std::vector<std::uint8_t>& out) const;
  /// dxl2::kAlertBit while a hardware error is latched, else 0.
  std::uint8_t error_flags() const;
  /// A packet for this servo (its id or broadcast) arrived: feeds the Bus Watchdog.
  void note_traffic();
  /// False while the servo boots after a reboot: it ignores the bus.
  bool listening() const { return time_s_ >= boot_until_s_; }

  // ---- Time --------------------------------------------------------------------------------

  /// Advances the physics by `dt_s` seconds (ignored when not positive), in internal steps of
  /// at most 1 ms while anything moves.
  void step(double dt_s);
  /// Seconds of simulated time since power on.
  double time_s() const { return time_s_; }

  // ---- State (what the control table says, in its units, unless noted) ----------------------

  const SimulatedServoConfig& config() const { return config_; }
  /// The model's entry in the servo-model table.
  const ServoModelInfo& model() const;
  std::uint8_t id() const { return table_[kTable.id.address]; }
  std::uint16_t model_number() const;
  std::uint8_t firmware_version() const;
  std::uint8_t baud_rate_code() const { return table_[kTable.baud_rate.address]; }
  /// Return Delay Time in seconds.
  double return_delay_s() const;
  std::uint8_t status_return_level() const;
  bool torque_enabled() const { return table_[kTable.torque_enable.address] != 0; }
  std::uint8_t hardware_error_status() const;
  std::int32_t goal_position_ticks() const;
  std::int32_t present_position_ticks() const;
  /// Present Velocity in its unit (0.229 rpm).
  std::int32_t present_velocity_units() const;
  /// Present Current (XM430, 2.69 mA) or Present Load (XL430, 0.1 %), as in the table.
  std::int16_t present_current_units() const;
  std::uint8_t present_temperature_c() const;
  bool moving() const { return table_[kTable.moving.address] != 0; }
  /// The whole table as a reader sees it directly (Indirect Data not resolved).
  std::span<const std::uint8_t> control_table() const { return table_; }

  /// The model's state in SI-ish units, unrounded: measured position (ticks), velocity
  /// (ticks/s), current without noise (mA), temperature (deg C).
  double position_ticks() const { return position_ticks_; }
  double velocity_ticks_s() const { return velocity_ticks_s_; }
  double current_ma() const { return current_ma_; }
  double temperature_c() const { return temperature_c_; }

  // ---- Fault injection and test hooks --------------------------------------------------------

  /// Heats the servo at 25 C/s until it is 2 C past its Temperature Limit (a few seconds from
  /// room temperature); it then cools by itself.
  void force_overheat();
  /// The steady load the motor holds with torque on, mA, signed.
  void set_load_ma(double load_ma);
  /// The load the body puts on the joint (the dry run's locomotion model: gravity and friction
  /// through the torque constant), mA, signed; added to set_load_ma()'s. Non-finite: 0.
  void set_body_load_ma(double load_ma);
  double body_load_ma() const { return body_load_ma_; }
  /// The temperature the servo cools towards (its temperature follows slowly).
  void set_ambient_c(double ambient_c);
  /// Sets the servo's temperature now (deg C).
  void set_temperature_c(double temperature_c);
  /// Sets the supply voltage; outside the voltage limits latches the input voltage error.
  void set_input_voltage_v(double volts);
  /// Puts the shaft at `ticks` at rest (as if turned by hand); Goal Position is not changed, so
  /// with torque on the servo moves back to its goal.
  void set_present_position(std::int32_t ticks);
  /// Latches Hardware Error Status bits (dxl2::HardwareError), as the firmware would on detecting
  /// them: torque is cleared when one is listed in Shutdown.
  void inject_hardware_error(std::uint8_t bits);
  /// Clears the latched hardware errors without a reboot: what a Protocol 1.0 servo does when
  /// its torque is switched on again (its errors are its present state, SimulatedServoChain).
  /// A condition that lasts latches again at the next step().
  void clear_hardware_errors();

 private:
  void load_defaults(std::uint8_t id, std::uint8_t baud_code, std::uint8_t return_delay_2us,
                     bool eeprom_too);
  std::uint16_t resolve(std::uint16_t address) const;
  dxl2::StatusError check_value(std::uint16_t item_address, std::int64_t value,
                                std::span<const std::uint8_t> table) const;
  void apply_side_effects(const std::array<bool, kControlTableSize>& touched,
                          std::uint8_t old_torque);
  void integrate(double h);
  void latch(std::uint8_t bits);
  void stop_profile();
  bool position_mode() const;
  bool at_rest() const;
  double target_ticks() const;
  double max_velocity_ticks_s() const;
  double max_accel_ticks_s2() const;
  double current_limit_ma() const;
  void sync_table();
  std::uint8_t with_flags(dxl2::StatusError error) const;

  SimulatedServoConfig config_;
  const detail::ModelLayout* layout_;
  std::mt19937_64 rng_;
  std::array<std::uint8_t, kControlTableSize> table_{};

  double time_s_ = 0.0;
  double boot_until_s_ = 0.0;
  double profile_ticks_ = 0.0;     // where the profile generator says the shaft should be
  double profile_velocity_ = 0.0;  // ticks/s
  double profile_accel_ = 0.0;     // ticks/s^2, of the last internal step
  double position_ticks_ = 0.0;    // the measured shaft position
  double velocity_ticks_s_ = 0.0;
  double current_ma_ = 0.0;  // without noise
  double noise_ma_ = 0.0;
  double temperature_c_ = 28.0;
  double ambient_c_ = 28.0;
  double load_ma_ = 0.0;
  double body_load_ma_ = 0.0;
  double input_voltage_v_ = 12.0;
  double overload_s_ = 0.0;  // how long the current has been above the limit
  bool forced_overheat_ = false;
  bool watchdog_tripped_ = false;
  double last_traffic_s_ = 0.0;
  std::optional<std::vector<std::uint8_t>> registered_;  // REG_WRITE: address (2) then data
};

}  // namespace snake::sim
