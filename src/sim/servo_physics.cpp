// The simulated servo's physics: the position profile, the following lag, current, heat,
// latched hardware errors and the Bus Watchdog, advanced by step() and mirrored into the table.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "servo_internals.hpp"
#include "snake/sim/simulated_servo.hpp"

namespace snake::sim {

using namespace internal;

// ---- Physics -------------------------------------------------------------------------------

bool SimulatedServo::position_mode() const {
  const std::uint8_t mode = table_[xs.operating_mode.address];
  return mode == 3 || mode == 4 || mode == 5;
}

double SimulatedServo::target_ticks() const {
  return static_cast<double>(goal_position_ticks());
}

double SimulatedServo::max_velocity_ticks_s() const {
  const double motor = std::min(
      layout_->spec->motor.no_load_rpm * kTicksPerRev / 60.0,
      static_cast<double>(get(table_, xs.velocity_limit.address, 4, false)) * kVelocityUnitTicksS);
  const auto profile = get(table_, xs.profile_velocity.address, 4, false);
  if (profile == 0) return motor;
  return std::min(motor, static_cast<double>(profile) * kVelocityUnitTicksS);
}

double SimulatedServo::max_accel_ticks_s2() const {
  const auto velocity = get(table_, xs.profile_velocity.address, 4, false);
  const auto accel = get(table_, xs.profile_acceleration.address, 4, false);
  if (velocity == 0 || accel == 0) return kMotorAccelTicksS2;
  return std::min(kMotorAccelTicksS2, static_cast<double>(accel) * kAccelUnitTicksS2);
}

double SimulatedServo::current_limit_ma() const {
  const ServoModelInfo& spec = *layout_->spec;
  if (!spec.has_current_sensor) return spec.motor.stall_current_ma;
  return static_cast<double>(get(table_, xs.current_limit.address, 2, false)) *
         spec.units.current_ma_per_unit;
}

void SimulatedServo::stop_profile() {
  profile_ticks_ = position_ticks_;
  profile_velocity_ = 0.0;
  profile_accel_ = 0.0;
}

bool SimulatedServo::at_rest() const {
  if (forced_overheat_) return false;
  if (!torque_enabled()) return true;
  return table_[xs.bus_watchdog.address] == 0 && profile_velocity_ == 0.0 &&
         (!position_mode() || profile_ticks_ == target_ticks()) &&
         std::abs(position_ticks_ - profile_ticks_) < 1e-6;
}

void SimulatedServo::latch(std::uint8_t bits) {
  std::uint8_t& status = table_[xs.hardware_error_status.address];
  status = static_cast<std::uint8_t>(status | bits);
  if ((bits & table_[xs.shutdown.address]) != 0 && torque_enabled()) {
    table_[xs.torque_enable.address] = 0;
    stop_profile();
  }
}

void SimulatedServo::integrate(double h) {
  time_s_ += h;
  const bool torque = torque_enabled();
  const double old_position = position_ticks_;

  if (!torque) {
    stop_profile();  // the shaft stays where it is
  } else if (!position_mode()) {
    profile_velocity_ = 0.0;
    profile_accel_ = 0.0;
  } else {
    // Time-optimal bounded-acceleration tracking: aim for the fastest velocity that can still
    // brake to the goal (and no faster than lands on it this step), change velocity by at most
    // a*h. A goal changed mid-move starts from the present profile velocity, so the velocity
    // stays continuous. Semi-implicit Euler keeps the discrete braking inside the continuous
    // braking curve, so the profile neither overshoots nor hunts around the goal.
    const double goal = target_ticks();
    const double v_max = max_velocity_ticks_s();
    const double a_max = max_accel_ticks_s2();
    const double d = goal - profile_ticks_;
    const double v = profile_velocity_;
    const double speed = std::min({v_max, std::sqrt(2.0 * a_max * std::abs(d)), std::abs(d) / h});
    const double v_want = std::copysign(speed, d);
    const double v_new = v + std::clamp(v_want - v, -a_max * h, a_max * h);
    const double p_new = profile_ticks_ + v_new * h;
    const double left = goal - p_new;
    const bool crossed = left * d <= 0.0 || std::abs(left) < 1e-6;
    if (crossed && std::abs(v_new) <= a_max * h * 1.0001) {
      profile_ticks_ = goal;
      profile_velocity_ = 0.0;
      profile_accel_ = (0.0 - v) / h;
    } else {
      profile_ticks_ = p_new;
      profile_velocity_ = v_new;
      profile_accel_ = (v_new - v) / h;
    }
  }

  if (torque) {
    position_ticks_ += (profile_ticks_ - position_ticks_) * (1.0 - std::exp(-h / kFollowingLagS));
  }
  velocity_ticks_s_ = (position_ticks_ - old_position) / h;
  current_ma_ = torque ? load_ma_ + body_load_ma_ + kAccelMaPerTickS2 * profile_accel_ +
                             kErrorMaPerTick * (profile_ticks_ - position_ticks_)
                       : 0.0;

  const double amps = current_ma_ / 1000.0;
  double heating = kHeatCPerA2S * config_.heat_scale * amps * amps -
                   (temperature_c_ - ambient_c_) / kCoolingTauS;
  if (forced_overheat_) heating += kForcedHeatCPerS;
  temperature_c_ += heating * h;
  const double temperature_limit = table_[xs.temperature_limit.address];
  if (forced_overheat_ && temperature_c_ > temperature_limit + kForcedOvershootC) {
    forced_overheat_ = false;
  }

  std::uint8_t errors = 0;
  if (static_cast<double>(std::llround(temperature_c_)) > temperature_limit) {
    errors |= static_cast<std::uint8_t>(dxl2::HardwareError::Overheating);
  }
  if (std::abs(current_ma_) > current_limit_ma()) {
    overload_s_ += h;
    if (overload_s_ > kOverloadS)
      errors |= static_cast<std::uint8_t>(dxl2::HardwareError::Overload);
  } else {
    overload_s_ = 0.0;
  }
  const auto volts_10 = std::llround(input_voltage_v_ * 10.0);
  if (volts_10 > get(table_, xs.max_voltage_limit.address, 2, false) ||
      volts_10 < get(table_, xs.min_voltage_limit.address, 2, false)) {
    errors |= static_cast<std::uint8_t>(dxl2::HardwareError::InputVoltage);
  }
  if (errors != 0) latch(errors);

  const std::uint8_t watchdog = table_[xs.bus_watchdog.address];
  if (torque_enabled() && !watchdog_tripped_ && watchdog != 0 && watchdog != kWatchdogTripped &&
      time_s_ - last_traffic_s_ > watchdog * kWatchdogUnitS) {
    // The firmware stops the servo where it is: the goal becomes the present position (and
    // stays so, the goal items being read-only until Bus Watchdog is written 0).
    watchdog_tripped_ = true;
    stop_profile();
    put(table_, xs.goal_position.address, xs.goal_position.size, std::llround(position_ticks_));
    table_[xs.bus_watchdog.address] = kWatchdogTripped;
  }
}

void SimulatedServo::step(double dt_s) {
  if (!(dt_s > 0.0)) return;
  double remaining = dt_s;
  while (remaining > 1e-12) {
    const double h = std::min(remaining, at_rest() ? kRestStepS : kMaxStepS);
    integrate(h);
    remaining -= h;
  }
  // 53 random bits -> [0, 1): the same on every platform, unlike the standard distributions.
  const double unit = static_cast<double>(rng_() >> 11) * 0x1.0p-53;
  noise_ma_ = (2.0 * unit - 1.0) * kNoiseMa;
  sync_table();
}

void SimulatedServo::sync_table() {
  const ServoModelInfo& spec = *layout_->spec;
  const bool torque = torque_enabled();
  put(table_, xs.realtime_tick.address, 2, std::llround(time_s_ * 1000.0) % 32768);

  const double current = (torque ? current_ma_ : 0.0) + noise_ma_;
  if (spec.has_current_sensor) {
    put(table_, xs.present_current.address, 2,
        round_to(current / spec.units.current_ma_per_unit, -32768, 32767));
  } else {
    // Present Load: 0.1 % of the stall current.
    put(table_, xs.present_current.address, 2,
        round_to(current / spec.motor.stall_current_ma * 1000.0, -1000, 1000));
  }
  put(table_, xs.present_velocity.address, 4,
      round_to(velocity_ticks_s_ / kVelocityUnitTicksS, kI32Min, kI32Max));
  put(table_, xs.present_position.address, 4, round_to(position_ticks_, kI32Min, kI32Max));
  put(table_, xs.velocity_trajectory.address, 4,
      round_to(profile_velocity_ / kVelocityUnitTicksS, kI32Min, kI32Max));
  put(table_, xs.position_trajectory.address, 4, round_to(profile_ticks_, kI32Min, kI32Max));
  put(table_, xs.present_input_voltage.address, 2, round_to(input_voltage_v_ * 10.0, 0, 0xFFFF));
  put(table_, xs.present_temperature.address, 1, round_to(temperature_c_, 0, 255));

  const double no_load = spec.motor.no_load_rpm * kTicksPerRev / 60.0;
  const auto pwm_limit = get(table_, xs.pwm_limit.address, 2, false);
  put(table_, xs.present_pwm.address, 2,
      torque
          ? round_to(885.0 * (velocity_ticks_s_ / no_load + current / spec.motor.stall_current_ma),
                     -pwm_limit, pwm_limit)
          : 0);

  const bool profiling =
      torque && position_mode() && (profile_velocity_ != 0.0 || profile_ticks_ != target_ticks());
  const double threshold =
      static_cast<double>(get(table_, xs.moving_threshold.address, 4, false)) * kVelocityUnitTicksS;
  table_[xs.moving.address] = profiling || std::abs(velocity_ticks_s_) > threshold ? 1 : 0;
  std::uint8_t status = 0;
  if (!profiling && std::abs(target_ticks() - position_ticks_) <= kInPositionTicks) status |= 0x01;
  if (profiling) status |= 0x02;
  const auto velocity = get(table_, xs.profile_velocity.address, 4, false);
  const auto accel = get(table_, xs.profile_acceleration.address, 4, false);
  // Bits 4-5, profile type: 3 trapezoidal, 1 rectangular, 0 step (no profile).
  if (velocity != 0) status |= accel != 0 ? 0x30 : 0x10;
  table_[xs.moving_status.address] = status;
}

}  // namespace snake::sim
