// The Protocol 1.0 bus's scan of its servos, their configuration and the reconnect, as per-servo
// jobs that advance one short transaction at a time.
#include <algorithm>
#include <string>

#include "protocol1_detail.hpp"
#include "snake/bus/protocol1_bus.hpp"

namespace snake {

using namespace protocol1_detail;

namespace {
/// Model Number (2), Firmware Version, ID, Baud Rate and Return Delay Time (1 each): a Protocol
/// 1.0 PING reply carries no data. Return Delay Time comes with the identity rather than alone:
/// a 1-byte reply of its own could, come late, pass for the Torque Enable read's (replies carry
/// no address, only their length tells them apart), and its factory 250 would read as "holding".
/// The scan's reads now all differ in length: identity 6, angle limits 4, torque 1, goal 2.
constexpr ControlItem kIdentity{0, 6};
constexpr std::size_t kReturnDelayAt = 5;
/// CW and CCW Angle Limit, read together.
constexpr ControlItem kAngleLimits{6, 4};
}  // namespace

ScanReport Protocol1Bus::open() {
  reset_reconnect();
  ScanReport report;
  report.servos_expected = ids_.size();
  std::string error;
  transport_ = opener_(error);
  if (!transport_) {
    link_up_ = false;
    health_.connected = false;
    report.error(error.empty() ? "cannot open the bus" : error);
    last_scan_ = report;
    return report;
  }
  transport_name_ = transport_->describe();
  link_up_ = true;
  health_.connected = true;
  for (std::size_t n = 0; n < ids_.size(); ++n) {
    const std::uint64_t checksum_before = parser_.stats().checksum_errors;
    ServoJob job = make_job(n, true, false);
    Advance done = run_job(job);
    if (done != Advance::Fault && !info_[n].found) {
      // Three quick PINGs unanswered is not yet missing: ask again, patiently.
      const double quick = options_.reply_margin_s;
      options_.reply_margin_s = std::max(quick, kPatientReplyMarginS);
      job = make_job(n, true, false);
      done = run_job(job);
      options_.reply_margin_s = quick;
    }
    if (done == Advance::Fault) {
      report.error("the bus failed while scanning: " + transport_name_);
      last_scan_ = report;
      return report;
    }
    report_servo(job, checksum_before, report);
  }
  finish_scan(report);
  // Every position once: a pose that cannot be held must refuse arming before anyone tries.
  if (read_all(last_now_s_).status == BusStatus::Fault) {
    report.error("the bus failed while scanning: " + transport_name_);
  }
  report_implausible(report);
  last_scan_ = report;
  return report;
}

void Protocol1Bus::report_servo(const ServoJob& job, std::uint64_t checksum_before,
                                ScanReport& report) const {
  const std::size_t n = job.module;
  const ServoInfo& info = info_[n];
  const std::string who = "servo id " + std::to_string(ids_[n]);
  if (!info.found) {
    if (job.result.status == BusStatus::Fault) return;
    if (parser_.stats().checksum_errors > checksum_before) {
      report.error(who + " (module " + std::to_string(n) +
                   ") gave a garbled reply: two servos with this id, or noise on the bus");
    } else {
      report.error(who + " (module " + std::to_string(n) +
                   ") did not answer: check its cable, id and baud rate");
    }
    return;
  }
  ++report.servos_found;
  if (info.model_number != model_.model_number) {
    const ServoModelInfo* actual = servo_model_numbered(info.model_number);
    report.error(who + " is model " + std::to_string(info.model_number) +
                 (actual != nullptr ? " (" + std::string(actual->name) + ")" : std::string()) +
                 ", but the robot profile says " + std::string(model_.name) + " (model " +
                 std::to_string(model_.model_number) + ")");
  }
  if (info.wheel_mode) {
    report.error(who +
                 " is in wheel mode (CW and CCW Angle Limit both 0): the console drives "
                 "joints; set its Angle Limits (0 and " +
                 std::to_string(model_.ranges.position_max_ticks) + ") with torque off");
  }
}

void Protocol1Bus::finish_scan(ScanReport& report) {
  std::vector<std::uint8_t> slow_return;
  bulk_supported_ = false;
  bulk_backoff_ = 0;
  report.servos.assign(ids_.size(), ScanReport::ServoAtStart{});
  for (std::size_t n = 0; n < ids_.size(); ++n) {
    const ServoInfo& info = info_[n];
    if (!info.found) continue;
    ScanReport::ServoAtStart& found = report.servos[n];
    found.torque = info.torque;
    if (info.goal_ticks) found.goal_deg = joint_deg(n, *info.goal_ticks);
    const std::string who = "servo id " + std::to_string(ids_[n]);
    if (info.torque == 1) {
      if (info.return_delay != 0 && options_.fix_return_delay) {
        report.warning(who + " is holding with torque on: Return Delay Time stays " +
                       std::to_string(info.return_delay * 2) +
                       " us (it needs torque off); disarm first (A), then restart to set it");
      }
      continue;
    }
    if (info.return_delay != 0) slow_return.push_back(ids_[n]);
  }
  if (!slow_return.empty()) {
    const std::string us = std::to_string(info_[module_of(slow_return[0])].return_delay * 2);
    if (options_.fix_return_delay) {
      report.info("Return Delay Time is " + us + " us on ids " + id_list(slow_return) +
                  "; setting it to 0");
    } else {
      report.warning("Return Delay Time is " + us + " us on ids " + id_list(slow_return) +
                     ": every cycle waits for it (one READ per servo); "
                     "run with --fix-return-delay to set it to 0 (torque off)");
    }
  }
  // BULK_READ is an MX instruction; AX servos answer it with an instruction error.
  const bool mx = model_.units.ticks_per_rev == 4096.0;
  const std::size_t bulk_bytes = dxl1::kOverheadBytes + 1 + 3 * ids_.size();
  bulk_supported_ = mx && report.servos_found > 0 && bulk_bytes <= dxl1::kMaxPacketBytes;
  report.info(std::string(bulk_supported_ ? "one BULK_READ" : "one READ per servo") +
              " of Present Position..Present Temperature (36..43) per cycle (Protocol 1.0)");
  report.info("found " + std::to_string(report.servos_found) + " of " +
              std::to_string(report.servos_expected) + " servos on " + transport_name_);
}

void Protocol1Bus::report_implausible(ScanReport& report) const {
  for (std::size_t n = 0; n < ids_.size(); ++n) {
    if (!info_[n].found || !feedback_[n].implausible) continue;
    report.error("servo id " + std::to_string(ids_[n]) + " (module " + std::to_string(n) +
                 ") reports present position " + std::to_string(raw_ticks_[n]) +
                 " ticks, outside 0.." + std::to_string(model_.ranges.position_max_ticks) +
                 ": a corrupted reply or another model; its pose cannot be held");
  }
}

BusResult Protocol1Bus::configure() {
  if (!health_.connected) return {BusStatus::Fault, "the bus is not open"};
  BusResult result;
  for (std::size_t n = 0; n < ids_.size(); ++n) {
    const ServoInfo& info = info_[n];
    if (!info.found) {
      if (result.ok()) result = {BusStatus::Partial, "id " + std::to_string(ids_[n]) + " missing"};
      continue;
    }
    // Return Delay Time is EEPROM: torque off first, never on a servo found holding.
    const bool eeprom = options_.fix_return_delay && info.return_delay != 0 && !holding(n);
    if (eeprom && info.torque != 0) {
      const BusResult off = write_once(n, model_.items.torque_enable, 0);
      if (off.status == BusStatus::Fault) return off;
      if (off.ok()) {
        info_[n].torque = 0;
        feedback_[n].torque_enabled = false;
      }
    }
    ServoJob job = make_job(n, false, true);
    const Advance a = run_job(job);
    if (a == Advance::Fault) return job.result;
    if (a != Advance::Done && result.ok()) result = job.result;
    if (info.wheel_mode && result.ok()) {
      result = {BusStatus::Partial, "servo id " + std::to_string(ids_[n]) +
                                        " is in wheel mode (CW and CCW Angle Limit 0): the "
                                        "console drives joints only"};
    }
  }
  return result;
}

Protocol1Bus::ServoJob Protocol1Bus::make_job(std::size_t module, bool scan, bool configure) {
  ServoJob job;
  job.module = module;
  job.scan = scan;
  job.configure = configure;
  if (scan) {
    info_[module] = ServoInfo{};
    job.step = Step::Ping;
  } else {
    job.step = next_step(job, Step::Ping);
  }
  return job;
}

bool Protocol1Bus::applies(const ServoJob& job, Step step) const {
  const ServoInfo& info = info_[job.module];
  switch (step) {
    case Step::Ping:
    case Step::ReadIdentity:
    case Step::ReadAngleLimits:
    case Step::ReadTorque:
      return job.scan;
    case Step::ReadGoal:
      return job.scan && info.torque == 1;
    case Step::WriteReturnDelay:
      return job.configure && options_.fix_return_delay && info.return_delay != 0 &&
             !holding(job.module);
    case Step::WriteMovingSpeed:
      return job.configure && model_.items.profile_velocity.present();
    case Step::Done:
      return true;
  }
  return false;
}

Protocol1Bus::Step Protocol1Bus::next_step(const ServoJob& job, Step after) const {
  for (int s = static_cast<int>(after) + 1; s < static_cast<int>(Step::Done); ++s) {
    if (applies(job, static_cast<Step>(s))) return static_cast<Step>(s);
  }
  return Step::Done;
}

Protocol1Bus::Advance Protocol1Bus::advance(ServoJob& job) {
  if (job.step == Step::Done) return Advance::Done;
  const std::size_t m = job.module;
  ServoInfo& info = info_[m];
  const ControlTable& t = model_.items;
  BusResult r;
  switch (job.step) {
    case Step::Ping: {
      tx_.clear();
      dxl1::encode_ping(ids_[m], tx_);
      bool answered = false;
      // The servo's Return Delay Time is not known yet: allow the factory one.
      if (!transact(1, reply_timeout_s(kStatusOverhead, 1) + kFactoryReturnDelayS,
                    [&](const dxl1::PacketView& p) {
                      if (p.id != ids_[m] || !p.params.empty()) return false;
                      answered = true;
                      return true;
                    })) {
        r = fault("the bus failed: " + transport_name_);
      } else if (!answered) {
        r = {BusStatus::Partial, "no reply from id " + std::to_string(ids_[m])};
      } else {
        info.found = true;
      }
      break;
    }
    case Step::ReadIdentity:
      r = read_once(m, kIdentity, data_, kFactoryReturnDelayS);
      if (r.ok()) {
        info.model_number = dxl1::decode_u16(data_, 0);
        info.firmware = data_[2];
        info.return_delay = data_[kReturnDelayAt];
      }
      break;
    case Step::ReadAngleLimits:
      r = read_once(m, kAngleLimits, data_);
      if (r.ok()) {
        info.wheel_mode = dxl1::decode_u16(data_, 0) == 0 && dxl1::decode_u16(data_, 2) == 0;
      }
      break;
    case Step::ReadTorque:
      r = read_once(m, t.torque_enable, data_);
      if (r.ok()) {
        info.torque = data_[0] != 0 ? 1 : 0;
        feedback_[m].torque_enabled = info.torque == 1;
      }
      break;
    case Step::ReadGoal:
      r = read_once(m, t.goal_position, data_);
      if (r.ok() && model_.plausible_position(dxl1::decode_u16(data_, 0))) {
        info.goal_ticks = dxl1::decode_u16(data_, 0);
      }
      break;
    case Step::WriteReturnDelay:
      r = write_once(m, t.return_delay_time, 0);
      if (r.ok()) info.return_delay = 0;
      break;
    case Step::WriteMovingSpeed: {
      // The servo itself caps the joint speed: a second line of defence behind the limiter.
      const double rpm = robot_.max_joint_speed_deg_s / 6.0;
      const double units = std::clamp(std::ceil(rpm / model_.units.velocity_rpm_per_unit), 1.0,
                                      static_cast<double>(model_.ranges.profile_max));
      r = write_once(m, t.profile_velocity, static_cast<std::uint32_t>(units));
      break;
    }
    case Step::Done:
      return Advance::Done;
  }
  if (r.status == BusStatus::Fault) {
    job.result = r;
    job.step = Step::Done;
    return Advance::Fault;
  }
  const bool lost = !r.ok() && r.message.rfind("no reply", 0) == 0;
  if (lost && ++job.attempts < kScanAttempts) return Advance::Working;
  // Torque Enable unknown: configure() switches that servo off before any EEPROM write.
  const bool optional = job.step == Step::ReadTorque || job.step == Step::ReadGoal;
  if (!r.ok() && !optional) {
    job.result = r;
    // A servo that answered PING but not its identity is not taken for found: its model is
    // unknown.
    if (job.step == Step::ReadIdentity || job.step == Step::ReadAngleLimits) {
      info.found = job.step == Step::ReadAngleLimits;
    }
    job.step = Step::Done;
    return Advance::Failed;
  }
  job.attempts = 0;
  job.step = next_step(job, job.step);
  return job.step == Step::Done ? Advance::Done : Advance::Working;
}

Protocol1Bus::Advance Protocol1Bus::run_job(ServoJob& job) {
  Advance a = Advance::Working;
  while (a == Advance::Working) a = advance(job);
  return a;
}

void Protocol1Bus::reset_reconnect() {
  reconnect_phase_ = ReconnectPhase::Idle;
  reconnect_report_ = ScanReport{};
}

bool Protocol1Bus::try_reconnect(double now_s) {
  last_now_s_ = now_s;
  if (health_.connected) return true;
  if (!usable()) {
    // Closed: one open attempt per interval.
    reset_reconnect();
    if (now_s - last_reconnect_attempt_s_ < options_.reconnect_interval_s) return false;
    last_reconnect_attempt_s_ = now_s;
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
      if (sync_write_all(model_.items.torque_enable, 0).ok()) {
        for (ServoFeedback& f : feedback_) {
          f.torque_enabled = false;
          f.led_on = false;
        }
        reconnect_phase_ = ReconnectPhase::Servos;
        reconnect_checksum_before_ = parser_.stats().checksum_errors;
        reconnect_job_ = make_job(0, true, true);
      }
      break;
    case ReconnectPhase::Servos: {
      const Advance a = advance(reconnect_job_);
      if (a == Advance::Working || a == Advance::Fault) break;
      report_servo(reconnect_job_, reconnect_checksum_before_, reconnect_report_);
      const std::size_t next = reconnect_job_.module + 1;
      if (next < ids_.size()) {
        reconnect_checksum_before_ = parser_.stats().checksum_errors;
        reconnect_job_ = make_job(next, true, true);
      } else {
        finish_scan(reconnect_report_);
        reconnect_phase_ = ReconnectPhase::FirstRead;
      }
      break;
    }
    case ReconnectPhase::FirstRead: {
      // The bus counts as connected for the read (read_all() does not look), not before.
      if (read_all(now_s).status == BusStatus::Fault) break;
      if (reconnect_report_.servos_found == 0) {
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
