// The safety supervisor's checks over servo feedback: hardware errors, staleness, heat, current.
#include "snake/control/supervisor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string_view>

#include "snake/bus/protocol.hpp"
#include "snake/model/servo_model.hpp"

namespace snake {
namespace {

constexpr double kWarnBelowLimitC = 10.0;  ///< warn at the temperature limit minus this
constexpr double kStopBelowLimitC = 5.0;   ///< stop the gait at the limit minus this
constexpr double kCurrentWarnShare = 0.8;  ///< warn at this share of the current limit
constexpr double kDerateSlewPerS = 0.5;    ///< how fast derating changes (no jumps)

/// 1 below `start`, falling linearly to kMinDerate at `end`.
double derate_between(double value, double start, double end) {
  if (value <= start) return 1.0;
  if (value >= end) return Supervisor::kMinDerate;
  return 1.0 - (1.0 - Supervisor::kMinDerate) * (value - start) / (end - start);
}

template <typename... Args>
void say(SupervisorVerdict& v, const char* format, Args... args) {
  std::snprintf(v.why.data(), v.why.size(), format, args...);
}

}  // namespace

const char* describe_servo_error(std::span<char> out, int id, std::size_t module,
                                 const ServoFeedback& f, double firmware_limit_c, const char* has) {
  if (out.empty()) return out.data();
  // The names of the bits, joined without allocating ("overheating, overload").
  std::array<char, 96> bits{};
  std::size_t used = 0;
  auto append = [&](std::string_view text) {
    const std::size_t n = std::min(text.size(), bits.size() - 1 - used);
    std::copy_n(text.data(), n, bits.data() + used);
    used += n;
    bits[used] = '\0';
  };
  for (const dxl2::HardwareError bit : dxl2::kHardwareErrors) {
    if (!dxl2::has_hardware_error(f.hardware_error, bit)) continue;
    if (used != 0) append(", ");
    append(dxl2::hardware_error_name(bit));
  }
  if (used == 0) append(f.hardware_error == 0 ? "alert, not yet decoded" : "unnamed bits");
  const bool overheating =
      dxl2::has_hardware_error(f.hardware_error, dxl2::HardwareError::Overheating);
  const bool limit_known = overheating && firmware_limit_c > 0.0;
  // The firmware latches overheating again at once, after a reboot too, while Present
  // Temperature is above its limit: rebooting helps only once the servo has cooled.
  std::array<char, 64> remedy{};
  if (limit_known && f.temperature_c > firmware_limit_c) {
    std::snprintf(remedy.data(), remedy.size(),
                  "let it cool to %.0f C or below, then servo.reboot %d", firmware_limit_c, id);
  } else {
    std::snprintf(remedy.data(), remedy.size(), "reboot it with servo.reboot %d", id);
  }
  std::array<char, 64> heat{};
  if (limit_known) {
    std::snprintf(heat.data(), heat.size(), ", %.0f C; the firmware's limit is %.0f C",
                  f.temperature_c, firmware_limit_c);
  }
  std::snprintf(out.data(), out.size(),
                "servo id %d (module %zu)%s%s hardware error 0x%02x (%s%s): %s", id, module,
                has[0] != '\0' ? " " : "", has, f.hardware_error, bits.data(), heat.data(),
                remedy.data());
  return out.data();
}

Supervisor::Supervisor(const RobotModel& robot, const LoopConfig& config)
    : robot_(robot),
      config_(config),
      current_filtered_(robot.module_count(), 0.0),
      hardware_reported_(robot.module_count(), 0) {
  if (const ServoModelInfo* model = servo_model_named(robot.servo_model)) {
    firmware_limit_c_ = model->firmware_temperature_limit_c;
  }
}

void Supervisor::forget_hardware_errors() {
  std::fill(hardware_reported_.begin(), hardware_reported_.end(), 0);
}

SupervisorVerdict Supervisor::check(const SupervisorInput& in, EventBuffer& events) {
  SupervisorVerdict v;
  const std::span<const ServoFeedback> fb = in.feedback;
  const std::size_t count = std::min(fb.size(), hardware_reported_.size());

  // Hardware errors: the firmware has cut (or is about to cut) that servo's torque.
  for (std::size_t n = 0; n < count; ++n) {
    const bool bad = fb[n].alert || fb[n].hardware_error != 0;
    if (!bad || hardware_reported_[n]) continue;
    hardware_reported_[n] = 1;
    const int id = robot_.modules[n].servo_id;
    if (in.torque_on && !in.latched && !v.fault) {
      v.fault = true;
      v.hardware_module = static_cast<int>(n);
      describe_servo_error(v.why, id, n, fb[n], firmware_limit_c_);
    } else {
      std::array<char, ControlEvent::kTextCapacity> what{};
      events.add(EventKind::Warning, "%s",
                 describe_servo_error(what, id, n, fb[n], firmware_limit_c_));
    }
  }

  // Stale or impossible feedback while torque is on: the robot is moving blind.
  if (in.torque_on && !in.latched && !v.fault) {
    for (std::size_t n = 0; n < count; ++n) {
      const double age = in.now_s - fb[n].last_ok_s;
      const int id = robot_.modules[n].servo_id;
      if (fb[n].implausible) {
        v.fault = true;
        say(v, "servo id %d (module %zu) reports an impossible position", id, n);
        break;
      }
      if (!fb[n].stale || age <= config_.stale_timeout_s) continue;
      v.fault = true;
      say(v, "no feedback from servo id %d (module %zu) for %.0f ms (limit %.0f ms)", id, n,
          age * 1e3, config_.stale_timeout_s * 1e3);
      break;
    }
  }

  // Thermal and current protection: warn, derate the amplitude, stop before the firmware does.
  const double limit_c = robot_.temperature_limit_c;
  const double limit_ma = robot_.current_limit_ma;
  double hottest = -1e9, most_current = 0.0;
  std::size_t hottest_module = 0, current_module = 0;
  const double alpha = std::min(1.0, in.period_s / config_.current_filter_s);
  for (std::size_t n = 0; n < count; ++n) {
    if (fb[n].stale || fb[n].implausible) continue;
    if (fb[n].current_sensed) {
      current_filtered_[n] += alpha * (std::abs(fb[n].current_ma) - current_filtered_[n]);
    }
    if (fb[n].temperature_c > hottest) {
      hottest = fb[n].temperature_c;
      hottest_module = n;
    }
    if (current_filtered_[n] > most_current) {
      most_current = current_filtered_[n];
      current_module = n;
    }
  }
  const bool hot = hottest >= limit_c - kWarnBelowLimitC;
  const bool loaded = most_current >= kCurrentWarnShare * limit_ma;
  if (hot && !thermal_warned_) {
    events.add(EventKind::Warning, "module %zu at %.0f C (limit %.0f C): derating the gait",
               hottest_module, hottest, limit_c);
  }
  if (loaded && !current_warned_) {
    events.add(EventKind::Warning, "module %zu draws %.0f mA (limit %.0f mA): derating",
               current_module, most_current, limit_ma);
  }
  thermal_warned_ = hot;
  current_warned_ = loaded;
  const double wanted =
      std::min(derate_between(hottest, limit_c - kWarnBelowLimitC, limit_c - kStopBelowLimitC),
               derate_between(most_current, kCurrentWarnShare * limit_ma, limit_ma));
  const double max_change = kDerateSlewPerS * in.period_s;
  derate_ = wanted < derate_ ? std::max(wanted, derate_ - max_change)
                             : std::min(wanted, derate_ + max_change);
  if (in.running && !v.fault) {
    if (hottest >= limit_c - kStopBelowLimitC) {
      v.stop = true;
      say(v, "module %zu at %.0f C: stopping before the firmware cuts torque", hottest_module,
          hottest);
    } else if (most_current >= limit_ma) {
      v.stop = true;
      say(v, "module %zu draws %.0f mA: stopping", current_module, most_current);
    }
  }
  return v;
}

}  // namespace snake
