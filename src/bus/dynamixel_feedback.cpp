// The Dynamixel bus's per-cycle feedback read: its layout (compact Indirect Data, or Present
// Current..Present Temperature), FAST_SYNC_READ with its SYNC_READ fallback, and cycle()'s goals
// and read request in one write to the port.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "dynamixel_detail.hpp"
#include "snake/bus/dynamixel_bus.hpp"
#include "snake/bus/xseries_units.hpp"
#include "snake/model/servo_model.hpp"

namespace snake {
namespace {

namespace xs = dxl2::xseries;
using namespace dynamixel_detail;

/// After a FAST reply goes missing, SYNC_READ for this many cycles before trying FAST again, so a
/// bus with a silent servo does not pay for a failed FAST read every cycle.
constexpr int kFastBackoffCycles = 100;
constexpr double kMovingDegS = 1.5;

/// An error listed in Shutdown has made the firmware clear Torque Enable (the console never
/// changes Shutdown from the model's factory value).
bool cuts_torque(const ServoModelInfo* model, std::uint8_t hardware_error) {
  const std::uint8_t shutdown = model != nullptr ? model->factory.shutdown : 0x34;
  return (hardware_error & shutdown) != 0;
}

}  // namespace

bool DynamixelBus::compact_wanted(std::string* why) const {
  if (!options_.compact_feedback) {
    if (why != nullptr) *why = "compact feedback is switched off";
    return false;
  }
  bool any = false;
  for (std::size_t n = 0; n < ids_.size(); ++n) {
    if (!info_[n].found) continue;
    any = true;
    const ServoModelInfo* model = servo_model_numbered(info_[n].model_number);
    if (model == nullptr || !model->features.indirect_addressing) {
      if (why != nullptr) {
        *why =
            "id " + std::to_string(ids_[n]) + " (model " + std::to_string(info_[n].model_number) +
            ") " +
            (model == nullptr ? "is not in the servo-model table" : "has no indirect addressing");
      }
      return false;
    }
  }
  if (!any && why != nullptr) *why = "no servo answered";
  return any;
}

void DynamixelBus::update_layout() {
  std::string why;
  bool on = compact_wanted(&why);
  for (std::size_t n = 0; on && n < ids_.size(); ++n) {
    if (info_[n].found && !info_[n].mapped) {
      on = false;
      why = "id " + std::to_string(ids_[n]) + ": " +
            (info_[n].unmapped_why.empty() ? std::string("not mapped") : info_[n].unmapped_why);
    }
  }
  if (on != compact_) ++health_.layout_changes;
  compact_ = on;
  layout_why_ = on ? std::string() : why;
  full_due_ = true;
}

std::string DynamixelBus::feedback_plan() const {
  const char* read = using_fast_sync_read() ? "FAST_SYNC_READ" : "SYNC_READ";
  std::string plan;
  if (compact_) {
    char period[32];
    std::snprintf(period, sizeof period, "%g", options_.slow_feedback_period_s);
    plan = std::string("each cycle: ") + read +
           " of 8 bytes per servo (Present Position, Present Current, Present Input Voltage, "
           "mapped into Indirect Data 1..8); every " +
           period +
           " s and after an Alert 14 (+ Present Temperature, Hardware Error Status, Present "
           "Velocity)";
  } else {
    plan = std::string("each cycle: ") + read +
           " of Present Current..Present Temperature (126..146, 21 bytes per servo)";
    if (!layout_why_.empty()) plan += "; compact feedback off: " + layout_why_;
  }
  const int baud = transport_ ? transport_->baud() : robot_.baud;
  char wire[160];
  std::snprintf(wire, sizeof wire, "; %.2f ms of wire per cycle at %d baud (at most %.0f/s)%s",
                wire_time_per_cycle_s() * 1e3, baud, 1.0 / wire_time_per_cycle_s(),
                options_.one_write_per_cycle ? ", goals and read request in one write" : "");
  return plan + wire;
}

DynamixelBus::ReadPlan DynamixelBus::plan_read(double now_s) const {
  ReadPlan plan;
  if (!compact_) {
    plan.address = kBlockAddress;
    plan.length = kBlockLength;
    return plan;
  }
  plan.compact = true;
  plan.address = kCompactAddress;
  plan.full = full_due_ || now_s - last_full_s_ >= options_.slow_feedback_period_s;
  plan.length = plan.full ? kCompactFullLength : kCompactFastLength;
  return plan;
}

void DynamixelBus::apply_block(std::size_t module, std::uint8_t error,
                               std::span<const std::uint8_t> data, const ReadPlan& plan,
                               double now_s) {
  ServoFeedback& f = feedback_[module];
  const ModuleSpec& spec = robot_.modules[module];
  answered_[module] = 1;
  const std::size_t position_at = plan.compact ? kCompactPosition.offset : kPositionOffset;
  const std::size_t current_at = plan.compact ? kCompactCurrent.offset : kCurrentOffset;
  const std::size_t voltage_at = plan.compact ? kCompactVoltage.offset : kVoltageOffset;
  const std::uint16_t voltage = dxl2::decode_u16(data, voltage_at);
  if (plan.compact && voltage == 0) {
    // A servo that answers is powered: zeros are Indirect Data as plain storage, the mapping
    // gone (the servo rebooted). Not a reading; a servo being rebooted on purpose is set up
    // again when it is back, any other turns compact feedback off after this read.
    f.stale = true;
    if (reboot_phase_ == RebootPhase::None || reboot_job_.module != module) {
      f.implausible = true;
      info_[module].mapped = false;
      info_[module].unmapped_why = "its Indirect Data read as zeros (the servo rebooted?)";
      mapping_lost_ = true;
    }
    return;
  }
  const std::int32_t ticks = dxl2::decode_i32(data, position_at);
  raw_ticks_[module] = ticks;
  if (!plausible_ticks(ticks)) {
    // Not a reading: nothing of it is kept, and the last good values stay marked stale.
    f.implausible = true;
    f.stale = true;
    return;
  }
  f.implausible = false;
  // The same address is a current on most models and a load on others: the table says which.
  const std::int16_t load_or_current = dxl2::decode_i16(data, current_at);
  const ServoModelInfo* model = servo_model_numbered(info_[module].model_number);
  if (model != nullptr && !model->has_current_sensor) {
    f.current_sensed = false;
    f.current_ma = 0.0;
    f.load_percent = model->load_percent(load_or_current).value_or(0.0);
  } else {
    f.current_sensed = true;
    f.current_ma = xunits::current_ma(load_or_current);
  }
  f.position_deg = robot_.servo_to_joint_deg(module, xunits::ticks_to_deg(ticks));
  f.voltage_v = xunits::voltage_v(voltage);
  if (plan.full) {
    const std::size_t velocity_at = plan.compact ? kCompactVelocity.offset : kVelocityOffset;
    const std::size_t temperature_at =
        plan.compact ? kCompactTemperature.offset : kTemperatureOffset;
    f.velocity_deg_s = xunits::velocity_deg_s(dxl2::decode_i32(data, velocity_at)) *
                       static_cast<double>(spec.direction);
    f.temperature_c = data[temperature_at];
    f.moving = std::abs(f.velocity_deg_s) > kMovingDegS;
  }
  f.alert = dxl2::has_alert(error);
  if (f.alert) {
    ++f.alerts;
    // A fast cycle leaves it to read_hardware_errors() (an Alert not yet explained), and a new
    // Alert brings the slow items (temperature) in the next cycle rather than up to
    // slow_feedback_period_s later.
    if (plan.compact && plan.full) {
      f.hardware_error = data[kCompactHardwareError.offset];
      if (cuts_torque(model, f.hardware_error)) f.torque_enabled = false;
    } else if (plan.compact && f.hardware_error == 0) {
      full_due_ = true;
    }
  } else {
    f.hardware_error = 0;  // cleared by a reboot
  }
  f.stale = false;
  f.ever_read = true;
  f.last_ok_s = now_s;
}

void DynamixelBus::mark_missing(std::size_t module) {
  feedback_[module].stale = true;
  ++feedback_[module].timeouts;
}

BusResult DynamixelBus::read_block_fast(const ReadPlan& plan, double now_s, bool keep_tx) {
  if (!keep_tx) tx_.clear();
  if (!dxl2::encode_fast_sync_read(plan.address, plan.length, ids_, tx_)) {
    return {BusStatus::Fault, "cannot encode FAST_SYNC_READ"};
  }
  bool got_packet = false;
  const std::size_t reply_bytes = 8 + ids_.size() * (plan.length + 4u);
  if (!transact(1, reply_timeout_s(reply_bytes, 1), [&](const dxl2::PacketView& p) {
        if (!p.is_fast_status() || !dxl2::split_fast_status(p, plan.length, blocks_)) {
          return false;
        }
        got_packet = true;
        for (std::size_t b = 0; b < blocks_.size(); ++b) {
          const dxl2::FastStatusBlock& block = blocks_[b];
          if (!block.crc_ok) {
            // Its id is untrusted: blame the servo in that place of the request, if they line up.
            if (blocks_.size() == ids_.size()) ++feedback_[b].crc_errors;
            continue;
          }
          const std::size_t m = module_of(block.id);
          if (m < ids_.size() && block.data.size() == plan.length && !answered_[m]) {
            apply_block(m, block.error, block.data, plan, now_s);
          }
        }
        return true;
      })) {
    return fault("the bus failed: " + transport_name_);
  }
  // No message: this runs every tick, and a message longer than the string's small buffer would
  // allocate.
  if (!got_packet) return {BusStatus::Partial, {}};
  return BusResult::success();
}

BusResult DynamixelBus::read_block_sync(const ReadPlan& plan, double now_s, bool keep_tx) {
  if (!keep_tx) tx_.clear();
  if (!dxl2::encode_sync_read(plan.address, plan.length, ids_, tx_)) {
    return {BusStatus::Fault, "cannot encode SYNC_READ"};
  }
  const std::size_t reply_bytes = ids_.size() * (kStatusOverhead + plan.length);
  if (!transact(ids_.size(), reply_timeout_s(reply_bytes, ids_.size()),
                [&](const dxl2::PacketView& p) {
                  if (p.is_fast_status() || p.params().size() != plan.length) return false;
                  const std::size_t m = module_of(p.id);
                  // A second reply from one id is not a reading of another servo.
                  if (m >= ids_.size() || answered_[m]) return false;
                  apply_block(m, p.error(), p.params(), plan, now_s);
                  return true;
                })) {
    return fault("the bus failed: " + transport_name_);
  }
  return BusResult::success();
}

BusResult DynamixelBus::read_block_once(double now_s) {
  std::fill(answered_.begin(), answered_.end(), 0);
  const ReadPlan plan = plan_read(now_s);
  const BusResult r = using_fast_sync_read() ? read_block_fast(plan, now_s, false)
                                             : read_block_sync(plan, now_s, false);
  if (r.status == BusStatus::Fault) return r;
  for (std::size_t n = 0; n < ids_.size(); ++n) {
    if (!answered_[n]) mark_missing(n);
  }
  return r;
}

void DynamixelBus::read_hardware_errors(bool only_new) {
  for (std::size_t n = 0; n < ids_.size(); ++n) {
    if (!answered_[n] || !feedback_[n].alert) continue;
    // Compact feedback brings Hardware Error Status with its slow items; only an Alert not yet
    // explained is read at once, so the operator sees the cause in the cycle it appeared.
    if (only_new && feedback_[n].hardware_error != 0) continue;
    if (read_one(n, xs::kHardwareErrorStatus, data_).ok() && !data_.empty()) {
      feedback_[n].hardware_error = data_[0];
      if (cuts_torque(servo_model_numbered(info_[n].model_number), data_[0])) {
        feedback_[n].torque_enabled = false;
      }
    }
  }
}

BusResult DynamixelBus::read_feedback(double now_s) {
  return read_feedback_after(now_s, false);
}

BusResult DynamixelBus::read_feedback_after(double now_s, bool keep_tx) {
  last_now_s_ = now_s;
  if (!health_.connected) return {BusStatus::Fault, "the bus is not connected"};
  const ReadPlan plan = plan_read(now_s);
  std::fill(answered_.begin(), answered_.end(), 0);
  BusResult r;
  bool done = false;
  bool fast_lost = false;
  if (using_fast_sync_read()) {
    r = read_block_fast(plan, now_s, keep_tx);
    keep_tx = false;  // the goals went out with it
    if (r.status == BusStatus::Fault) return r;
    done = r.ok();
    fast_lost = !done;
    if (fast_lost) fast_backoff_ = kFastBackoffCycles;
  }
  if (!done) {
    if (fast_backoff_ > 0) --fast_backoff_;
    std::fill(answered_.begin(), answered_.end(), 0);
    r = read_block_sync(plan, now_s, keep_tx);
    if (r.status == BusStatus::Fault) return r;
    // Every servo answered the SYNC_READ: the FAST reply was lost to noise or a late reply, not
    // to a silent servo, so FAST is tried again next cycle instead of 100 slower cycles.
    const bool everyone = std::find(answered_.begin(), answered_.end(), 0) == answered_.end();
    if (fast_lost && everyone) fast_backoff_ = 0;
  }
  std::vector<std::uint8_t>& missing = missing_;
  missing.clear();
  bool any = false;
  for (std::size_t n = 0; n < ids_.size(); ++n) {
    if (!answered_[n]) {
      mark_missing(n);
      missing.push_back(ids_[n]);
    } else {
      any = true;
    }
  }
  if (!plan.full || !plan.compact) read_hardware_errors(plan.compact);
  if (plan.compact && plan.full && any) {
    last_full_s_ = now_s;
    full_due_ = false;
  }
  if (mapping_lost_) {
    // Rare (a servo rebooted behind the console's back): the message may allocate.
    mapping_lost_ = false;
    update_layout();
  }
  // Which servos are missing is in their feedback (stale); a message would allocate every tick.
  if (!missing.empty()) return {BusStatus::Partial, {}};
  return BusResult::success();
}

BusResult DynamixelBus::encode_goals(std::span<const double> goal_deg) {
  const std::size_t n = std::min(goal_deg.size(), ids_.size());
  // Defence in depth: the loop never produces one, but a non-finite goal must never become a
  // tick value (the conversion would be undefined).
  for (std::size_t m = 0; m < n; ++m) {
    if (!std::isfinite(goal_deg[m])) {
      return {BusStatus::Fault,
              "goal of module " + std::to_string(m) + " is not a finite number: no goals sent"};
    }
  }
  data_.clear();
  for (std::size_t m = 0; m < n; ++m) {
    const std::uint32_t ticks = xunits::goal_ticks(robot_.joint_to_servo_deg(m, goal_deg[m]));
    for (int i = 0; i < 4; ++i) data_.push_back(static_cast<std::uint8_t>(ticks >> (8 * i)));
  }
  tx_.clear();
  if (!dxl2::encode_sync_write(xs::kGoalPosition.address, 4,
                               std::span<const std::uint8_t>(ids_.data(), n), data_, tx_)) {
    return {BusStatus::Fault, "cannot encode the goals"};
  }
  return BusResult::success();
}

CycleResult DynamixelBus::cycle(std::span<const double> goal_deg, double now_s) {
  if (goal_deg.empty() || !options_.one_write_per_cycle || !health_.connected) {
    return ServoBus::cycle(goal_deg, now_s);
  }
  CycleResult r;
  const BusResult encoded = encode_goals(goal_deg);
  if (!encoded.ok()) {
    r.write = encoded;  // nothing of them sent; the feedback is still read
    r.read = read_feedback_after(now_s, false);
    return r;
  }
  r.read = read_feedback_after(now_s, true);
  if (r.read.status == BusStatus::Fault && !health_.connected) {
    // The link went down in this exchange: whether the goals got out is unknown, and what the
    // operator must hear is that the bus failed, as the loop says for a failed read.
    r.write = BusResult{BusStatus::Fault,
                        "bus fault: " + transport_name_ + " failed (unplugged or failing)"};
  } else {
    r.write = BusResult::success();
  }
  return r;
}

}  // namespace snake
