#include "snake/sim/simulated_servo.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "snake/bus/protocol.hpp"
#include "snake/model/servo_model.hpp"

using namespace snake::sim;
namespace dxl2 = snake::dxl2;
namespace xs = snake::dxl2::xseries;
using Catch::Matchers::WithinAbs;

namespace {

using Bytes = std::vector<std::uint8_t>;

constexpr std::uint8_t kOk = 0;
constexpr double kTicksPerDeg = 4096.0 / 360.0;
constexpr double kVelocityUnitTicksS = 0.229 * 4096.0 / 60.0;

std::uint8_t error_code(dxl2::StatusError e) {
  return static_cast<std::uint8_t>(e);
}

std::int64_t read_item(const SimulatedServo& servo, dxl2::ControlItem item,
                       bool is_signed = false) {
  Bytes data;
  REQUIRE(servo.read(item.address, item.size, data) == servo.error_flags());
  REQUIRE(data.size() == item.size);
  switch (item.size) {
    case 1:
      return data[0];
    case 2:
      return is_signed ? dxl2::decode_i16(data) : dxl2::decode_u16(data);
    default:
      return is_signed ? dxl2::decode_i32(data) : dxl2::decode_u32(data);
  }
}

std::uint8_t write_u8(SimulatedServo& servo, dxl2::ControlItem item, std::uint8_t value) {
  const Bytes data{value};
  return servo.write(item.address, data);
}

std::uint8_t write_u16(SimulatedServo& servo, dxl2::ControlItem item, std::uint16_t value) {
  Bytes data;
  dxl2::append_u16(value, data);
  return servo.write(item.address, data);
}

std::uint8_t write_i32(SimulatedServo& servo, dxl2::ControlItem item, std::int32_t value) {
  Bytes data;
  dxl2::append_i32(value, data);
  return servo.write(item.address, data);
}

SimulatedServoConfig quick_config() {
  SimulatedServoConfig config;
  config.return_delay_2us = 0;
  config.boot_time_s = 0.0;
  return config;
}

}  // namespace

TEST_CASE("A new XM430-W350 has the factory control table with the configured bus settings",
          "[bus]") {
  SimulatedServoConfig config;
  config.id = 7;
  config.initial_position_ticks = 1500;
  const SimulatedServo servo(config);
  CHECK(read_item(servo, xs::kModelNumber) == 1020);
  CHECK(read_item(servo, xs::kFirmwareVersion) == 46);
  CHECK(read_item(servo, xs::kId) == 7);
  CHECK(read_item(servo, xs::kBaudRate) == 3);
  CHECK(read_item(servo, xs::kReturnDelayTime) == 250);
  CHECK(read_item(servo, xs::kOperatingMode) == 3);
  CHECK(read_item(servo, xs::kTemperatureLimit) == 80);
  CHECK(read_item(servo, xs::kCurrentLimit) == 1193);
  CHECK(read_item(servo, xs::kMaxPositionLimit) == 4095);
  CHECK(read_item(servo, xs::kMinPositionLimit) == 0);
  CHECK(read_item(servo, xs::kShutdown) == 0x34);
  CHECK(read_item(servo, xs::kTorqueEnable) == 0);
  CHECK(read_item(servo, xs::kStatusReturnLevel) == 2);
  CHECK(read_item(servo, xs::kHardwareErrorStatus) == 0);
  CHECK(read_item(servo, xs::kProfileVelocity) == 0);
  CHECK(read_item(servo, xs::kProfileAcceleration) == 0);
  CHECK(read_item(servo, xs::kPresentPosition, true) == 1500);
  CHECK(read_item(servo, xs::kGoalPosition, true) == 1500);
  CHECK(read_item(servo, xs::kPresentInputVoltage) == 120);
  CHECK(read_item(servo, xs::kPresentTemperature) == 28);
  CHECK(servo.return_delay_s() == Approx(500e-6));
  CHECK(servo.error_flags() == 0);
}

