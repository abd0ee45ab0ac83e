// The Dynamixel bus's scan of its servos, their configuration, and the per-servo jobs (scan,
// configure, post-REBOOT setup) that advance one short transaction at a time.
#include <algorithm>
#include <string>

#include "dynamixel_detail.hpp"
#include "snake/bus/dynamixel_bus.hpp"
#include "snake/bus/xseries_units.hpp"
#include "snake/model/servo_model.hpp"

namespace snake {

namespace xs = dxl2::xseries;
using namespace dynamixel_detail;

void DynamixelBus::broadcast_ping(std::vector<int>& answers) {
  std::fill(answers.begin(), answers.end(), 0);
  tx_.clear();
  dxl2::encode_ping(dxl2::kBroadcastId, tx_);
  // Every servo on the bus answers, in id order, each after its Return Delay Time.
  const double window =
      253.0 * (wire_s(kPingReplyBytes) + kFactoryReturnDelayS) + options_.reply_margin_s;
  const bool sent = transact(253, window, [&](const dxl2::PacketView& p) {
    // Only PING replies: a late READ reply is not an answer to this.
    if (p.is_fast_status() || p.params().size() != 3) return false;
    ++answers[p.id];
    return true;
  });
  if (!sent) fault("the bus failed: " + transport_name_);
}

ScanReport DynamixelBus::open() {
  reset_reconnect();
  reboot_phase_ = RebootPhase::None;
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
    const std::uint64_t crc_before = parser_.stats().crc_errors;
    ServoJob job = make_job(n, true, false, false);
    Advance done = run_job(job);
    if (done != Advance::Fault && !info_[n].found) {
      // Not answering three quick PINGs is not yet missing (which blocks arming for the run):
      // ask again, patiently.
      const double quick = options_.reply_margin_s;
      options_.reply_margin_s = std::max(quick, kPatientReplyMarginS);
      job = make_job(n, true, false, false);
      done = run_job(job);
      options_.reply_margin_s = quick;
    }
    if (done == Advance::Fault) {
      report.error("the bus failed while scanning: " + transport_name_);
      last_scan_ = report;
      return report;
    }
    report_servo(job, crc_before, report);
  }

  // Unexpected and duplicated ids: a broadcast PING makes every servo on the bus answer. Late
  // replies of the scan are drained first; an id answering twice is asked again, so that one late
  // reply is never taken for a second servo.
  const double quiet = reply_timeout_s(kPingReplyBytes, 1) + kFactoryReturnDelayS;
  std::vector<int> answers(256, 0);
  std::vector<int> again(256, 0);
  bool twice = false;
  if (drain(quiet, 10 * quiet)) broadcast_ping(answers);
  for (std::size_t n = 0; n < ids_.size(); ++n) twice = twice || answers[ids_[n]] > 1;
  if (twice && drain(quiet, 10 * quiet)) broadcast_ping(again);
  if (!usable()) {
    report.error("the bus failed while scanning: " + transport_name_);
    last_scan_ = report;
    return report;
  }
  for (int id = 0; id <= dxl2::kMaxServoId; ++id) {
    const auto i = static_cast<std::size_t>(id);
    if (answers[i] == 0) continue;
    const bool listed = module_of(static_cast<std::uint8_t>(id)) < ids_.size();
    if (!listed) {
      report.warning("servo id " + std::to_string(id) +
                     " answered but is not in the robot profile: it will not be driven");
    } else if (answers[i] > 1 && again[i] > 1) {
      report.error("servo id " + std::to_string(id) + " answered " +
                   std::to_string(std::min(answers[i], again[i])) +
                   " times: two servos share this id");
    }
  }

  finish_scan(report);
  // Every position once: a pose that cannot be held must refuse arming before anyone tries.
  if (read_block_once(last_now_s_).status == BusStatus::Fault) {
    report.error("the bus failed while scanning: " + transport_name_);
  }
  report_implausible(report);
  last_scan_ = report;
  return report;
}

