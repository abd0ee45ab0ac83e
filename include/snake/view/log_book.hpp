#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>

#include "snake/control/tick_record.hpp"

namespace snake {

/// One line of the run's log, as the UI keeps it.
struct LogEntry {
  double t_s = 0.0;
  std::uint64_t tick = 0;
  EventKind kind = EventKind::Info;
  std::string text;
};

/// The whole run's log for the console: every control event, in order, kept by the UI thread
/// (fed from ControlLoop::pop_event()), so nothing scrolls away for good. Bounded: past
/// kMaxEntries the oldest lines are dropped and counted (the recording keeps them all).
class LogBook {
 public:
  static constexpr std::size_t kMaxEntries = 50000;

  void add(const ControlEvent& event);
  std::size_t size() const { return entries_.size(); }
  /// Oldest first.
  const LogEntry& at(std::size_t index) const { return entries_[index]; }
  /// Lines dropped at the front to stay within kMaxEntries.
  std::uint64_t dropped() const { return dropped_; }
  /// Lines ever added (size() + dropped()).
  std::uint64_t total() const { return entries_.size() + dropped_; }

 private:
  std::deque<LogEntry> entries_;
  std::uint64_t dropped_ = 0;
};

}  // namespace snake
