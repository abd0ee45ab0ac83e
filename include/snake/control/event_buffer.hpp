#pragma once

#include <array>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <span>

#include "snake/control/tick_record.hpp"

namespace snake {

/// The events one control tick emits, fixed-size so the tick never allocates. The loop drains it
/// into the log, the recording and the headless printer after every tick. Should a tick ever
/// emit more than it holds, the last slot says how many were lost (never silent).
class EventBuffer {
 public:
  static constexpr std::size_t kCapacity = 96;

  /// The time (seconds since the run started) and tick the next events carry.
  void stamp(double t_s, std::uint64_t tick) {
    t_s_ = t_s;
    tick_ = tick;
  }
  void add(EventKind kind, const char* format, ...) __attribute__((format(printf, 3, 4)));
  void vadd(EventKind kind, const char* format, va_list args);

  std::span<const ControlEvent> events() const { return {events_.data(), count_}; }
  void clear() {
    count_ = 0;
    lost_ = 0;
  }

 private:
  std::array<ControlEvent, kCapacity> events_{};
  std::size_t count_ = 0;
  std::size_t lost_ = 0;
  double t_s_ = 0.0;
  std::uint64_t tick_ = 0;
};

}  // namespace snake