void DynamixelBus::finish_scan(ScanReport& report) {
  // Settings that decide whether the loop can run fast and safely.
  std::vector<std::uint8_t> slow_return, wrong_mode;
  fast_supported_ = report.servos_found > 0;
  fast_backoff_ = 0;
  report.servos.assign(ids_.size(), ScanReport::ServoAtStart{});
  for (std::size_t n = 0; n < ids_.size(); ++n) {
    const ServoInfo& info = info_[n];
    if (!info.found) continue;
    ScanReport::ServoAtStart& found = report.servos[n];
    found.torque = info.torque;
    if (info.goal_ticks) {
      found.goal_deg = robot_.servo_to_joint_deg(n, xunits::ticks_to_deg(*info.goal_ticks));
    }
    fast_supported_ = fast_supported_ && supports_fast_read(info.model_number, info.firmware);
    const bool mode_wrong = info.operating_mode != kPositionMode;
    const std::string who = "servo id " + std::to_string(ids_[n]);
    if (info.torque == 1) {
      // Holding a pose (a previous run ended with --end hold): EEPROM is writable only with
      // torque off, and cutting it would drop a robot wrapped around a pole. The operator
      // decides: disarm, then start again.
      if (mode_wrong) {
        report.error(who + " is holding with torque on and needs Operating Mode = position: " +
                     "disarm first (A), then restart");
      }
      if (info.return_delay != 0 && options_.fix_return_delay) {
        report.warning(who + " is holding with torque on: Return Delay Time stays " +
                       std::to_string(info.return_delay * 2) +
                       " us (it needs torque off); disarm first (A), then restart to set it");
      }
      continue;
    }
    if (info.return_delay != 0) slow_return.push_back(ids_[n]);
    if (mode_wrong && info.operating_mode != kUnknownMode) wrong_mode.push_back(ids_[n]);
  }
  if (!slow_return.empty()) {
    const std::string us = std::to_string(info_[module_of(slow_return[0])].return_delay * 2);
    if (options_.fix_return_delay) {
      report.info("Return Delay Time is " + us + " us on ids " + id_list(slow_return) +
                  "; setting it to 0");
    } else {
      report.warning("Return Delay Time is " + us + " us on ids " + id_list(slow_return) +
                     ": every cycle waits for it (SYNC_READ once per servo); "
                     "run with --fix-return-delay to set it to 0 (torque off)");
    }
  }
  if (!wrong_mode.empty()) {
    report.warning("ids " + id_list(wrong_mode) +
                   " are not in position mode (3): snake-console sets it (torque off)");
  }
  // The combined FAST reply grows 25 bytes per servo: past 40 servos it is longer than a packet
  // may be.
  const bool fast_fits = 8 + ids_.size() * (kBlockLength + 4) <= dxl2::kMaxPacketBytes;
  if (fast_supported_ && !fast_fits) {
    fast_supported_ = false;
    report.info("more than 40 servos: one FAST_SYNC_READ reply cannot hold them; using SYNC_READ");
  }
  if (report.servos_found > 0 && !fast_supported_ && fast_fits) {
    report.info("some servos lack FAST_SYNC_READ (X-series firmware 45+): using SYNC_READ");
  }
  report.info("found " + std::to_string(report.servos_found) + " of " +
              std::to_string(report.servos_expected) + " servos on " + transport_name_);
}

void DynamixelBus::report_implausible(ScanReport& report) const {
  for (std::size_t n = 0; n < ids_.size(); ++n) {
    if (!info_[n].found || !feedback_[n].implausible) continue;
    report.error("servo id " + std::to_string(ids_[n]) + " (module " + std::to_string(n) +
                 ") reports present position " + std::to_string(raw_ticks_[n]) +
                 " ticks, outside one turn (" + std::to_string(kMinPlausibleTicks) + ".." +
                 std::to_string(kMaxPlausibleTicks) +
                 "): a corrupted reply or a servo not in position mode; its pose cannot be held");
  }
}

void DynamixelBus::report_servo(const ServoJob& job, std::uint64_t crc_before,
                                ScanReport& report) const {
  const std::size_t n = job.module;
  const ServoInfo& info = info_[n];
  const std::string who = "servo id " + std::to_string(ids_[n]);
  if (!info.found) {
    if (job.result.status == BusStatus::Fault) return;
    if (parser_.stats().crc_errors > crc_before) {
      report.error(who + " (module " + std::to_string(n) +
                   ") gave a garbled reply: two servos with this id, or noise on the bus");
    } else {
      report.error(who + " (module " + std::to_string(n) +
                   ") did not answer: check its cable and id");
    }
    return;
  }
  ++report.servos_found;
  const auto expected_model = find_servo_model(robot_.servo_model);
  if (expected_model && info.model_number != expected_model->model_number) {
    report.error(who + " is model " + std::to_string(info.model_number) +
                 ", but the robot profile says " + std::string(expected_model->name) + " (model " +
                 std::to_string(expected_model->model_number) + ")");
  }
}

BusResult DynamixelBus::configure_servo(std::size_t module) {
  if (!info_[module].found) {
    return {BusStatus::Partial, "id " + std::to_string(ids_[module]) + " missing"};
  }
  ServoJob job = make_job(module, false, true, false);
  return run_job(job) == Advance::Done ? BusResult::success() : job.result;
}

