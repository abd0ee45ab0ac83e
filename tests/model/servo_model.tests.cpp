#include "snake/model/servo_model.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>

using namespace snake;
using Catch::Matchers::WithinAbs;

TEST_CASE("The servo-model table lists each model once with its PING number", "[model]") {
  REQUIRE(servo_models().size() == 9);  // four X-series (2.0), five in Protocol 1.0
  CHECK(servo_model_named("xm430-w350")->model_number == 1020);
  CHECK(servo_model_named("xm430-w210")->model_number == 1030);
  CHECK(servo_model_named("xm540-w270")->model_number == 1120);
  CHECK(servo_model_named("xl430-w250")->model_number == 1060);
  CHECK(servo_model_named("ax-12") == nullptr);
  CHECK(servo_model_numbered(1060) == servo_model_named("xl430-w250"));
  CHECK(servo_model_numbered(13) == nullptr);
  CHECK(default_servo_model().name == "xm430-w350");
  CHECK(find_servo_model("xl430-w250")->model_number == 1060);
}

TEST_CASE("Only the XL430 lacks a current sensor: address 126 is Present Load in 0.1 %",
          "[model]") {
  const ServoModelInfo& xl = *servo_model_named("xl430-w250");
  const ServoModelInfo& xm = *servo_model_named("xm430-w350");
  CHECK(xl.load_sensing() == LoadSensing::LoadPercent);
  CHECK_FALSE(xl.items.current_limit.present());
  CHECK_FALSE(xl.items.goal_current.present());
  CHECK(xl.items.present_current == ControlItem{126, 2});
  CHECK_FALSE(xl.current_ma(500).has_value());
  CHECK_THAT(*xl.load_percent(-500), WithinAbs(-50.0, 1e-12));
  CHECK(xl.max_current_ma == 0.0);
  CHECK(xm.load_sensing() == LoadSensing::CurrentMilliamps);
  CHECK_THAT(*xm.current_ma(100), WithinAbs(269.0, 1e-9));
  CHECK_FALSE(xm.load_percent(100).has_value());
  CHECK_THAT(xm.max_current_ma, WithinAbs(1193 * 2.69, 1e-9));
  CHECK(servo_model_named("xm540-w270")->factory.current_limit == 2047);
}

TEST_CASE("Derived facts agree with the entries they come from", "[model]") {
  for (const ServoModelInfo& m : servo_models()) {
    if (m.protocol_version != 2.0) continue;  // Protocol 1.0 models: their own test below
    CAPTURE(std::string(m.name));
    CHECK(m.firmware_temperature_limit_c == m.factory.temperature_limit_c);
    CHECK(m.no_load_speed_deg_s == m.motor.no_load_rpm * 6.0);
    CHECK(m.has_current_sensor == m.items.current_limit.present());
    CHECK(m.items.end() == 252);
    CHECK(m.supports_fast_read(45));
    CHECK_FALSE(m.supports_fast_read(44));
    CHECK(m.motor.boot_time_s > 0.0);
    CHECK(m.ranges.voltage_limit_min < m.ranges.voltage_limit_max);
    CHECK(m.factory.velocity_limit <= m.ranges.velocity_limit_max);
  }
  CHECK(servo_model_named("xl430-w250")->firmware_temperature_limit_c == 72.0);
}

TEST_CASE("A reading outside the servo's physical range is implausible", "[model]") {
  const ServoModelInfo& m = *servo_model_named("xm430-w350");
  CHECK(m.plausible_position(0));
  CHECK(m.plausible_position(4095));
  CHECK_FALSE(m.plausible_position(-1));
  CHECK_FALSE(m.plausible_position(4096));
  CHECK_FALSE(m.plausible_position(0x00FDFFFF));  // the stuffing pattern read as a position
  CHECK_FALSE(m.plausible_position(std::numeric_limits<std::int32_t>::min()));
  CHECK(m.plausible_current(-1193));
  CHECK_FALSE(m.plausible_current(1194));
  CHECK(servo_model_named("xl430-w250")->plausible_current(1000));
  CHECK_FALSE(servo_model_named("xl430-w250")->plausible_current(1001));
  CHECK(m.plausible_velocity(-1023));
  CHECK_FALSE(m.plausible_velocity(1024));
  CHECK(m.plausible_voltage(120));
  CHECK_FALSE(m.plausible_voltage(0));
  CHECK_FALSE(m.plausible_voltage(250));
  CHECK(m.plausible_temperature(85));
  CHECK_FALSE(m.plausible_temperature(200));
}

