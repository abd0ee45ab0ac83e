#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "snake/bus/servo_bus.hpp"
#include "snake/control/control_core.hpp"
#include "snake/control/loop_snapshot.hpp"
#include "snake/control/tick_record.hpp"

namespace snake {

/// Describes each tick for the outside: the UI's snapshot (timing statistics, bus rates, the
/// newest events) and the recording's row. Control thread only; allocation-free once sized.
class Telemetry {
 public:
  Telemetry(std::size_t modules, std::size_t max_params);

  /// Adds an event to the snapshot's ring.
  void add_event(const ControlEvent& event);
  /// Fills the snapshot from the core and the bus after a tick.
  void describe(const ControlCore& core, const ServoBus& bus, double t_s, double now_s,
                double late_s, std::uint64_t tick, std::uint64_t overruns,
                std::uint64_t commands_refused);
  /// Fills `record` from the snapshot just described (sized by the caller).
  void fill_record(TickRecord& record, double late_s) const;

  const LoopSnapshot& snapshot() const { return snapshot_; }
  LoopSnapshot& snapshot() { return snapshot_; }

 private:
  LoopSnapshot snapshot_;
  std::array<double, 512> late_history_{};
  std::size_t late_count_ = 0;
  double mean_interval_s_ = 0.0;
  double measured_rate_hz_ = 0.0;
  double last_tick_s_ = -1.0;
  double bus_window_start_s_ = 0.0;
  std::uint64_t bus_replies_at_window_ = 0;
  std::uint64_t bus_errors_at_window_ = 0;
};

}  // namespace snake
