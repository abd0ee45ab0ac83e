#pragma once

#include <cstdint>

#include "snake/control/control_loop.hpp"

namespace snake {

/// How a runner keeps time.
enum class LoopTime {
  Real,     ///< the process clock: periods are measured, late ticks are overruns
  Virtual,  ///< tick k happens at k / rate exactly (the dry run: deterministic under its seed)
};

/// Calls ControlLoop::tick at a fixed rate. In real time it sleeps until each deadline (woken
/// at once by a stop), passes the measured period (so the gait's time is the clock's, whatever
/// the rate achieved), counts a missed deadline as an overrun and skips it rather than making it
/// up in a burst, and warns once when the rate cannot be held, with the rate the tick (the bus)
/// sustains. In virtual time it does not sleep unless asked to pace the ticks to real time.
/// Control thread only.
class LoopRunner {
 public:
  LoopRunner(ControlLoop& loop, LoopTime time, bool pace_to_real_time = true);

  /// Waits for the next deadline (or a stop) and runs one tick.
  void step();
  /// Seconds of run time so far (the last tick's time minus the first's).
  double elapsed_s() const { return last_now_s_ - start_s_; }
  /// Run time at which the next tick is due.
  double next_tick_s() const {
    return time_ == LoopTime::Virtual ? static_cast<double>(ticks_) * period_s_
                                      : deadline_s_ - start_s_;
  }
  std::uint64_t ticks() const { return ticks_; }
  /// Sets the time the first tick is measured from (the loop's start()).
  void set_start(double start_s);

 private:
  ControlLoop& loop_;
  LoopTime time_;
  bool pace_;
  double period_s_;
  double start_s_ = 0.0;
  double real_epoch_s_ = 0.0;  ///< process time of the first virtual tick (pacing)
  double deadline_s_ = 0.0;
  double last_now_s_ = 0.0;
  std::uint64_t ticks_ = 0;
  // The once-per-run "cannot hold the rate" warning, over windows of about a second.
  double window_start_s_ = 0.0;
  std::uint64_t window_ticks_ = 0;
  std::uint64_t window_overruns_ = 0;
  double window_busy_s_ = 0.0;
  bool rate_warned_ = false;
};

}  // namespace snake
