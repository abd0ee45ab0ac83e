// The fixed-rate runner of control ticks, real or virtual time, and ControlLoop::run on top.
#include "snake/control/loop_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>

#include "snake/core/process_clock.hpp"

namespace snake {
namespace {

/// The period a tick may integrate at most: after a long stall the gait and the limiter move as
/// if at most this much time had passed, never a jump.
double max_period_s(double nominal_s) {
  return std::max(4.0 * nominal_s, 0.05);
}

}  // namespace

void ControlLoop::wait_until(double deadline_s) {
  const double wait_s = deadline_s - process_seconds();
  if (wait_s <= 0.0) return;
  std::unique_lock<std::mutex> lock(wake_mutex_);
  wake_.wait_for(lock, std::chrono::duration<double>(wait_s), [this] {
    return estop_requested_.load(std::memory_order_acquire) ||
           quit_requested_.load(std::memory_order_acquire);
  });
}

LoopRunner::LoopRunner(ControlLoop& loop, LoopTime time, bool pace_to_real_time)
    : loop_(loop), time_(time), pace_(pace_to_real_time), period_s_(1.0 / loop.rate_hz()) {
  set_start(time == LoopTime::Real ? process_seconds() : 0.0);
  real_epoch_s_ = process_seconds();
}

void LoopRunner::set_start(double start_s) {
  start_s_ = start_s;
  last_now_s_ = start_s;
  deadline_s_ = start_s;
  window_start_s_ = start_s;
}

void LoopRunner::step() {
  if (time_ == LoopTime::Virtual) {
    const double ideal = start_s_ + static_cast<double>(ticks_) * period_s_;
    // Paced to real time without letting the real clock into the run's own time.
    if (pace_) loop_.wait_until(real_epoch_s_ + ideal - start_s_);
    loop_.tick(ideal, period_s_, 0.0);
    last_now_s_ = ideal;
    ++ticks_;
    return;
  }

  loop_.wait_until(deadline_s_);
  const double now = process_seconds();
  const bool woken_early = now < deadline_s_;  // a stop: tick now, keep the schedule
  const double late = std::max(0.0, now - deadline_s_);
  if (late > period_s_) {
    // A missed deadline is counted and skipped, never made up in a burst.
    loop_.count_overrun();
    ++window_overruns_;
    deadline_s_ = now;
  }
  const double period = std::clamp(now - last_now_s_, 0.0, max_period_s(period_s_));
  loop_.tick(now, ticks_ == 0 ? period_s_ : period, late);
  const double end = process_seconds();
  loop_.set_heartbeat(end);
  window_busy_s_ += end - now;
  ++window_ticks_;
  last_now_s_ = now;
  ++ticks_;
  if (!woken_early) deadline_s_ += period_s_;

  if (end - window_start_s_ >= 1.0) {
    // More than a fifth of the ticks late for a whole second: the rate cannot be held. Say so
    // once, with what the tick itself costs (almost all of it is the bus cycle).
    if (!rate_warned_ && window_overruns_ * 5 > window_ticks_) {
      rate_warned_ = true;
      const double per_tick = window_busy_s_ / static_cast<double>(window_ticks_);
      char text[ControlEvent::kTextCapacity];
      std::snprintf(text, sizeof text,
                    "cannot hold %.0f Hz: %llu of %llu ticks late in the last second; a tick "
                    "(the bus cycle) takes %.2f ms, so about %.0f Hz is sustainable",
                    loop_.rate_hz(), static_cast<unsigned long long>(window_overruns_),
                    static_cast<unsigned long long>(window_ticks_), per_tick * 1e3,
                    per_tick > 0.0 ? 1.0 / per_tick : 0.0);
      loop_.note(EventKind::Warning, text, now);
    }
    window_start_s_ = end;
    window_ticks_ = 0;
    window_overruns_ = 0;
    window_busy_s_ = 0.0;
  }
}

std::uint64_t ControlLoop::run(const std::atomic<bool>& keep_going) {
  LoopRunner runner(*this, LoopTime::Real);
  while (true) {
    runner.step();
    const bool asked = quit_requested() || !keep_going.load(std::memory_order_acquire);
    if (asked) {
      // Quitting stops as the stop policy says; it does not wait for a ramp.
      const double now = process_seconds();
      if (state() != MotionState::Disarmed) core_.latch_estop(now, "console quitting");
      tick(now, 1.0 / config_.rate_hz, 0.0);  // the stop frame
      break;
    }
  }
  return runner.ticks() + 1;
}

}  // namespace snake
