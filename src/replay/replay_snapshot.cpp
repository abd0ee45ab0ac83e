// The console's snapshot at one row of a recording: what the live loop would have published then,
// as far as the recording keeps it.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "snake/replay/recording.hpp"

namespace snake {
namespace {

template <std::size_t N>
void set_text(std::array<char, N>& out, std::string_view s) {
  out.fill('\0');
  std::memcpy(out.data(), s.data(), std::min(s.size(), N - 1));
}

/// Ticks per second over about the last second of rows before `row`.
double measured_rate(const Recording& rec, std::size_t row) {
  if (row == 0) return 0.0;
  const double t = rec.rows[row].t_s;
  const std::size_t back = rec.row_at(t - 1.0);
  const std::size_t from = back < row ? back : row - 1;
  const double dt = t - rec.rows[from].t_s;
  return dt > 0.0 ? static_cast<double>(row - from) / dt : 0.0;
}

}  // namespace

void replay_snapshot(const Recording& rec, std::size_t row, LoopSnapshot& out) {
  if (rec.rows.empty()) return;
  row = std::min(row, rec.rows.size() - 1);
  const TickRecord& r = rec.rows[row];
  const std::size_t n = rec.modules;

  out.t_s = r.t_s;
  out.tick = r.tick;
  out.state = r.state;
  out.gait = r.gait;
  const std::string_view kind =
      r.gait < rec.source_kinds.size() ? std::string_view(rec.source_kinds[r.gait]) : "gait";
  set_text(out.source_kind, kind);
  out.gait_time_s = r.gait_time_s;
  out.gait_phase_deg = std::isnan(r.phase_deg) ? 0.0 : r.phase_deg;
  out.speed = std::isnan(r.speed) ? 1.0 : r.speed;
  out.direction = r.direction;
  out.on_side = r.on_side;
  out.blending = false;
  out.sequence = SequenceStatus{};

  // The row's source's parameters, in the order the console lists them (source_params).
  static const std::vector<std::size_t> kNone;
  const std::vector<std::size_t>& params =
      r.gait < rec.source_params.size() ? rec.source_params[r.gait] : kNone;
  out.param_value.resize(std::max(out.param_value.size(), params.size()));
  out.param_target.resize(std::max(out.param_target.size(), params.size()));
  for (std::size_t i = 0; i < params.size(); ++i) {
    const double v = params[i] < r.params.size() ? r.params[params[i]] : std::nan("");
    out.param_value[i] = v;
    out.param_target[i] = v;
  }
  out.param_count = params.size();

  out.desired_deg.assign(r.desired_deg.begin(), r.desired_deg.end());
  out.goal_deg.assign(r.goal_deg.begin(), r.goal_deg.end());
  out.feedback.resize(n);
  out.clamp_bits.assign(r.clamp_bits.begin(), r.clamp_bits.end());
  const bool torque = r.state == MotionState::Armed || r.state == MotionState::Running ||
                      r.state == MotionState::Stopping;
  out.torque_expected.assign(n, torque ? 1 : 0);
  bool all_fresh = true;
  for (std::size_t m = 0; m < n; ++m) {
    ServoFeedback& f = out.feedback[m];
    f = ServoFeedback{};
    f.position_deg = r.present_deg[m];
    f.current_ma = r.current_ma[m];
    f.current_sensed = !std::isnan(r.current_ma[m]);
    f.voltage_v = r.voltage_v[m];
    f.temperature_c = r.temperature_c[m];
    f.hardware_error = r.error_bits[m];
    f.stale = r.stale[m] != 0 || std::isnan(r.present_deg[m]);
    f.ever_read = !std::isnan(r.present_deg[m]);
    f.torque_enabled = torque;
    all_fresh = all_fresh && !f.stale;
  }
  out.rebooting_module = -1;
  out.fault_module = -1;
  if (r.state == MotionState::Fault) {
    for (std::size_t m = 0; m < n; ++m) {
      if (r.error_bits[m] != 0) {
        out.fault_module = static_cast<int>(m);
        break;
      }
    }
  }

  // The world: where the body was and which modules touched the ground. The body's points are
  // not recorded: the views draw the measured shape instead.
  WorldSample& w = out.world;
  w.valid =
      rec.world && std::isfinite(r.x_m) && std::isfinite(r.y_m) && std::isfinite(r.heading_deg);
  w.t_s = r.t_s;
  w.x_m = r.x_m;
  w.y_m = r.y_m;
  w.heading_deg = r.heading_deg;
  w.body.clear();
  w.contact.assign(r.contact.begin(), r.contact.end());
  w.normal_share.assign(n, 0.0);
  w.joint_torque_nm.assign(n, 0.0);
  w.distance_m = row < rec.travelled_m.size() ? rec.travelled_m[row] : 0.0;
  w.speed_m_s = 0.0;
  if (w.valid && row > 0) {
    const std::size_t back = rec.row_at(r.t_s - 1.0);
    const double dt = r.t_s - rec.rows[back].t_s;
    if (dt > 0.0 && back < rec.travelled_m.size()) {
      w.speed_m_s = (rec.travelled_m[row] - rec.travelled_m[back]) / dt;
    }
  }
  w.energy_j = 0.0;

  // Lamps: what the recording lets us say.
  out.lease_required = false;
  out.lease_left_s = 0.0;
  out.feedback_ok = all_fresh;
  out.torque_on = torque;
  out.clamp_count = static_cast<std::size_t>(std::count_if(r.clamp_bits.begin(), r.clamp_bits.end(),
                                                           [](std::uint8_t b) { return b != 0; }));
  out.derate = 1.0;
  out.thermal_warning = false;
  out.current_warning = false;
  out.recording_failed = false;
  out.commands_refused = 0;
  out.reason.fill('\0');
  out.arm_block.fill('\0');

  out.measured_rate_hz = measured_rate(rec, row);
  out.jitter_p50_s = out.jitter_p99_s = out.jitter_max_s = 0.0;
  out.overruns = r.overruns;
  out.late_s = r.late_s;  // the strip charts plot it
  out.bus = BusHealth{};
  out.bus.connected = true;
  out.bus_replies_per_s = 0.0;
  out.bus_errors_per_s = 0.0;

  // The newest events up to this row; the latest fault or stop names the reason.
  const auto end =
      std::upper_bound(rec.events.begin(), rec.events.end(), row,
                       [](std::size_t at, const RecordedEvent& e) { return at < e.row; });
  const std::size_t count = static_cast<std::size_t>(end - rec.events.begin());
  out.event_count = count;
  const std::size_t shown = std::min(count, LoopSnapshot::kEvents);
  out.events = {};
  for (std::size_t i = 0; i < shown; ++i) {
    const RecordedEvent& e = rec.events[count - shown + i];
    ControlEvent& c = out.events[i];
    c.t_s = e.t_s;
    c.tick = e.tick;
    c.kind = e.kind;
    c.set_text(e.text);
  }
  if (r.state == MotionState::Fault || r.state == MotionState::EStop) {
    for (std::size_t i = count; i-- > 0;) {
      const RecordedEvent& e = rec.events[i];
      if (e.kind == EventKind::Fault || e.kind == EventKind::Warning) {
        set_text(out.reason, e.text);
        break;
      }
    }
  }
}

}  // namespace snake