TEST_CASE("An XL430-W250 reports its own model and limit and has Present Load at 126", "[bus]") {
  SimulatedServoConfig config = quick_config();
  config.model = "xl430-w250";
  config.firmware_version = 44;
  config.load_ma = 700.0;
  SimulatedServo servo(config);
  CHECK(servo.model_number() == 1060);
  CHECK(servo.model().name == "xl430-w250");
  CHECK_FALSE(servo.model().has_current_sensor);
  CHECK(read_item(servo, xs::kFirmwareVersion) == 44);
  CHECK(read_item(servo, xs::kTemperatureLimit) == 72);
  // No current sensor: Current Limit is a reserved address, ignored rather than stored.
  CHECK(write_u16(servo, xs::kCurrentLimit, 500) == kOk);
  CHECK(read_item(servo, xs::kCurrentLimit) == 0);
  // 700 mA of a 1.4 A stall current is 50.0 % of load, in 0.1 % units.
  REQUIRE(write_u8(servo, xs::kTorqueEnable, 1) == kOk);
  servo.step(0.5);
  CHECK(std::abs(read_item(servo, xs::kPresentCurrent, true) - 500) <= 4);
}

TEST_CASE("Baud rate values map to their bit rates both ways", "[bus]") {
  CHECK(baud_rate_bps(1) == 57600);
  CHECK(baud_rate_bps(3) == 1000000);
  CHECK(baud_rate_bps(7) == 4500000);
  CHECK_FALSE(baud_rate_bps(8).has_value());
  CHECK(baud_rate_code(4000000) == std::uint8_t{6});
  CHECK_FALSE(baud_rate_code(250000).has_value());
}

TEST_CASE("Writing EEPROM with torque on is refused with an access error", "[bus]") {
  SimulatedServo servo(quick_config());
  REQUIRE(write_u8(servo, xs::kTorqueEnable, 1) == kOk);
  CHECK(write_u8(servo, xs::kReturnDelayTime, 0) == error_code(dxl2::StatusError::Access));
  CHECK(write_u8(servo, xs::kOperatingMode, 4) == error_code(dxl2::StatusError::Access));
  CHECK(read_item(servo, xs::kReturnDelayTime) == 0);  // quick_config's value, unchanged
  CHECK(read_item(servo, xs::kOperatingMode) == 3);
  REQUIRE(write_u8(servo, xs::kTorqueEnable, 0) == kOk);
  CHECK(write_u8(servo, xs::kOperatingMode, 4) == kOk);
  CHECK(read_item(servo, xs::kOperatingMode) == 4);
}

TEST_CASE("Writing read-only items is refused with an access error", "[bus]") {
  SimulatedServo servo(quick_config());
  const auto access = error_code(dxl2::StatusError::Access);
  CHECK(write_u16(servo, xs::kModelNumber, 1030) == access);
  CHECK(write_u8(servo, xs::kFirmwareVersion, 50) == access);
  CHECK(write_u8(servo, xs::kHardwareErrorStatus, 0) == access);
  CHECK(write_u8(servo, xs::kMoving, 1) == access);
  CHECK(write_i32(servo, xs::kPresentPosition, 100) == access);
  CHECK(write_u8(servo, xs::kPresentTemperature, 20) == access);
  // One read-only byte spoils the whole write: nothing of it is applied.
  const Bytes led_to_hw_error{1, 0, 0, 2, 0, 0};  // LED .. Hardware Error Status (65..70)
  CHECK(servo.write(xs::kLed.address, led_to_hw_error) == access);
  CHECK(read_item(servo, xs::kLed) == 0);
  CHECK(read_item(servo, xs::kModelNumber) == 1020);
}

TEST_CASE("Access past the control table and partial items are refused", "[bus]") {
  SimulatedServo servo(quick_config());
  const Bytes two{1, 2};
  Bytes data;
  CHECK(servo.write(260, two) == error_code(dxl2::StatusError::DataRange));
  CHECK(servo.write(251, two) == error_code(dxl2::StatusError::DataLength));
  CHECK(servo.read(300, 1, data) == error_code(dxl2::StatusError::DataRange));
  CHECK(servo.read(250, 4, data) == error_code(dxl2::StatusError::DataLength));
  CHECK(data.empty());
  // Two bytes of the four-byte Goal Position.
  CHECK(servo.write(xs::kGoalPosition.address, two) == error_code(dxl2::StatusError::DataLength));
  CHECK(servo.goal_position_ticks() == 2048);
  // Values outside an item's own range.
  CHECK(write_u8(servo, xs::kTorqueEnable, 2) == error_code(dxl2::StatusError::DataRange));
  CHECK(write_u8(servo, xs::kId, 253) == error_code(dxl2::StatusError::DataRange));
  CHECK(write_u8(servo, xs::kOperatingMode, 2) == error_code(dxl2::StatusError::DataRange));
}