TEST_CASE("A model's conversions are total: int32 extremes and non-finite angles", "[model]") {
  const ServoModelInfo& m = default_servo_model();
  CHECK(m.ticks_to_deg(std::numeric_limits<std::int32_t>::min()) < -1.8e8);
  CHECK_THAT(m.ticks_to_deg(1024), WithinAbs(-90.0, 1e-12));
  CHECK_FALSE(m.checked_goal_ticks(std::numeric_limits<double>::quiet_NaN()).has_value());
  CHECK_FALSE(m.checked_goal_ticks(-std::numeric_limits<double>::infinity()).has_value());
  CHECK(m.checked_goal_ticks(1e300) == std::uint32_t{4095});
  CHECK(m.checked_goal_ticks(0.0) == std::uint32_t{2048});
  CHECK_THAT(m.velocity_deg_s(100), WithinAbs(137.4, 1e-9));
  CHECK_THAT(m.voltage_v(121), WithinAbs(12.1, 1e-12));
}

TEST_CASE("The detail view's items are in the table, named and converted to the program's units",
          "[model]") {
  const ServoModelInfo& xm = *servo_model_named("xm430-w350");
  const ServoModelInfo& xl = *servo_model_named("xl430-w250");
  auto item = [](std::string_view name) -> const InspectItem& {
    for (const InspectItem& i : inspect_items()) {
      if (i.name == name) return i;
    }
    FAIL("no inspect item " << name);
    return inspect_items().front();
  };
  for (const InspectItem& i : inspect_items()) {
    INFO(i.name);
    CHECK((kXSeriesControlTable.*i.item).present());
    CHECK((kXSeriesControlTable.*i.item).address < kXSeriesControlTable.end());
  }
  // Every item the brief of the detail view names is there, once.
  for (const char* name : {"Model Number",
                           "Firmware Version",
                           "ID",
                           "Baud Rate",
                           "Return Delay Time",
                           "Drive Mode",
                           "Operating Mode",
                           "Temperature Limit",
                           "Max Voltage Limit",
                           "Min Voltage Limit",
                           "PWM Limit",
                           "Current Limit",
                           "Velocity Limit",
                           "Max Position Limit",
                           "Min Position Limit",
                           "Torque Enable",
                           "LED",
                           "Status Return Level",
                           "Hardware Error Status",
                           "Present PWM",
                           "Present Current",
                           "Present Velocity",
                           "Present Position",
                           "Present Input Voltage",
                           "Present Temperature",
                           "Bus Watchdog",
                           "Shutdown"}) {
    INFO(name);
    CHECK(std::count_if(inspect_items().begin(), inspect_items().end(),
                        [&](const InspectItem& i) { return i.name == name; }) == 1);
  }
  CHECK(inspect_value(xm, item("Temperature Limit"), 80) == 80.0);
  CHECK(inspect_unit(xm, item("Temperature Limit")) == "C");
  CHECK(inspect_value(xm, item("Max Voltage Limit"), 160) == Approx(16.0));
  CHECK(inspect_unit(xm, item("Present Input Voltage")) == "V");
  CHECK(inspect_value(xm, item("Baud Rate"), 3) == 1000000.0);
  CHECK(inspect_value(xm, item("Baud Rate"), 9) == 0.0);  // not a baud code
  CHECK(inspect_value(xm, item("Return Delay Time"), 250) == Approx(500.0));
  CHECK(inspect_unit(xm, item("Return Delay Time")) == "us");
  CHECK(inspect_value(xm, item("Present Position"), 2048) == 0.0);
  CHECK(inspect_value(xm, item("Present Position"), 3072) == Approx(90.0));
  CHECK(inspect_unit(xm, item("Min Position Limit")) == "deg");
  CHECK(inspect_value(xm, item("Present Velocity"), -10) == Approx(-10 * 0.229 * 6.0));
  CHECK(inspect_unit(xm, item("Velocity Limit")) == "deg/s");
  CHECK(inspect_value(xm, item("PWM Limit"), 885) == Approx(100.0).epsilon(0.001));
  CHECK(inspect_value(xm, item("Bus Watchdog"), 13) == Approx(260.0));
  CHECK(inspect_value(xm, item("Bus Watchdog"), 255) == -1.0);  // tripped
  // Present Current in mA with a current sensor, Present Load in % without.
  CHECK(inspect_value(xm, item("Present Current"), 100) == Approx(269.0));
  CHECK(inspect_unit(xm, item("Present Current")) == "mA");
  CHECK(inspect_name(xm, item("Present Current")) == "Present Current");
  CHECK(inspect_value(xl, item("Present Current"), 100) == Approx(10.0));
  CHECK(inspect_unit(xl, item("Present Current")) == "%");
  CHECK(inspect_name(xl, item("Present Current")) == "Present Load");
  CHECK_FALSE((xl.items.*item("Current Limit").item).present());
}

