#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "snake/bus/servo_bus.hpp"
#include "snake/control/event_buffer.hpp"
#include "snake/control/loop_config.hpp"
#include "snake/model/robot_model.hpp"

namespace snake {

/// What the supervisor sees of one tick.
struct SupervisorInput {
  double now_s = 0.0;
  double period_s = 0.0;
  std::span<const ServoFeedback> feedback;
  bool torque_on = false;  ///< the servos hold or move: feedback matters now
  bool latched = false;    ///< already in Fault or EStop
  bool running = false;    ///< a gait plays (Running)
};

/// Its verdict: a fault to latch, or a controlled stop to begin, with the reason.
struct SupervisorVerdict {
  bool fault = false;
  bool stop = false;
  /// The module whose hardware error is the fault, -1 when the fault is something else.
  int hardware_module = -1;
  std::array<char, ControlEvent::kTextCapacity> why{};
};

/// Writes what is wrong with a servo in hardware error and what fixes it, e.g. "servo id 3
/// (module 2) hardware error 0x04 (overheating, 82 C; the firmware's limit is 80 C): let it cool
/// below 80 C, then servo.reboot 3". `has` goes between the module and "hardware error" ("",
/// "still has"); `firmware_limit_c` <= 0 when unknown. Allocates nothing. Returns `out`.
const char* describe_servo_error(std::span<char> out, int id, std::size_t module,
                                 const ServoFeedback& feedback, double firmware_limit_c,
                                 const char* has = "");

/// The watchdogs and protections over the servos' feedback: hardware errors, stale readings,
/// temperature and current (warn, derate the gait's amplitude as they rise, stop before the
/// firmware cuts torque). Pure: a function of its state and the tick's feedback.
class Supervisor {
 public:
  static constexpr double kMinDerate = 0.5;  ///< amplitude factor just before a thermal stop

  Supervisor(const RobotModel& robot, const LoopConfig& config);

  /// The firmware's Temperature Limit of the robot's servo model (its factory value), deg C;
  /// 0 when the model is unknown.
  double firmware_temperature_limit_c() const { return firmware_limit_c_; }

  SupervisorVerdict check(const SupervisorInput& in, EventBuffer& events);

  /// Arming and clearing a fault forget which hardware errors were reported; a reboot forgets
  /// one servo's.
  void forget_hardware_errors();
  void forget_hardware_error(std::size_t module) { hardware_reported_[module] = 0; }

  double derate() const { return derate_; }
  bool thermal_warning() const { return thermal_warned_; }
  bool current_warning() const { return current_warned_; }
  /// Too hot or loaded to start a gait at all.
  bool refuses_start() const { return derate_ <= kMinDerate; }

 private:
  const RobotModel& robot_;
  const LoopConfig& config_;
  std::vector<double> current_filtered_;
  std::vector<std::uint8_t> hardware_reported_;
  double firmware_limit_c_ = 0.0;
  double derate_ = 1.0;
  bool thermal_warned_ = false;
  bool current_warned_ = false;
};

}  // namespace snake