TEST_CASE("A goal outside the position limits is refused with a data limit error", "[bus]") {
  SimulatedServo servo(quick_config());
  REQUIRE(write_i32(servo, xs::kMinPositionLimit, 1000) == kOk);
  REQUIRE(write_i32(servo, xs::kMaxPositionLimit, 3000) == kOk);
  REQUIRE(write_u8(servo, xs::kTorqueEnable, 1) == kOk);
  const auto limit = error_code(dxl2::StatusError::DataLimit);
  CHECK(write_i32(servo, xs::kGoalPosition, 3001) == limit);
  CHECK(write_i32(servo, xs::kGoalPosition, 999) == limit);
  CHECK(write_i32(servo, xs::kGoalPosition, -5) == limit);
  CHECK(servo.goal_position_ticks() == 2048);
  servo.step(0.5);
  CHECK(servo.present_position_ticks() == 2048);
  CHECK(write_i32(servo, xs::kGoalPosition, 3000) == kOk);
  CHECK(servo.goal_position_ticks() == 3000);
}

TEST_CASE("Without a profile the servo moves at its no-load speed and settles on the goal",
          "[bus]") {
  SimulatedServo servo(quick_config());
  REQUIRE(write_u8(servo, xs::kTorqueEnable, 1) == kOk);
  REQUIRE(write_i32(servo, xs::kGoalPosition, 4000) == kOk);
  const double no_load_ticks_s = 46.0 * 4096.0 / 60.0;
  double peak = 0.0;
  for (int i = 0; i < 200; ++i) {
    servo.step(0.005);
    peak = std::max(peak, servo.velocity_ticks_s());
  }
  CHECK(peak <= no_load_ticks_s * 1.001);
  CHECK(peak >= no_load_ticks_s * 0.98);
  CHECK(std::abs(servo.present_position_ticks() - 4000) <= 1);
  CHECK(servo.present_velocity_units() == 0);
  CHECK(read_item(servo, xs::kMoving) == 0);
  CHECK((read_item(servo, xs::kMovingStatus) & 0x01) == 0x01);  // in position
}

TEST_CASE("A trapezoidal profile keeps to Profile Velocity and Profile Acceleration", "[bus]") {
  SimulatedServo servo(quick_config());
  const std::int32_t profile_velocity = 50;      // 11.45 rpm = 782 ticks/s
  const std::int32_t profile_acceleration = 10;  // 2441 ticks/s^2
  REQUIRE(write_i32(servo, xs::kProfileAcceleration, profile_acceleration) == kOk);
  REQUIRE(write_i32(servo, xs::kProfileVelocity, profile_velocity) == kOk);
  REQUIRE(write_u8(servo, xs::kTorqueEnable, 1) == kOk);
  REQUIRE(write_i32(servo, xs::kGoalPosition, 3548) == kOk);    // 1500 ticks
  CHECK((read_item(servo, xs::kMovingStatus) & 0x30) == 0x30);  // trapezoidal

  const double v_max = profile_velocity * kVelocityUnitTicksS;
  const double a_max = profile_acceleration * 214.577 * 4096.0 / 3600.0;
  const double dt = 0.002;
  double peak = 0.0;
  double peak_accel = 0.0;
  double previous = 0.0;
  double at_half_second = 0.0;
  int peak_units = 0;
  int steps_at_cruise = 0;
  for (int i = 1; i <= 1500; ++i) {
    servo.step(dt);
    const double v = servo.velocity_ticks_s();
    peak = std::max(peak, v);
    peak_accel = std::max(peak_accel, std::abs(v - previous) / dt);
    previous = v;
    peak_units = std::max(peak_units, servo.present_velocity_units());
    if (std::abs(v - v_max) < 1.0) ++steps_at_cruise;
    if (i == 250) at_half_second = servo.position_ticks();
  }
  CHECK(peak <= v_max * 1.0001);
  CHECK(peak_units <= profile_velocity);
  CHECK(peak_units >= profile_velocity - 1);
  CHECK(peak_accel <= a_max * 1.01);
  CHECK(steps_at_cruise > 100);  // a flat top: trapezoidal, not triangular
  // Half a second in: 0.32 s accelerating then cruising, minus the 15 ms following lag.
  const double t_acc = v_max / a_max;
  const double expected = 2048 + 0.5 * a_max * t_acc * t_acc + v_max * (0.5 - t_acc - 0.015);
  CHECK_THAT(at_half_second, WithinAbs(expected, 3.0));
  // Total: 1500 / 782 + 0.32 = 2.24 s; at 3 s the servo is there.
  CHECK(std::abs(servo.present_position_ticks() - 3548) <= 1);
}