// ---- Protocol 1.0 models (AX, MX in 1.0) ------------------------------------------------------

TEST_CASE("The Protocol 1.0 models are in the table with their PING numbers and protocol",
          "[model][protocol1]") {
  const std::pair<const char*, std::uint16_t> expected[] = {
      {"ax-12a", 12}, {"ax-18a", 18}, {"mx-28", 29}, {"mx-64", 310}, {"mx-106", 320}};
  for (const auto& [name, number] : expected) {
    CAPTURE(name);
    const ServoModelInfo* m = servo_model_named(name);
    REQUIRE(m != nullptr);
    CHECK(m->model_number == number);
    CHECK(servo_model_numbered(number) == m);
    CHECK(m->protocol_version == 1.0);
    CHECK_FALSE(m->has_current_sensor);
    CHECK(m->load_sensing() == LoadSensing::LoadPercent);
    CHECK_FALSE(m->supports_fast_read(255));
    CHECK_FALSE(m->features.bus_watchdog);
    CHECK_FALSE(m->features.indirect_addressing);
    CHECK(m->factory.shutdown == 0x24);  // overload, overheating
    CHECK(m->factory.return_delay_2us == 250);
    CHECK(m->firmware_temperature_limit_c == m->factory.temperature_limit_c);
    CHECK(m->no_load_speed_deg_s == m->motor.no_load_rpm * 6.0);
  }
  for (const ServoModelInfo& m : servo_models()) {
    if (m.name.substr(0, 1) == "x") CHECK(m.protocol_version == 2.0);
  }
}

