// MultiBus's whole-robot calls: the merged scan, configuration, all-or-nothing torque, the Bus
// Watchdog, reconnects, and the single-servo calls routed to the module's bus.
#include <algorithm>
#include <cctype>
#include <limits>
#include <utility>

#include "snake/bus/multi_bus.hpp"

namespace snake {
namespace {

int severity(BusStatus s) {
  return s == BusStatus::Ok ? 0 : (s == BusStatus::Partial ? 1 : 2);
}

/// Keeps the worse of two results (the first of equals).
void keep_worse(BusResult& into, BusResult from) {
  if (severity(from.status) > severity(into.status)) into = std::move(from);
}

constexpr double kForever = std::numeric_limits<double>::infinity();

}  // namespace

std::string MultiBus::prefix(std::size_t p) const {
  return "bus " + std::to_string(p + 1) + " (" + parts_[p].name + "): ";
}

std::string MultiBus::robot_modules(std::size_t p, const std::string& text) const {
  // A part numbers its modules from 0; the operator knows the robot's numbers.
  static constexpr std::string_view kWord = "module ";
  const std::vector<std::size_t>& modules = parts_[p].modules;
  std::string out;
  std::size_t at = 0;
  for (;;) {
    const std::size_t hit = text.find(kWord, at);
    if (hit == std::string::npos) break;
    std::size_t end = hit + kWord.size();
    std::size_t local = 0;
    bool digits = false;
    while (end < text.size() && std::isdigit(static_cast<unsigned char>(text[end])) != 0) {
      local = local * 10 + static_cast<std::size_t>(text[end] - '0');
      digits = true;
      ++end;
    }
    out.append(text, at, hit + kWord.size() - at);
    if (digits && local < modules.size()) {
      out += std::to_string(modules[local]);
    } else {
      out.append(text, hit + kWord.size(), end - hit - kWord.size());
    }
    at = end;
  }
  out.append(text, at, std::string::npos);
  return out;
}

BusResult MultiBus::tagged(std::size_t p, BusResult r) const {
  if (!r.message.empty()) r.message = prefix(p) + robot_modules(p, r.message);
  return r;
}

BusResult MultiBus::busy(std::size_t p) const {
  return {BusStatus::Fault, prefix(p) + "still busy with a late cycle: nothing sent"};
}

std::optional<std::size_t> MultiBus::robot_module(std::size_t p,
                                                  std::optional<std::size_t> index) const {
  const std::vector<std::size_t>& modules = parts_[p].modules;
  if (!index || *index >= modules.size()) return std::nullopt;
  return modules[*index];
}

bool MultiBus::locate(std::size_t module, std::size_t& p, std::size_t& index) const {
  if (module >= slot_.size()) return false;
  p = slot_[module].part;
  index = slot_[module].index;
  return true;
}

ScanReport MultiBus::merge_scans(const std::vector<const ScanReport*>& reports) const {
  ScanReport out;
  const bool any_servos = std::any_of(reports.begin(), reports.end(),
                                      [](const ScanReport* r) { return !r->servos.empty(); });
  if (any_servos) out.servos.resize(feedback_.size());
  for (std::size_t p = 0; p < reports.size(); ++p) {
    const ScanReport& r = *reports[p];
    for (const ScanReport::Finding& f : r.findings) {
      out.findings.push_back({f.level, prefix(p) + robot_modules(p, f.message)});
    }
    out.servos_expected += r.servos_expected;
    out.servos_found += r.servos_found;
    if (!any_servos) continue;
    const std::vector<std::size_t>& modules = parts_[p].modules;
    for (std::size_t i = 0; i < modules.size(); ++i) {
      if (r.servos.empty()) {
        out.servos[modules[i]].torque = 0;  // a bus that does not scan: found, torque off
      } else if (i < r.servos.size()) {
        out.servos[modules[i]] = r.servos[i];
      }
    }
  }
  return out;
}

ScanReport MultiBus::open() {
  std::vector<ScanReport> reports(parts_.size());
  for (std::size_t p = 0; p < parts_.size(); ++p) {
    if (!idle(p, kForever)) continue;  // cannot happen: a wait without end
    reports[p] = parts_[p].bus->open();
    parts_[p].late = false;
    parts_[p].down = false;
    refresh(p);
  }
  std::vector<const ScanReport*> views;
  for (const ScanReport& r : reports) views.push_back(&r);
  scan_ = merge_scans(views);
  return scan_;
}

BusResult MultiBus::configure() {
  BusResult all;
  for (std::size_t p = 0; p < parts_.size(); ++p) {
    if (!idle(p, options_.busy_wait_s)) {
      keep_worse(all, busy(p));
      continue;
    }
    keep_worse(all, tagged(p, parts_[p].bus->configure()));
    refresh(p);
  }
  return all;
}

BusResult MultiBus::set_torque(bool on) {
  if (!on) {
    // Off reaches every bus that can take it, whatever another one says.
    BusResult all;
    for (std::size_t p = 0; p < parts_.size(); ++p) {
      if (!idle(p, options_.busy_wait_s)) {
        keep_worse(all, busy(p));
        continue;
      }
      keep_worse(all, tagged(p, parts_[p].bus->set_torque(false)));
      refresh(p);
    }
    return all;
  }
  for (std::size_t p = 0; p < parts_.size(); ++p) {
    if (!idle(p, options_.busy_wait_s)) return busy(p);
    if (!parts_[p].health.connected) {
      return {BusStatus::Fault, prefix(p) + "not connected: torque stays off on every bus"};
    }
  }
  // What held before the call (found holding at the start, switched on one by one) keeps
  // holding if the arming fails: as ControlLoop::let_go_after_failed_arming does.
  std::vector<std::uint8_t> held(feedback_.size(), 0);
  for (std::size_t m = 0; m < feedback_.size(); ++m) held[m] = feedback_[m].torque_enabled ? 1 : 0;
  for (std::size_t p = 0; p < parts_.size(); ++p) {
    BusResult r = parts_[p].bus->set_torque(true);
    refresh(p);
    if (!r.ok()) {
      // All or nothing: the buses before it took torque, and this one may have in part.
      let_go(p, held);
      return tagged(p, std::move(r));
    }
  }
  return BusResult::success();
}

void MultiBus::let_go(std::size_t upto, const std::vector<std::uint8_t>& held) {
  for (std::size_t p = 0; p <= upto && p < parts_.size(); ++p) {
    Part& part = parts_[p];
    const bool some_held = std::any_of(part.modules.begin(), part.modules.end(),
                                       [&held](std::size_t m) { return held[m] != 0; });
    if (!some_held) {
      part.bus->set_torque(false);
    } else {
      for (std::size_t i = 0; i < part.modules.size(); ++i) {
        if (held[part.modules[i]] == 0) part.bus->set_servo_torque(i, false);
      }
    }
    refresh(p);
  }
}

BusResult MultiBus::set_bus_watchdog(double timeout_s) {
  BusResult all;
  for (std::size_t p = 0; p < parts_.size(); ++p) {
    if (!idle(p, options_.busy_wait_s)) {
      keep_worse(all, busy(p));
      continue;
    }
    keep_worse(all, tagged(p, parts_[p].bus->set_bus_watchdog(timeout_s)));
    refresh(p);
  }
  return all;
}

bool MultiBus::try_reconnect(double now_s) {
  collect_late();
  bool whole = true;
  for (std::size_t p = 0; p < parts_.size(); ++p) {
    Part& part = parts_[p];
    if (part.health.connected) continue;
    part.down = true;
    if (idle(p, 0.0)) {
      part.bus->try_reconnect(now_s);  // bounded work per call
      refresh(p);
    }
    whole = whole && part.health.connected;
  }
  if (!whole) return false;
  const bool any_down =
      std::any_of(parts_.begin(), parts_.end(), [](const Part& part) { return part.down; });
  if (!any_down) return true;
  // Whole again. A reconnected bus starts with torque off (its servos may have lost power); the
  // buses that stayed up drop it too, so that "reconnected: disarmed" is true of every servo.
  std::vector<std::size_t> stayed_up;
  for (std::size_t p = 0; p < parts_.size(); ++p) {
    if (parts_[p].down || !idle(p, options_.busy_wait_s)) continue;
    parts_[p].bus->set_torque(false);
    refresh(p);
    stayed_up.push_back(p);
  }
  if (!std::all_of(parts_.begin(), parts_.end(),
                   [](const Part& part) { return part.health.connected; })) {
    return false;  // one went down meanwhile: the next calls bring it back
  }
  std::vector<const ScanReport*> views;
  for (const Part& part : parts_) views.push_back(&part.bus->last_scan());
  scan_ = merge_scans(views);
  for (const std::size_t p : stayed_up) {
    for (const std::size_t m : parts_[p].modules) {
      if (m < scan_.servos.size()) scan_.servos[m] = ScanReport::ServoAtStart{0, std::nullopt};
    }
  }
  for (Part& part : parts_) {
    part.down = false;
    part.late = false;
  }
  return true;
}

void MultiBus::close() {
  for (std::size_t p = 0; p < parts_.size(); ++p) {
    idle(p, kForever);
    parts_[p].bus->close();
    refresh(p);
  }
}

// ---- One servo at a time: routed to the module's bus, its index translated ---------------------

BusResult MultiBus::reboot(std::size_t module) {
  std::size_t p = 0, i = 0;
  if (!locate(module, p, i))
    return {BusStatus::Fault, "there is no module " + std::to_string(module)};
  if (!idle(p, options_.busy_wait_s)) return busy(p);
  BusResult r = tagged(p, parts_[p].bus->reboot(i));
  refresh(p);
  return r;
}

bool MultiBus::start_reboot(std::size_t module, double now_s, std::string& why) {
  std::size_t p = 0, i = 0;
  if (!locate(module, p, i)) {
    why = "there is no module " + std::to_string(module);
    return false;
  }
  if (reboot_part_) {
    why = "another servo is rebooting";
    return false;
  }
  if (!idle(p, 0.0)) {
    why = busy(p).message;
    return false;
  }
  const bool ok = parts_[p].bus->start_reboot(i, now_s, why);
  refresh(p);
  if (!ok) {
    why = prefix(p) + robot_modules(p, why);
    return false;
  }
  reboot_part_ = p;
  rebooting_ = robot_module(p, parts_[p].bus->rebooting());
  return true;
}

std::optional<BusResult> MultiBus::step_reboot(double now_s) {
  if (!reboot_part_) return std::nullopt;
  const std::size_t p = *reboot_part_;
  if (!idle(p, 0.0)) return std::nullopt;  // the next tick steps it
  std::optional<BusResult> r = parts_[p].bus->step_reboot(now_s);
  refresh(p);
  rebooting_ = robot_module(p, parts_[p].bus->rebooting());
  if (!r) return std::nullopt;
  reboot_part_.reset();
  rebooting_.reset();
  return tagged(p, std::move(*r));
}

BusResult MultiBus::ping(std::size_t module, PingReply& reply) {
  std::size_t p = 0, i = 0;
  if (!locate(module, p, i))
    return {BusStatus::Fault, "there is no module " + std::to_string(module)};
  if (!idle(p, 0.0)) return busy(p);
  BusResult r = tagged(p, parts_[p].bus->ping(i, reply));
  refresh(p);
  return r;
}

BusResult MultiBus::set_led(std::size_t module, bool on) {
  std::size_t p = 0, i = 0;
  if (!locate(module, p, i))
    return {BusStatus::Fault, "there is no module " + std::to_string(module)};
  if (!idle(p, 0.0)) return busy(p);
  BusResult r = tagged(p, parts_[p].bus->set_led(i, on));
  refresh(p);
  return r;
}

BusResult MultiBus::set_servo_torque(std::size_t module, bool on) {
  std::size_t p = 0, i = 0;
  if (!locate(module, p, i))
    return {BusStatus::Fault, "there is no module " + std::to_string(module)};
  if (!idle(p, 0.0)) return busy(p);
  BusResult r = tagged(p, parts_[p].bus->set_servo_torque(i, on));
  refresh(p);
  return r;
}

bool MultiBus::start_inspect(std::size_t module, double now_s, std::string& why) {
  std::size_t p = 0, i = 0;
  if (!locate(module, p, i)) {
    why = "there is no module " + std::to_string(module);
    return false;
  }
  if (!idle(p, 0.0)) {
    why = busy(p).message;
    return false;
  }
  const bool ok = parts_[p].bus->start_inspect(i, now_s, why);
  refresh(p);
  if (!ok) {
    why = prefix(p) + robot_modules(p, why);
    return false;
  }
  inspect_part_ = p;  // replaces a read under way (on this bus or another, never stepped again)
  return true;
}

std::optional<BusResult> MultiBus::step_inspect(double now_s, ServoDetails& details) {
  if (!inspect_part_) return std::nullopt;
  const std::size_t p = *inspect_part_;
  if (!idle(p, 0.0)) return std::nullopt;
  std::optional<BusResult> r = parts_[p].bus->step_inspect(now_s, details);
  refresh(p);
  if (!r) return std::nullopt;
  inspect_part_.reset();
  const std::vector<std::size_t>& modules = parts_[p].modules;
  if (details.module >= 0 && static_cast<std::size_t>(details.module) < modules.size()) {
    details.module = static_cast<int>(modules[static_cast<std::size_t>(details.module)]);
  }
  return tagged(p, std::move(*r));
}

}  // namespace snake