TEST_CASE("A new goal mid-move is blended with continuous velocity", "[bus]") {
  SimulatedServo servo(quick_config());
  REQUIRE(write_i32(servo, xs::kProfileAcceleration, 20) == kOk);
  REQUIRE(write_i32(servo, xs::kProfileVelocity, 100) == kOk);
  REQUIRE(write_u8(servo, xs::kTorqueEnable, 1) == kOk);
  REQUIRE(write_i32(servo, xs::kGoalPosition, 4000) == kOk);
  const double a_max = 20 * 214.577 * 4096.0 / 3600.0;
  const double dt = 0.001;
  double previous_trajectory = 0.0;
  double largest_change = 0.0;
  double lowest_position = 1e9;
  for (int i = 0; i < 3000; ++i) {
    if (i == 500) REQUIRE(write_i32(servo, xs::kGoalPosition, 1000) == kOk);
    servo.step(dt);
    Bytes data;
    REQUIRE(servo.read(136, 4, data) == kOk);  // Velocity Trajectory
    const double trajectory = dxl2::decode_i32(data) * kVelocityUnitTicksS;
    largest_change = std::max(largest_change, std::abs(trajectory - previous_trajectory));
    previous_trajectory = trajectory;
    if (i > 500) lowest_position = std::min(lowest_position, servo.position_ticks());
  }
  // Reversing costs no jump in velocity: at most one step's acceleration plus rounding.
  CHECK(largest_change <= a_max * dt + 2.0 * kVelocityUnitTicksS);
  CHECK(lowest_position >= 999.0);
  CHECK(std::abs(servo.present_position_ticks() - 1000) <= 1);
}

TEST_CASE(
    "Present current follows load acceleration and tracking error and is zero-ish with "
    "torque off",
    "[bus]") {
  SimulatedServo servo(quick_config(), 42);
  servo.step(0.1);
  CHECK(std::abs(servo.present_current_units()) <= 1);
  servo.set_load_ma(269.0);
  REQUIRE(write_u8(servo, xs::kTorqueEnable, 1) == kOk);
  servo.step(0.5);
  CHECK(std::abs(servo.present_current_units() - 100) <= 2);  // 269 mA in 2.69 mA units
  // Accelerating towards a far goal draws more than holding.
  REQUIRE(write_i32(servo, xs::kGoalPosition, 4000) == kOk);
  servo.step(0.03);
  CHECK(servo.present_current_units() > 150);
  servo.step(2.0);
  CHECK(std::abs(servo.present_current_units() - 100) <= 2);
  REQUIRE(write_u8(servo, xs::kTorqueEnable, 0) == kOk);
  servo.step(0.1);
  CHECK(std::abs(servo.present_current_units()) <= 1);
}

TEST_CASE("A servo holding one ampere for a minute warms by several degrees", "[bus]") {
  SimulatedServo servo(quick_config());
  servo.set_load_ma(1000.0);
  REQUIRE(write_u8(servo, xs::kTorqueEnable, 1) == kOk);
  servo.step(60.0);
  CHECK(servo.temperature_c() > 28.0 + 4.0);
  CHECK(servo.temperature_c() < 28.0 + 8.0);
  CHECK(servo.hardware_error_status() == 0);
  CHECK(servo.torque_enabled());
  // Without load it cools back towards the ambient temperature.
  servo.set_load_ma(0.0);
  const double warm = servo.temperature_c();
  servo.step(60.0);
  CHECK(servo.temperature_c() < warm - 0.5);
  servo.set_ambient_c(40.0);
  servo.step(600.0);
  CHECK(servo.temperature_c() > 36.0);
}