bool DynamixelBus::needs_eeprom_write(std::size_t module) const {
  const ServoInfo& info = info_[module];
  return info.found && (info.operating_mode != kPositionMode ||
                        (options_.fix_return_delay && info.return_delay != 0));
}

BusResult DynamixelBus::configure() {
  if (!health_.connected) return {BusStatus::Fault, "the bus is not open"};
  BusResult result;
  for (std::size_t n = 0; n < ids_.size(); ++n) {
    // Torque off only where EEPROM must be written and the servo was not found holding: a servo
    // that holds a pose keeps it (the scan's finding tells the operator what to do), and the
    // RAM settings below are written with torque on.
    if (needs_eeprom_write(n) && !holding(n) && info_[n].torque != 0) {
      BusResult off;
      for (int attempt = 0; attempt < kScanAttempts; ++attempt) {
        off = write_one_once(n, xs::kTorqueEnable, 0);
        if (off.ok() || off.status == BusStatus::Fault) break;
      }
      if (off.status == BusStatus::Fault) return off;
      if (off.ok()) {
        info_[n].torque = 0;
        feedback_[n].torque_enabled = false;
      }
    }
    BusResult r = configure_servo(n);
    if (r.status == BusStatus::Fault) return r;
    if (!r.ok() && result.ok()) result = r;
  }
  update_layout();
  return result;
}

DynamixelBus::ServoJob DynamixelBus::make_job(std::size_t module, bool scan, bool configure,
                                              bool hold) {
  ServoJob job;
  job.module = module;
  job.scan = scan;
  job.configure = configure;
  job.hold = hold;
  if (scan) {
    info_[module] = ServoInfo{};
    info_[module].operating_mode = kUnknownMode;
    job.step = Step::Ping;
  } else {
    job.step = next_step(job, Step::Ping);
  }
  return job;
}

bool DynamixelBus::applies(const ServoJob& job, Step step) const {
  const ServoInfo& info = info_[job.module];
  switch (step) {
    case Step::Ping:
      return job.scan;
    // Configure reads the mode again (Return Delay Time with it: one READ, see kSettings).
    case Step::ReadSettings:
      return job.scan || job.configure;
    case Step::ReadTorque:
      return job.scan;
    // Goal Position and Present Position have replies of one length: no job reads both (a scan
    // job is never a hold job; see kJobReads).
    case Step::ReadGoal:
      return job.scan && !job.hold && info.torque == 1;
    // EEPROM: never on a servo with torque on (configure() cuts torque first where it may).
    case Step::WriteMode:
      return job.configure && info.operating_mode != kPositionMode && !holding(job.module);
    case Step::WriteReturnDelay:
      return job.configure && options_.fix_return_delay && info.return_delay != 0 &&
             !holding(job.module);
    case Step::WriteProfileVelocity:
    case Step::WriteProfileAcceleration:
      return job.configure;
    case Step::ReadIndirect:
      return job.configure && indirect_able(job.module);
    case Step::WriteIndirect:
    case Step::VerifyIndirect:
      return job.configure && indirect_able(job.module) && !info.mapped;
    case Step::ReadPosition:
    case Step::WriteGoal:
      return job.hold && !job.scan;
    case Step::Done:
      return true;
  }
  return false;
}

DynamixelBus::Step DynamixelBus::next_step(const ServoJob& job, Step after) const {
  for (int s = static_cast<int>(after) + 1; s < static_cast<int>(Step::Done); ++s) {
    if (applies(job, static_cast<Step>(s))) return static_cast<Step>(s);
  }
  return Step::Done;
}

BusResult DynamixelBus::ping_once(std::size_t module) {
  ServoInfo& info = info_[module];
  tx_.clear();
  dxl2::encode_ping(ids_[module], tx_);
  bool answered = false;
  // The servo's Return Delay Time is not known yet: allow the factory one.
  if (!transact(1, reply_timeout_s(kPingReplyBytes, 1) + kFactoryReturnDelayS,
                [&](const dxl2::PacketView& p) {
                  if (p.id != ids_[module] || p.params().size() != 3) return false;
                  answered = true;
                  info.model_number = dxl2::decode_u16(p.params(), 0);
                  info.firmware = p.params()[2];
                  return true;
                })) {
    return fault("bus failed");
  }
  if (!answered) return {BusStatus::Partial, "no reply from id " + std::to_string(ids_[module])};
  info.found = true;
  return BusResult::success();
}

