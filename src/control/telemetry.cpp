// The snapshot and the recording row of each tick: timing statistics, bus rates, events.
#include "snake/control/telemetry.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>

namespace snake {

Telemetry::Telemetry(std::size_t modules, std::size_t max_params) {
  LoopSnapshot& s = snapshot_;
  s.param_value.assign(max_params, 0.0);
  s.param_target.assign(max_params, 0.0);
  s.desired_deg.assign(modules, 0.0);
  s.goal_deg.assign(modules, 0.0);
  s.feedback.assign(modules, ServoFeedback{});
  s.clamp_bits.assign(modules, 0);
  s.torque_expected.assign(modules, 0);
}

void Telemetry::add_event(const ControlEvent& e) {
  // The snapshot keeps the newest kEvents, oldest first.
  auto& ring = snapshot_.events;
  std::rotate(ring.begin(), ring.begin() + 1, ring.end());
  ring.back() = e;
  ++snapshot_.event_count;
}

void Telemetry::describe(const ControlCore& core, const ServoBus& bus, double t_s, double now_s,
                         double late_s, std::uint64_t tick, std::uint64_t overruns,
                         std::uint64_t commands_refused) {
  // Timing statistics: a ring of recent lateness values; percentiles every 100 ticks.
  late_history_[late_count_ % late_history_.size()] = late_s;
  ++late_count_;
  if (last_tick_s_ >= 0.0 && now_s > last_tick_s_) {
    // Average the interval, then invert: averaging 1/dt would let one late tick followed by an
    // early one read as a burst of speed.
    const double dt = now_s - last_tick_s_;
    mean_interval_s_ = mean_interval_s_ == 0.0 ? dt : mean_interval_s_ * 0.95 + dt * 0.05;
    measured_rate_hz_ = 1.0 / mean_interval_s_;
  }
  last_tick_s_ = now_s;
  LoopSnapshot& s = snapshot_;
  if (late_count_ % 100 == 1) {
    std::array<double, 512> sorted = late_history_;
    const std::size_t n = std::min(late_count_, sorted.size());
    std::sort(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(n));
    s.jitter_p50_s = sorted[n / 2];
    s.jitter_p99_s = sorted[std::min(n - 1, n * 99 / 100)];
    s.jitter_max_s = sorted[n - 1];
  }

  s.t_s = t_s;
  s.tick = tick;
  s.late_s = late_s;
  s.state = core.state();
  s.reason = core.reason_text();
  s.arm_block = core.arm_block_text();
  s.gait = core.selected();
  const std::size_t params = core.source_count() > 0 ? core.source().param_count() : 0;
  if (core.source_count() > 0) {
    const MotionSource& src = core.source();
    const std::string_view kind = src.kind();
    const std::size_t n = std::min(kind.size(), s.source_kind.size() - 1);
    std::copy_n(kind.begin(), n, s.source_kind.begin());
    s.source_kind[n] = '\0';
    s.gait_time_s = src.time_s();
    s.gait_phase_deg = src.phase_deg();
    src.param_values(s.param_value, s.param_target);
    s.sequence = src.sequence_status();
  }
  s.param_count = std::min(params, s.param_value.size());
  s.speed = core.speed();
  s.direction = core.direction();
  s.on_side = core.orientation() == Orientation::OnSide;
  s.blending = core.blending();
  const std::span<const double> desired = core.desired_deg();
  std::copy(desired.begin(), desired.end(), s.desired_deg.begin());
  const std::span<const double> goal = core.goal_deg();
  std::copy(goal.begin(), goal.end(), s.goal_deg.begin());
  const std::span<const ServoFeedback> fb = bus.feedback();
  std::copy_n(fb.begin(), std::min(fb.size(), s.feedback.size()), s.feedback.begin());
  const std::span<const std::uint8_t> clamps = core.limiter().clamps();
  std::copy(clamps.begin(), clamps.end(), s.clamp_bits.begin());
  const std::span<const std::uint8_t> torque = core.torque_expected();
  std::copy(torque.begin(), torque.end(), s.torque_expected.begin());
  const std::optional<std::size_t> rebooting = bus.rebooting();
  s.rebooting_module = rebooting ? static_cast<int>(*rebooting) : -1;
  s.fault_module = core.fault_module();
  s.details = core.details();
  s.lease_required = core.lease_required();
  s.lease_left_s = core.lease_left_s(now_s);
  s.feedback_ok =
      std::none_of(fb.begin(), fb.end(), [](const ServoFeedback& f) { return f.stale; });
  s.torque_on = core.torque_on();
  s.clamp_count = core.limiter().clamp_count();
  s.derate = core.supervisor().derate();
  s.thermal_warning = core.supervisor().thermal_warning();
  s.current_warning = core.supervisor().current_warning();
  s.recording_failed = core.recording_failed();
  s.commands_refused = commands_refused;
  s.measured_rate_hz = measured_rate_hz_;
  s.overruns = overruns;
  s.bus = bus.health();
  if (const WorldSample* world = bus.world()) {
    s.world = *world;  // same sizes after the first tick: no allocation
  } else {
    s.world.valid = false;
  }
  // Rates over about a second: what the bus is doing now, not since start.
  const std::uint64_t errors = s.bus.timeouts + s.bus.crc_errors + s.bus.faults;
  const double window = now_s - bus_window_start_s_;
  if (window >= 1.0) {
    s.bus_replies_per_s = static_cast<double>(s.bus.replies - bus_replies_at_window_) / window;
    s.bus_errors_per_s = static_cast<double>(errors - bus_errors_at_window_) / window;
    bus_window_start_s_ = now_s;
    bus_replies_at_window_ = s.bus.replies;
    bus_errors_at_window_ = errors;
  }
}

void Telemetry::fill_record(TickRecord& r, double late_s) const {
  const LoopSnapshot& s = snapshot_;
  r.t_s = s.t_s;
  r.tick = s.tick;
  r.state = s.state;
  r.gait = static_cast<std::uint16_t>(s.gait);
  r.gait_time_s = s.gait_time_s;
  r.phase_deg = s.gait_phase_deg;
  r.speed = s.speed;
  r.direction = static_cast<std::int8_t>(s.direction);
  r.on_side = s.on_side;
  r.late_s = late_s;
  r.overruns = s.overruns;
  const std::size_t params = std::min(s.param_count, r.params.size());
  r.param_count = params;
  std::copy_n(s.param_value.begin(), params, r.params.begin());
  for (std::size_t n = 0; n < r.modules(); ++n) {
    const ServoFeedback& f = s.feedback[n];
    r.desired_deg[n] = s.desired_deg[n];
    r.goal_deg[n] = s.goal_deg[n];
    r.present_deg[n] = f.position_deg;
    r.current_ma[n] = f.current_ma;
    r.voltage_v[n] = f.voltage_v;
    r.temperature_c[n] = f.temperature_c;
    r.error_bits[n] = f.hardware_error;
    r.stale[n] = f.stale ? 1 : 0;
    r.clamp_bits[n] = s.clamp_bits[n];
    r.contact[n] = s.world.valid && n < s.world.contact.size() ? s.world.contact[n] : 0;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.x_m = s.world.valid ? s.world.x_m : nan;
  r.y_m = s.world.valid ? s.world.y_m : nan;
  r.heading_deg = s.world.valid ? s.world.heading_deg : nan;
}

}  // namespace snake