TEST_CASE("A forced overheat latches the overheating error and cuts torque until REBOOT", "[bus]") {
  SimulatedServo servo(quick_config());
  REQUIRE(write_u8(servo, xs::kTorqueEnable, 1) == kOk);
  servo.force_overheat();
  double t = 0.0;
  while (servo.hardware_error_status() == 0 && t < 10.0) {
    servo.step(0.01);
    t += 0.01;
  }
  CHECK(t < 4.0);
  CHECK(servo.present_temperature_c() > 80);
  CHECK(dxl2::has_hardware_error(servo.hardware_error_status(), dxl2::HardwareError::Overheating));
  CHECK_FALSE(servo.torque_enabled());
  CHECK(servo.error_flags() == dxl2::kAlertBit);
  Bytes data;
  CHECK(servo.read(xs::kPresentPosition.address, 4, data) == dxl2::kAlertBit);
  // Torque cannot come back while the error is latched, even once cool again.
  servo.set_temperature_c(40.0);
  servo.step(0.1);
  CHECK(write_u8(servo, xs::kTorqueEnable, 1) == dxl2::kAlertBit);
  CHECK_FALSE(servo.torque_enabled());
  servo.reboot();
  CHECK(servo.hardware_error_status() == 0);
  CHECK(servo.error_flags() == 0);
  CHECK(write_u8(servo, xs::kTorqueEnable, 1) == kOk);
  CHECK(servo.torque_enabled());
}

TEST_CASE("After a forced overheat a reboot clears the error only once the servo has cooled",
          "[bus]") {
  // As the firmware does: REBOOT clears Hardware Error Status, and overheating latches again at
  // once while Present Temperature is still above the limit (the console says so, see
  // tests/control/recovery.tests.cpp). The servo cools by itself, torque off.
  SimulatedServo servo(quick_config());
  REQUIRE(write_u8(servo, xs::kTorqueEnable, 1) == kOk);
  servo.force_overheat();
  double t = 0.0;
  while (servo.hardware_error_status() == 0 && t < 10.0) {
    servo.step(0.01);
    t += 0.01;
  }
  REQUIRE(servo.hardware_error_status() != 0);
  servo.step(0.5);
  REQUIRE(servo.present_temperature_c() > 80);
  servo.reboot();
  CHECK(servo.hardware_error_status() == 0);
  servo.step(0.01);
  CHECK(dxl2::has_hardware_error(servo.hardware_error_status(), dxl2::HardwareError::Overheating));
  // Cooling to the limit takes seconds, not minutes.
  double cooled = 0.0;
  while (servo.present_temperature_c() > 80 && cooled < 60.0) {
    servo.step(0.1);
    cooled += 0.1;
  }
  CHECK(cooled > 2.0);
  CHECK(cooled < 30.0);
  servo.reboot();
  servo.step(1.0);
  CHECK(servo.hardware_error_status() == 0);
  CHECK(write_u8(servo, xs::kTorqueEnable, 1) == kOk);
  CHECK(servo.torque_enabled());
}

TEST_CASE("Current above the current limit for over a second latches overload", "[bus]") {
  SimulatedServo servo(quick_config());
  REQUIRE(write_u8(servo, xs::kTorqueEnable, 1) == kOk);
  servo.set_load_ma(4000.0);  // above 1193 x 2.69 = 3209 mA
  servo.step(0.9);
  CHECK(servo.hardware_error_status() == 0);
  CHECK(servo.torque_enabled());
  servo.step(0.2);
  CHECK(dxl2::has_hardware_error(servo.hardware_error_status(), dxl2::HardwareError::Overload));
  CHECK_FALSE(servo.torque_enabled());
  CHECK(std::abs(servo.present_current_units()) <= 1);
}