TEST_CASE("Protocol 1.0 control table: the e-manual's addresses and sizes", "[model][protocol1]") {
  for (const char* name : {"ax-12a", "ax-18a", "mx-28", "mx-64", "mx-106"}) {
    CAPTURE(name);
    const ControlTable& t = servo_model_named(name)->items;
    CHECK(t.model_number == ControlItem{0, 2});
    CHECK(t.firmware_version == ControlItem{2, 1});
    CHECK(t.id == ControlItem{3, 1});
    CHECK(t.baud_rate == ControlItem{4, 1});
    CHECK(t.return_delay_time == ControlItem{5, 1});
    CHECK(t.min_position_limit == ControlItem{6, 2});  // CW Angle Limit
    CHECK(t.max_position_limit == ControlItem{8, 2});  // CCW Angle Limit
    CHECK(t.temperature_limit == ControlItem{11, 1});
    CHECK(t.min_voltage_limit == ControlItem{12, 1});
    CHECK(t.max_voltage_limit == ControlItem{13, 1});
    CHECK(t.status_return_level == ControlItem{16, 1});
    CHECK(t.shutdown == ControlItem{18, 1});
    CHECK(t.torque_enable == ControlItem{24, 1});
    CHECK(t.led == ControlItem{25, 1});
    CHECK(t.goal_position == ControlItem{30, 2});
    CHECK(t.profile_velocity == ControlItem{32, 2});  // Moving Speed
    CHECK(t.present_position == ControlItem{36, 2});
    CHECK(t.present_velocity == ControlItem{38, 2});  // Present Speed
    CHECK(t.present_current == ControlItem{40, 2});   // Present Load
    CHECK(t.present_input_voltage == ControlItem{42, 1});
    CHECK(t.present_temperature == ControlItem{43, 1});
    CHECK(t.moving == ControlItem{46, 1});
    CHECK(t.ram_start == 24);
    // What Protocol 1.0 does not have.
    CHECK_FALSE(t.operating_mode.present());
    CHECK_FALSE(t.hardware_error_status.present());
    CHECK_FALSE(t.bus_watchdog.present());
    CHECK_FALSE(t.current_limit.present());
    CHECK_FALSE(t.indirect_data_1.present());
  }
  CHECK(servo_model_named("ax-12a")->items.end() == 50);
  CHECK(servo_model_named("mx-28")->items.end() == 74);
  // The X-series layout is untouched.
  CHECK(servo_model_named("xm430-w350")->items.goal_position == kXSeriesControlTable.goal_position);
  CHECK(servo_model_named("xm430-w350")->items.end() == 252);
}

TEST_CASE("AX positions: 0..1023 over 300 deg, 512 the centre, MX: 0..4095 over 360 deg",
          "[model][protocol1]") {
  const ServoModelInfo& ax = *servo_model_named("ax-12a");
  CHECK(ax.ranges.position_min_ticks == 0);
  CHECK(ax.ranges.position_max_ticks == 1023);
  CHECK(ax.units.centre_tick == 512);
  CHECK_THAT(ax.units.deg_per_tick(), WithinAbs(300.0 / 1024.0, 1e-12));  // 0.29 deg
  CHECK_THAT(ax.ticks_to_deg(512), WithinAbs(0.0, 1e-12));
  CHECK_THAT(ax.ticks_to_deg(0), WithinAbs(-150.0, 1e-9));
  CHECK_THAT(ax.ticks_to_deg(1024), WithinAbs(150.0, 1e-9));
  CHECK(*ax.checked_goal_ticks(0.0) == 512);
  CHECK(*ax.checked_goal_ticks(90.0) == 512 + 307);  // 90 / 0.293 = 307.2
  CHECK(*ax.checked_goal_ticks(200.0) == 1023);      // clamped to the range
  CHECK(*ax.checked_goal_ticks(-200.0) == 0);
  CHECK_FALSE(ax.checked_goal_ticks(std::numeric_limits<double>::quiet_NaN()).has_value());
  CHECK(ax.plausible_position(1023));
  CHECK_FALSE(ax.plausible_position(1024));
  const ServoModelInfo& mx = *servo_model_named("mx-64");
  CHECK(mx.ranges.position_max_ticks == 4095);
  CHECK(mx.units.centre_tick == 2048);
  CHECK_THAT(mx.units.deg_per_tick(), WithinAbs(360.0 / 4096.0, 1e-12));
  CHECK(*mx.checked_goal_ticks(-1000.0) == 0);
}

TEST_CASE("Protocol 1.0 Present Load is in 0.1 %, never a current", "[model][protocol1]") {
  const ServoModelInfo& ax = *servo_model_named("ax-12a");
  CHECK_FALSE(ax.current_ma(100).has_value());
  CHECK_THAT(*ax.load_percent(-512), WithinAbs(-51.2, 1e-9));
  CHECK(ax.plausible_current(1023));
  CHECK_FALSE(ax.plausible_current(1024));
  CHECK(ax.plausible_voltage(120));
  CHECK_FALSE(ax.plausible_voltage(0));
  CHECK(ax.max_current_ma == 0.0);
}
