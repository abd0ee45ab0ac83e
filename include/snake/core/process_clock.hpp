#pragma once

namespace snake {

/// The process's one monotonic time base: seconds on the steady clock since the first call in this
/// process. The control loop, the real bus's reply stamps and the watchdogs all read this clock
/// (or, in tests and the dry run, a virtual clock passed in its place), so ages never go
/// negative and no watchdog fires late by a start-up time. Any thread.
double process_seconds();

}  // namespace snake