TEST_CASE("An error not listed in Shutdown sets the alert but keeps torque", "[bus]") {
  SimulatedServo servo(quick_config());
  REQUIRE(write_u8(servo, xs::kTorqueEnable, 1) == kOk);
  servo.set_input_voltage_v(17.0);  // above the 16.0 V Max Voltage Limit
  servo.step(0.01);
  CHECK(servo.hardware_error_status() ==
        static_cast<std::uint8_t>(dxl2::HardwareError::InputVoltage));
  CHECK(servo.error_flags() == dxl2::kAlertBit);
  CHECK(servo.torque_enabled());
  CHECK(read_item(servo, xs::kPresentInputVoltage) == 170);
  servo.inject_hardware_error(static_cast<std::uint8_t>(dxl2::HardwareError::ElectricalShock));
  CHECK_FALSE(servo.torque_enabled());
}

TEST_CASE("Reboot restores the RAM area to its defaults and keeps the EEPROM", "[bus]") {
  SimulatedServo servo(quick_config());
  REQUIRE(write_u8(servo, xs::kReturnDelayTime, 10) == kOk);
  REQUIRE(write_i32(servo, xs::kProfileVelocity, 100) == kOk);
  REQUIRE(write_i32(servo, xs::kProfileAcceleration, 10) == kOk);
  REQUIRE(write_u8(servo, xs::kLed, 1) == kOk);
  REQUIRE(write_u8(servo, xs::kTorqueEnable, 1) == kOk);
  REQUIRE(write_i32(servo, xs::kGoalPosition, 3000) == kOk);
  servo.step(0.5);  // part of the way
  const std::int32_t present = servo.present_position_ticks();
  REQUIRE(present > 2100);
  REQUIRE(present < 2990);
  servo.reboot();
  CHECK(read_item(servo, xs::kReturnDelayTime) == 10);
  CHECK(read_item(servo, xs::kProfileVelocity) == 0);
  CHECK(read_item(servo, xs::kProfileAcceleration) == 0);
  CHECK(read_item(servo, xs::kLed) == 0);
  CHECK_FALSE(servo.torque_enabled());
  CHECK(std::abs(servo.goal_position_ticks() - servo.present_position_ticks()) <= 1);
}

TEST_CASE("A servo boots for boot_time_s after a reboot", "[bus]") {
  SimulatedServoConfig config = quick_config();
  config.boot_time_s = 0.1;
  SimulatedServo servo(config);
  CHECK(servo.listening());
  servo.reboot();
  CHECK_FALSE(servo.listening());
  servo.step(0.09);
  CHECK_FALSE(servo.listening());
  servo.step(0.02);
  CHECK(servo.listening());
}

TEST_CASE("Indirect addresses map indirect data onto control-table items", "[bus]") {
  SimulatedServo servo(quick_config());
  // Indirect Data 1..4 -> Present Position, 5 -> Present Temperature.
  for (std::uint16_t n = 0; n < 4; ++n) {
    REQUIRE(write_u16(servo, {static_cast<std::uint16_t>(168 + 2 * n), 2},
                      static_cast<std::uint16_t>(132 + n)) == kOk);
  }
  REQUIRE(write_u16(servo, {176, 2}, 146) == kOk);
  Bytes data;
  REQUIRE(servo.read(224, 5, data) == kOk);
  CHECK(dxl2::decode_i32(data) == 2048);
  CHECK(data[4] == 28);
  // Writing through Indirect Data obeys the target's rules.
  REQUIRE(write_u16(servo, {178, 2}, 65) == kOk);  // Indirect Data 6 -> LED
  CHECK(write_u8(servo, {229, 1}, 1) == kOk);
  CHECK(read_item(servo, xs::kLed) == 1);
  CHECK(write_u8(servo, {224, 1}, 5) == error_code(dxl2::StatusError::Access));
  // Indirect Address points into the RAM area only.
  CHECK(write_u16(servo, {168, 2}, 7) == error_code(dxl2::StatusError::DataRange));
}