DynamixelBus::Advance DynamixelBus::advance(ServoJob& job) {
  if (job.step == Step::Done) return Advance::Done;
  const std::size_t m = job.module;
  ServoInfo& info = info_[m];
  BusResult r;
  switch (job.step) {
    case Step::Ping:
      r = ping_once(m);
      break;
    case Step::ReadSettings:
      r = read_one_once(m, kSettings, data_);
      if (r.ok()) {
        info.return_delay = data_[kSettingsReturnDelay];
        info.operating_mode = data_[kSettingsOperatingMode];
      }
      break;
    case Step::ReadTorque:
      r = read_one_once(m, xs::kTorqueEnable, data_);
      if (r.ok()) {
        info.torque = data_[0] != 0 ? 1 : 0;
        feedback_[m].torque_enabled = info.torque == 1;
      }
      break;
    case Step::ReadGoal:
      r = read_one_once(m, xs::kGoalPosition, data_);
      if (r.ok() && plausible_ticks(dxl2::decode_i32(data_, 0))) {
        info.goal_ticks = dxl2::decode_i32(data_, 0);
      }
      break;
    case Step::WriteMode:
      r = write_one_once(m, xs::kOperatingMode, kPositionMode);
      if (r.ok()) info.operating_mode = kPositionMode;
      break;
    case Step::WriteReturnDelay:
      r = write_one_once(m, xs::kReturnDelayTime, 0);
      if (r.ok()) info.return_delay = 0;
      break;
    // The paper's trapezoidal profiles: the servo itself limits speed and acceleration between
    // goals, a second line of defence behind the console's limiter.
    case Step::WriteProfileVelocity:
      r = write_one_once(m, xs::kProfileVelocity,
                         xunits::profile_velocity_units(robot_.max_joint_speed_deg_s));
      break;
    case Step::WriteProfileAcceleration:
      r = write_one_once(m, xs::kProfileAcceleration,
                         xunits::profile_acceleration_units(robot_.max_joint_accel_deg_s2));
      break;
    // Compact feedback: Indirect Address 1..14 read first (a previous run may have left them
    // right: nothing written), else written in one WRITE and read back (two bytes longer, so
    // that a late reply of the first read is never taken for the read-back).
    case Step::ReadIndirect:
    case Step::VerifyIndirect: {
      const bool first = job.step == Step::ReadIndirect;
      if (first) info.unmapped_why.clear();
      r = read_one_once(m, first ? kIndirectMap : kIndirectVerify, data_);
      const auto want = compact_indirect_addresses();
      if (r.ok()) {
        info.mapped =
            data_.size() >= want.size() && std::equal(want.begin(), want.end(), data_.begin());
        if (!info.mapped && job.step == Step::VerifyIndirect && info.unmapped_why.empty()) {
          info.unmapped_why = "its Indirect Address 1..14 read back otherwise than written";
        }
      } else if (job.step == Step::VerifyIndirect && info.unmapped_why.empty()) {
        info.unmapped_why = "reading its Indirect Address back: " + r.message;
      }
      break;
    }
    case Step::WriteIndirect: {
      const auto want = compact_indirect_addresses();
      r = write_bytes_once(m, kIndirectMap.address, want);
      if (!r.ok()) info.unmapped_why = "the Indirect Address write: " + r.message;
      break;
    }
    case Step::ReadPosition:
      r = read_one_once(m, xs::kPresentPosition, data_);
      if (r.ok()) {
        job.present_ticks = dxl2::decode_i32(data_, 0);
        if (!plausible_ticks(job.present_ticks)) {
          job.result = {BusStatus::Partial,
                        "present position " + std::to_string(job.present_ticks) +
                            " ticks is outside one turn: its pose cannot be held"};
          job.step = Step::Done;
          return Advance::Failed;
        }
      }
      break;
    case Step::WriteGoal:
      r = write_one_once(m, xs::kGoalPosition, static_cast<std::uint32_t>(job.present_ticks));
      break;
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
  // What the scan only reads is not worth failing a servo for: an unknown mode is written anyway.
  // Torque Enable unknown: configure() switches that servo off before any EEPROM write.
  // A servo that cannot be mapped is read the long way (126..146), not failed.
  const bool optional = job.step == Step::ReadSettings || job.step == Step::ReadTorque ||
                        job.step == Step::ReadGoal || job.step == Step::ReadIndirect ||
                        job.step == Step::WriteIndirect || job.step == Step::VerifyIndirect;
  if (!r.ok() && !optional) {
    job.result = r;
    job.step = Step::Done;
    return Advance::Failed;
  }
  job.attempts = 0;
  job.step = next_step(job, job.step);
  return job.step == Step::Done ? Advance::Done : Advance::Working;
}

DynamixelBus::Advance DynamixelBus::run_job(ServoJob& job) {
  Advance a = Advance::Working;
  while (a == Advance::Working) a = advance(job);
  return a;
}

}  // namespace snake
