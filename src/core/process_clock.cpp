// The one monotonic clock of the process (see process_clock.hpp).
#include "snake/core/process_clock.hpp"

#include <chrono>

namespace snake {

double process_seconds() {
  using Clock = std::chrono::steady_clock;
  static const Clock::time_point epoch = Clock::now();
  return std::chrono::duration<double>(Clock::now() - epoch).count();
}

}  // namespace snake