TEST_CASE("The bus watchdog stops the servo when traffic stops until it is written 0", "[bus]") {
  SimulatedServo servo(quick_config());
  REQUIRE(write_i32(servo, xs::kProfileVelocity, 50) == kOk);
  REQUIRE(write_i32(servo, xs::kProfileAcceleration, 10) == kOk);
  REQUIRE(write_u8(servo, xs::kBusWatchdog, 5) == kOk);  // 100 ms
  REQUIRE(write_u8(servo, xs::kTorqueEnable, 1) == kOk);
  REQUIRE(write_i32(servo, xs::kGoalPosition, 4000) == kOk);
  for (int i = 0; i < 10; ++i) {
    servo.step(0.05);
    servo.note_traffic();
  }
  CHECK(read_item(servo, xs::kBusWatchdog) == 5);
  CHECK(servo.moving());
  servo.step(0.15);
  CHECK(read_item(servo, xs::kBusWatchdog) == 255);
  const std::int32_t stopped_at = servo.present_position_ticks();
  servo.step(1.0);
  CHECK(std::abs(servo.present_position_ticks() - stopped_at) < 30);  // it holds, goal or not
  CHECK(servo.torque_enabled());
  CHECK(write_i32(servo, xs::kGoalPosition, 3000) == error_code(dxl2::StatusError::DataRange));
  CHECK(write_u8(servo, xs::kBusWatchdog, 0) == kOk);
  CHECK(write_i32(servo, xs::kGoalPosition, 3000) == kOk);
  servo.step(3.0);
  CHECK(std::abs(servo.present_position_ticks() - 3000) <= 1);
}

TEST_CASE("The same seed and the same steps give the same control table", "[bus]") {
  const auto run = [](std::uint64_t seed) {
    SimulatedServo servo(quick_config(), seed);
    REQUIRE(write_u8(servo, xs::kTorqueEnable, 1) == kOk);
    REQUIRE(write_i32(servo, xs::kGoalPosition, 3000) == kOk);
    std::vector<std::int16_t> currents;
    for (int i = 0; i < 50; ++i) {
      servo.step(0.01);
      currents.push_back(servo.present_current_units());
    }
    return currents;
  };
  CHECK(run(5) == run(5));
  CHECK(run(5) != run(6));
}

TEST_CASE("Torque on moves the servo to a goal written while torque was off", "[bus]") {
  // The firmware keeps the stale goal: the reason a console sets goal = present before arming.
  SimulatedServo servo(quick_config());
  REQUIRE(write_i32(servo, xs::kGoalPosition, 2500) == kOk);
  servo.step(1.0);
  CHECK(servo.present_position_ticks() == 2048);
  servo.set_present_position(1000);
  CHECK(servo.present_position_ticks() == 1000);
  REQUIRE(write_u8(servo, xs::kTorqueEnable, 1) == kOk);
  servo.step(2.0);
  CHECK(std::abs(servo.present_position_ticks() - 2500) <= 1);
}

TEST_CASE("REG_WRITE waits for ACTION and FACTORY_RESET restores the factory bus settings",
          "[bus]") {
  SimulatedServoConfig config = quick_config();
  config.id = 9;
  SimulatedServo servo(config);
  const Bytes on{1};
  CHECK(servo.reg_write(xs::kLed.address, on) == kOk);
  CHECK(read_item(servo, xs::kLed) == 0);
  servo.action();
  CHECK(read_item(servo, xs::kLed) == 1);

  REQUIRE(write_u8(servo, xs::kTorqueEnable, 1) == kOk);
  CHECK(servo.factory_reset(0x02) == error_code(dxl2::StatusError::Access));
  REQUIRE(write_u8(servo, xs::kTorqueEnable, 0) == kOk);
  CHECK(servo.factory_reset(0x02) == kOk);
  CHECK(servo.id() == 9);
  CHECK(servo.baud_rate_code() == 3);
  CHECK(read_item(servo, xs::kReturnDelayTime) == 250);
  CHECK(servo.factory_reset(0xFF) == kOk);
  CHECK(servo.id() == 1);
  CHECK(servo.baud_rate_code() == 1);
}

