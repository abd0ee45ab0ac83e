#pragma once

namespace snake {

/// The gait's own accumulated time. Speed and direction scale how fast it advances, so changing
/// them changes how fast the wave travels but never where it is: the body cannot jump.
class GaitClock {
 public:
  /// Advances by `dt_s` seconds of wall time at the current speed and direction; returns the
  /// signed step of gait time, the one WavePhase::advance takes.
  double advance(double dt_s) {
    const double step = dt_s * speed_ * direction_;
    time_s_ += step;
    return step;
  }

  double time_s() const { return time_s_; }
  double speed() const { return speed_; }
  int direction() const { return direction_; }

  void set_speed(double speed) { speed_ = speed < 0.0 ? 0.0 : speed; }
  void set_direction(int direction) { direction_ = direction < 0 ? -1 : 1; }
  void reverse() { direction_ = -direction_; }
  void reset(double time_s = 0.0) { time_s_ = time_s; }

 private:
  double time_s_ = 0.0;
  double speed_ = 1.0;
  int direction_ = 1;
};

}  // namespace snake
