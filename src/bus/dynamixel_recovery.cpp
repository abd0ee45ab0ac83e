// The Dynamixel bus's slow recoveries as state machines of one short transaction per call: the
// reboot of one servo and the reconnect of a bus whose adapter came back.
#include <string>

#include "dynamixel_detail.hpp"
#include "snake/bus/dynamixel_bus.hpp"

namespace snake {

namespace xs = dxl2::xseries;
using namespace dynamixel_detail;

bool DynamixelBus::start_reboot(std::size_t module, double now_s, std::string& why) {
  if (reboot_phase_ != RebootPhase::None) {
    why = "servo id " + std::to_string(ids_[reboot_job_.module]) + " is still rebooting";
    return false;
  }
  if (module >= ids_.size()) {
    why = "there is no module " + std::to_string(module);
    return false;
  }
  if (!health_.connected) {
    why = "the bus is not open";
    return false;
  }
  tx_.clear();
  dxl2::encode_reboot(ids_[module], tx_);
  bool acknowledged = false;
  if (!transact(1, reply_timeout_s(kStatusOverhead, 1), [&](const dxl2::PacketView& p) {
        if (p.id != ids_[module] || !p.params().empty()) return false;
        acknowledged = true;
        return true;
      })) {
    why = fault("the bus failed: " + transport_name_).message;
    return false;
  }
  // A servo that heard the REBOOT comes back with torque off; one that did not is claimed off
  // too, the safe side (arming turns every servo on).
  feedback_[module].torque_enabled = false;
  feedback_[module].led_on = false;  // the RAM area, LED included, is back at its defaults
  if (!acknowledged) {
    why = "servo id " + std::to_string(ids_[module]) + " did not answer the REBOOT";
    return false;
  }
  reboot_job_ = make_job(module, false, true, true);
  reboot_deadline_s_ = now_s + options_.reboot_timeout_s;
  reboot_phase_ = RebootPhase::WaitBack;
  return true;
}

std::optional<BusResult> DynamixelBus::step_reboot(double now_s) {
  if (reboot_phase_ == RebootPhase::None) return std::nullopt;
  const std::size_t m = reboot_job_.module;
  // Built only for a message: a step that goes on allocates nothing.
  auto who = [&] { return "servo id " + std::to_string(ids_[m]); };
  auto finish = [&](BusResult r) -> std::optional<BusResult> {
    reboot_phase_ = RebootPhase::None;
    return r;
  };
  if (!usable() || !health_.connected) {
    return finish({BusStatus::Fault, "the bus failed while " + who() + " was rebooting"});
  }
  if (reboot_phase_ == RebootPhase::WaitBack) {
    if (now_s > reboot_deadline_s_) {
      return finish({BusStatus::Partial, who() + " did not answer within " +
                                             seconds_text(options_.reboot_timeout_s) +
                                             " s after REBOOT"});
    }
    // One short PING per call: the servo restarts and hears nothing for a while.
    tx_.clear();
    dxl2::encode_ping(ids_[m], tx_);
    bool back = false;
    if (!transact(1, reply_timeout_s(kPingReplyBytes, 1), [&](const dxl2::PacketView& p) {
          if (p.id != ids_[m] || p.params().size() != 3) return false;
          back = true;
          return true;
        })) {
      return finish(fault("the bus failed: " + transport_name_));
    }
    if (back) reboot_phase_ = RebootPhase::Setup;
    return std::nullopt;
  }
  // After REBOOT the RAM area is at its defaults: settings again, then goal = present so that
  // torque, when the operator arms, holds the pose.
  switch (advance(reboot_job_)) {
    case Advance::Working:
      return std::nullopt;
    case Advance::Done:
      feedback_[m].torque_enabled = false;
      update_layout();  // its Indirect Address were set up again with the rest
      return finish(BusResult::success());
    case Advance::Failed:
    case Advance::Fault:
      break;
  }
  BusResult r = reboot_job_.result;
  r.message = who() + " after REBOOT: " + r.message;
  return finish(r);
}

std::optional<std::size_t> DynamixelBus::rebooting() const {
  if (reboot_phase_ == RebootPhase::None) return std::nullopt;
  return reboot_job_.module;
}

BusResult DynamixelBus::reboot(std::size_t module) {
  // The blocking form for tools and tests: the same steps, timed on the bus clock.
  std::string why;
  if (!start_reboot(module, clock_(), why)) {
    return {health_.connected ? BusStatus::Partial : BusStatus::Fault, why};
  }
  for (;;) {
    if (std::optional<BusResult> r = step_reboot(clock_())) return *r;
  }
}

void DynamixelBus::reset_reconnect() {
  reconnect_phase_ = ReconnectPhase::Idle;
  reconnect_report_ = ScanReport{};
}

bool DynamixelBus::try_reconnect(double now_s) {
  last_now_s_ = now_s;
  if (health_.connected) return true;
  if (!usable()) {
    // Closed: one open attempt per interval.
    reset_reconnect();
    if (now_s - last_reconnect_attempt_s_ < options_.reconnect_interval_s) return false;
    last_reconnect_attempt_s_ = now_s;
    reboot_phase_ = RebootPhase::None;
    transport_.reset();
    std::string error;
    transport_ = opener_(error);
    if (!transport_) return false;
    transport_name_ = transport_->describe();
    link_up_ = true;
    parser_.reset();
    reconnect_report_.servos_expected = ids_.size();
    reconnect_phase_ = ReconnectPhase::TorqueOff;
    return false;
  }
  switch (reconnect_phase_) {
    case ReconnectPhase::Idle:
    case ReconnectPhase::TorqueOff:
      // Whatever the servos did while the adapter was away, they start from torque off.
      if (sync_write_all(xs::kTorqueEnable, 0).ok()) {
        // The adapter may have been away because the servos lost power: LEDs are off then.
        for (ServoFeedback& f : feedback_) {
          f.torque_enabled = false;
          f.led_on = false;
        }
        reconnect_phase_ = ReconnectPhase::WatchdogOff;
      }
      break;
    case ReconnectPhase::WatchdogOff:
      // A quiet bus may have tripped the Bus Watchdog: it keeps goals read-only until cleared.
      if (sync_write_all(xs::kBusWatchdog, 0).ok()) {
        reconnect_phase_ = ReconnectPhase::Servos;
        reconnect_crc_before_ = parser_.stats().crc_errors;
        reconnect_job_ = make_job(0, true, true, false);
      }
      break;
    case ReconnectPhase::Servos: {
      const Advance a = advance(reconnect_job_);
      if (a == Advance::Working || a == Advance::Fault) break;
      report_servo(reconnect_job_, reconnect_crc_before_, reconnect_report_);
      const std::size_t next = reconnect_job_.module + 1;
      if (next < ids_.size()) {
        reconnect_crc_before_ = parser_.stats().crc_errors;
        reconnect_job_ = make_job(next, true, true, false);
      } else {
        finish_scan(reconnect_report_);
        update_layout();
        reconnect_phase_ = ReconnectPhase::FirstRead;
      }
      break;
    }
    case ReconnectPhase::FirstRead: {
      if (read_block_once(now_s).status == BusStatus::Fault) break;
      if (reconnect_report_.servos_found == 0) {
        // An adapter with no servos behind it: not back yet.
        transport_.reset();
        link_up_ = false;
        reset_reconnect();
        return false;
      }
      report_implausible(reconnect_report_);
      last_scan_ = reconnect_report_;
      reset_reconnect();
      health_.connected = true;
      ++health_.reconnects;
      return true;
    }
  }
  if (!usable()) {
    transport_.reset();
    reset_reconnect();
  }
  return false;
}

}  // namespace snake