TEST_CASE("A tripped bus watchdog stops the servo where it is: Goal Position = Present Position",
          "[sim]") {
  SimulatedServo servo(quick_config());
  REQUIRE(write_i32(servo, xs::kProfileVelocity, 50) == kOk);
  REQUIRE(write_i32(servo, xs::kProfileAcceleration, 10) == kOk);
  REQUIRE(write_u8(servo, xs::kBusWatchdog, 5) == kOk);  // 5 x 20 ms
  REQUIRE(write_u8(servo, xs::kTorqueEnable, 1) == kOk);
  REQUIRE(write_i32(servo, xs::kGoalPosition, 4000) == kOk);
  servo.step(0.099);  // quiet for 99 ms: still running
  CHECK(read_item(servo, xs::kBusWatchdog) == 5);
  CHECK(read_item(servo, xs::kGoalPosition, true) == 4000);
  servo.step(0.002);  // 101 ms
  CHECK(read_item(servo, xs::kBusWatchdog) == 255);
  const std::int64_t goal = read_item(servo, xs::kGoalPosition, true);
  CHECK(std::abs(goal - servo.present_position_ticks()) <= 1);
  CHECK(goal < 2300);  // it had barely started towards 4000
  servo.step(1.0);
  CHECK(std::abs(servo.present_position_ticks() - goal) <= 20);
  CHECK(servo.torque_enabled());
  // Goal Velocity, Goal PWM and Goal Current are refused too, and a new timeout without 0 first.
  CHECK(write_i32(servo, {104, 4}, 10) == error_code(dxl2::StatusError::DataRange));
  CHECK(write_u16(servo, {100, 2}, 100) == error_code(dxl2::StatusError::DataRange));
  CHECK(write_u8(servo, xs::kBusWatchdog, 5) == error_code(dxl2::StatusError::DataRange));
  CHECK(write_u8(servo, xs::kBusWatchdog, 0) == kOk);
  CHECK(write_i32(servo, xs::kGoalPosition, 2500) == kOk);
}

TEST_CASE("The bus watchdog watches only with torque on and its range is 0..127", "[sim]") {
  SimulatedServo servo(quick_config());
  CHECK(write_u8(servo, xs::kBusWatchdog, 128) == error_code(dxl2::StatusError::DataRange));
  CHECK(write_u8(servo, xs::kBusWatchdog, 255) == error_code(dxl2::StatusError::DataRange));
  REQUIRE(write_u8(servo, xs::kBusWatchdog, 1) == kOk);  // 20 ms
  servo.step(1.0);
  CHECK(read_item(servo, xs::kBusWatchdog) == 1);  // torque off: nothing to stop
  REQUIRE(write_u8(servo, xs::kTorqueEnable, 1) == kOk);
  servo.step(0.019);
  CHECK(read_item(servo, xs::kBusWatchdog) == 1);  // counted from torque on
  servo.step(0.002);
  CHECK(read_item(servo, xs::kBusWatchdog) == 255);
  // REBOOT clears the trip (RAM defaults: watchdog off, torque off).
  servo.reboot();
  CHECK(read_item(servo, xs::kBusWatchdog) == 0);
  CHECK_FALSE(servo.torque_enabled());
}

TEST_CASE("Without a configured boot time a servo ignores the bus for its model's 0.4 s", "[sim]") {
  SimulatedServoConfig config;
  config.model = "xl430-w250";
  SimulatedServo servo(config);
  REQUIRE(write_u8(servo, xs::kTorqueEnable, 1) == kOk);
  servo.reboot();
  CHECK_FALSE(servo.torque_enabled());
  servo.step(0.39);
  CHECK_FALSE(servo.listening());
  servo.step(0.02);
  CHECK(servo.listening());
  CHECK_FALSE(servo.torque_enabled());
}

TEST_CASE("Every model of the servo-model table is simulated with its own factory table", "[sim]") {
  for (const snake::ServoModelInfo& m : snake::servo_models()) {
    if (m.protocol_version != 2.0) continue;  // Protocol 1.0 models: servo_chain_protocol1
    CAPTURE(m.name);
    SimulatedServoConfig config = quick_config();
    config.model = m.name;
    const SimulatedServo servo(config);
    CHECK(&servo.model() == &m);
    CHECK(read_item(servo, xs::kModelNumber) == m.model_number);
    CHECK(read_item(servo, xs::kTemperatureLimit) == m.factory.temperature_limit_c);
    CHECK(read_item(servo, xs::kVelocityLimit) == m.factory.velocity_limit);
    CHECK(read_item(servo, xs::kMaxVoltageLimit) == m.factory.max_voltage_limit);
    CHECK(read_item(servo, xs::kCurrentLimit) == m.factory.current_limit);  // 0: reserved
  }
  SimulatedServoConfig unknown = quick_config();
  unknown.model = "ax-12a";
  CHECK_THROWS_AS(SimulatedServo(unknown), std::invalid_argument);
}
