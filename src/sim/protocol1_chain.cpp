// The simulated servo chain's Protocol 1.0 side: each servo's Protocol 1.0 control table in front
// of its X-series mechanism, and the instructions PING, READ, WRITE, SYNC_WRITE and BULK_READ.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "snake/bus/protocol1.hpp"
#include "snake/model/servo_model.hpp"
#include "snake/sim/servo_chain.hpp"

namespace snake::sim {

namespace {

using dxl1::Instruction;
namespace eb = dxl1::error_bit;

/// The mechanism every Protocol 1.0 servo is simulated with (see SimulatedServoChain).
constexpr std::string_view kMechanism = "xl430-w250";
constexpr ControlTable kX = kXSeriesControlTable;
constexpr ServoUnits kXUnits{};

// Protocol 1.0 addresses the mapping needs beyond the model table's items.
constexpr std::uint8_t kMaxTorque = 14;
constexpr std::uint8_t kAlarmLed = 17;
constexpr std::uint8_t kTorqueLimit = 34;

std::uint16_t get16(const std::vector<std::uint8_t>& t, std::size_t at) {
  return static_cast<std::uint16_t>(t[at] | (t[at + 1] << 8));
}

void put16(std::vector<std::uint8_t>& t, std::size_t at, long value) {
  const auto v = static_cast<std::uint16_t>(value);
  t[at] = static_cast<std::uint8_t>(v & 0xFF);
  t[at + 1] = static_cast<std::uint8_t>(v >> 8);
}

/// A signed value as Protocol 1.0's sign-magnitude: bits 0..9 the magnitude, bit 10 set for
/// clockwise (negative).
long sign_magnitude(double value) {
  const long magnitude = std::min(1023L, std::lround(std::abs(value)));
  return value < 0.0 && magnitude > 0 ? magnitude | 0x400 : magnitude;
}

std::int32_t mechanism_ticks(const ServoModelInfo& m, long p1_ticks) {
  const double deg = m.ticks_to_deg(static_cast<std::int32_t>(p1_ticks));
  return static_cast<std::int32_t>(std::lround(deg / kXUnits.deg_per_tick())) + kXUnits.centre_tick;
}

long protocol1_ticks(const ServoModelInfo& m, std::int32_t x_ticks) {
  const double deg = (x_ticks - kXUnits.centre_tick) * kXUnits.deg_per_tick();
  const long ticks = std::lround(deg / m.units.deg_per_tick()) + m.units.centre_tick;
  return std::clamp<long>(ticks, m.ranges.position_min_ticks, m.ranges.position_max_ticks);
}

void write_x(SimulatedServo& s, ControlItem item, std::int64_t value) {
  std::uint8_t bytes[4]{};
  for (std::size_t b = 0; b < item.size && b < 4; ++b) {
    bytes[b] = static_cast<std::uint8_t>((static_cast<std::uint64_t>(value) >> (8 * b)) & 0xFF);
  }
  s.write(item.address, std::span<const std::uint8_t>(bytes, item.size));
}

}  // namespace

void SimulatedServoChain::prepare_protocol1(ChainConfig& config) {
  faces_.clear();
  for (SimulatedServoConfig& servo : config.servos) {
    const ServoModelInfo* model = servo_model_named(servo.model);
    if (model == nullptr || model->protocol_version != 1.0) {
      throw std::invalid_argument("servo model '" + std::string(servo.model) +
                                  "' does not speak Protocol 1.0");
    }
    Protocol1Face face;
    face.model = model;
    face.table.assign(model->items.end(), 0);
    const ControlTable& t = model->items;
    put16(face.table, t.model_number.address, model->model_number);
    face.table[t.baud_rate.address] = model->factory.baud_rate_code;
    put16(face.table, t.min_position_limit.address, model->ranges.position_min_ticks);
    put16(face.table, t.max_position_limit.address, model->ranges.position_max_ticks);
    face.table[t.temperature_limit.address] = model->factory.temperature_limit_c;
    face.table[t.min_voltage_limit.address] =
        static_cast<std::uint8_t>(model->factory.min_voltage_limit);
    face.table[t.max_voltage_limit.address] =
        static_cast<std::uint8_t>(model->factory.max_voltage_limit);
    put16(face.table, kMaxTorque, 1023);
    face.table[t.status_return_level.address] = 2;
    face.table[kAlarmLed] = model->factory.shutdown;
    face.table[t.shutdown.address] = model->factory.shutdown;
    put16(face.table, kTorqueLimit, 1023);
    faces_.push_back(std::move(face));
    servo.model = kMechanism;
  }
}

const ServoModelInfo* SimulatedServoChain::protocol1_model(std::size_t index) const {
  return index < faces_.size() ? faces_[index].model : nullptr;
}

std::size_t SimulatedServoChain::index_of(std::uint8_t id, std::size_t from) const {
  for (std::size_t i = from; i < servos_.size(); ++i) {
    if (servos_[i].id() == id) return i;
  }
  return servos_.size();
}

void SimulatedServoChain::feed_protocol1(std::span<const std::uint8_t> bytes, double now_s) {
  if (inter_byte_timeout_s_ > 0.0 && parser1_.buffered() > 0 &&
      now_s - last_rx_s_ > inter_byte_timeout_s_) {
    parser1_.reset();
  }
  last_rx_s_ = now_s;
  parser1_.feed(bytes, [&](const dxl1::PacketView& packet) {
    advance(now_s);
    handle1(packet);
  });
}

void SimulatedServoChain::sync1(std::size_t index) {
  // The items the mechanism owns, refreshed into the Protocol 1.0 table before a read.
  const SimulatedServo& s = servos_[index];
  Protocol1Face& face = faces_[index];
  const ServoModelInfo& m = *face.model;
  const ControlTable& t = m.items;
  std::vector<std::uint8_t>& table = face.table;
  const std::span<const std::uint8_t> x = s.control_table();
  table[t.firmware_version.address] = s.firmware_version();
  table[t.id.address] = s.id();
  table[t.return_delay_time.address] = x[kX.return_delay_time.address];
  table[t.torque_enable.address] = s.torque_enabled() ? 1 : 0;
  table[t.led.address] = x[kX.led.address];
  put16(table, t.goal_position.address, protocol1_ticks(m, s.goal_position_ticks()));
  put16(table, t.present_position.address, protocol1_ticks(m, s.present_position_ticks()));
  const double rpm = s.present_velocity_units() * kXUnits.velocity_rpm_per_unit;
  put16(table, t.present_velocity.address, sign_magnitude(rpm / m.units.velocity_rpm_per_unit));
  // The mechanism reports Present Load in 0.1 %, the unit Protocol 1.0 uses.
  put16(table, t.present_current.address, sign_magnitude(s.present_current_units()));
  const auto volts = static_cast<std::uint16_t>(x[kX.present_input_voltage.address] |
                                                (x[kX.present_input_voltage.address + 1] << 8));
  table[t.present_input_voltage.address] = static_cast<std::uint8_t>(std::min<int>(volts, 255));
  table[t.present_temperature.address] = s.present_temperature_c();
  table[t.moving.address] = s.moving() ? 1 : 0;
}

std::uint8_t SimulatedServoChain::state_error1(std::size_t index) const {
  // Input voltage, overheating and overload sit at the same bits in both protocols.
  return static_cast<std::uint8_t>(servos_[index].hardware_error_status() & eb::kHardware);
}

std::uint8_t SimulatedServoChain::read1(std::size_t index, std::uint8_t address,
                                        std::uint8_t length, std::vector<std::uint8_t>& out) {
  const std::vector<std::uint8_t>& table = faces_[index].table;
  if (length == 0 || std::size_t{address} + length > table.size()) return eb::kRange;
  sync1(index);
  out.insert(out.end(), table.begin() + address, table.begin() + address + length);
  return 0;
}

std::uint8_t SimulatedServoChain::write1(std::size_t index, std::uint8_t address,
                                         std::span<const std::uint8_t> data) {
  Protocol1Face& face = faces_[index];
  const ServoModelInfo& m = *face.model;
  const ControlTable& t = m.items;
  const std::size_t end = std::size_t{address} + data.size();
  if (data.empty() || end > face.table.size()) return eb::kRange;
  const auto covers = [&](ControlItem item) {
    return item.present() && address <= item.address && item.address + item.size <= end;
  };
  const auto touches = [&](std::size_t from, std::size_t to) { return address < to && end > from; };
  // Model Number, Firmware Version and the present values are read-only.
  if (touches(0, 3) || touches(t.present_position.address, t.moving.address + 1u)) {
    return eb::kRange;
  }
  sync1(index);
  std::vector<std::uint8_t> next = face.table;
  std::copy(data.begin(), data.end(), next.begin() + address);
  const long goal = get16(next, t.goal_position.address);
  const long cw = get16(next, t.min_position_limit.address);
  const long ccw = get16(next, t.max_position_limit.address);
  const bool wheel = cw == 0 && ccw == 0;
  if (covers(t.goal_position)) {
    if (goal > m.ranges.position_max_ticks) return eb::kRange;
    if (!wheel && (goal < cw || goal > ccw)) return eb::kAngleLimit;
  }
  if (covers(t.torque_enable) && next[t.torque_enable.address] > 1) return eb::kRange;
  face.table = std::move(next);
  SimulatedServo& s = servos_[index];
  if (covers(t.id)) write_x(s, kX.id, face.table[t.id.address]);
  if (covers(t.return_delay_time)) {
    write_x(s, kX.return_delay_time, face.table[t.return_delay_time.address]);
  }
  if (covers(t.led)) write_x(s, kX.led, face.table[t.led.address]);
  if (covers(t.profile_velocity)) {
    const double rpm =
        get16(face.table, t.profile_velocity.address) * m.units.velocity_rpm_per_unit;
    write_x(s, kX.profile_velocity, std::lround(rpm / kXUnits.velocity_rpm_per_unit));
  }
  if (covers(t.torque_enable)) {
    // Protocol 1.0 has no REBOOT: switching torque on again clears an overload or overheating
    // (it comes back at once if its cause remains).
    if (face.table[t.torque_enable.address] == 1) s.clear_hardware_errors();
    write_x(s, kX.torque_enable, face.table[t.torque_enable.address]);
  }
  // In wheel mode Goal Position has no effect (the Moving Speed would turn the wheel).
  if (covers(t.goal_position) && !wheel) write_x(s, kX.goal_position, mechanism_ticks(m, goal));
  return 0;
}

void SimulatedServoChain::add_status1(std::size_t index, std::uint8_t error,
                                      std::span<const std::uint8_t> params, bool garbled) {
  const std::uint8_t id = servos_[index].id();
  if (is_silent(id)) return;
  Outgoing reply{id, servos_[index].return_delay_s(), {}};
  if (!dxl1::encode_status(id, error, params, reply.bytes)) return;
  // Two servos talking at once: the controller receives a mix that fails its checksum.
  if (garbled) reply.bytes.back() ^= 0x5A;
  outgoing_.push_back(std::move(reply));
}

void SimulatedServoChain::handle1(const dxl1::PacketView& packet) {
  ++counters_.requests;
  outgoing_.clear();
  const bool broadcast = packet.id == dxl1::kBroadcastId;
  for (SimulatedServo& s : servos_) {
    if (hears(s) && (broadcast || s.id() == packet.id)) s.note_traffic();
  }
  const std::span<const std::uint8_t> params = packet.params;
  const Instruction instruction = packet.instruction();
  if (broadcast) {
    if (instruction == Instruction::Write && params.size() >= 2) {
      for (std::size_t i = 0; i < servos_.size(); ++i) {
        if (hears(servos_[i])) write1(i, params[0], params.subspan(1));
      }
    } else if (instruction == Instruction::SyncWrite && params.size() >= 3) {
      const std::uint8_t address = params[0];
      const std::size_t length = params[1];
      const std::span<const std::uint8_t> entries = params.subspan(2);
      if (length > 0 && entries.size() % (length + 1) == 0) {
        for (std::size_t at = 0; at < entries.size(); at += length + 1) {
          for (std::size_t i = index_of(entries[at]); i < servos_.size();
               i = index_of(entries[at], i + 1)) {
            if (hears(servos_[i])) write1(i, address, entries.subspan(at + 1, length));
          }
        }
      }
    } else if (instruction == Instruction::BulkRead && params.size() >= 4 &&
               (params.size() - 1) % 3 == 0) {
      // In order, each after the one before it; the first that does not answer stops the rest.
      for (std::size_t at = 1; at < params.size(); at += 3) {
        const std::size_t i = index_of(params[at + 1]);
        if (i >= servos_.size() || !hears(servos_[i]) || is_silent(servos_[i].id())) break;
        // AX servos do not know BULK_READ.
        if (faces_[i].model->units.ticks_per_rev != 4096.0) break;
        scratch_.clear();
        const std::uint8_t error = read1(i, params[at + 2], params[at], scratch_);
        add_status1(i, static_cast<std::uint8_t>(error | state_error1(i)), scratch_);
        if (error != 0) break;
      }
    }
    schedule();
    return;
  }
  const std::size_t first = index_of(packet.id);
  if (first >= servos_.size() || !hears(servos_[first])) {
    schedule();
    return;
  }
  const bool shared = index_of(packet.id, first + 1) < servos_.size();
  const std::uint8_t level =
      faces_[first].table[faces_[first].model->items.status_return_level.address];
  scratch_.clear();
  std::uint8_t error = 0;
  bool reply = true;
  switch (instruction) {
    case Instruction::Ping:
      break;
    case Instruction::Read:
      if (params.size() != 2) {
        error = eb::kInstruction;
      } else {
        error = read1(first, params[0], params[1], scratch_);
      }
      reply = level >= 1;
      break;
    case Instruction::Write:
      error = params.size() >= 2 ? write1(first, params[0], params.subspan(1)) : eb::kInstruction;
      for (std::size_t i = index_of(packet.id, first + 1); params.size() >= 2 && i < servos_.size();
           i = index_of(packet.id, i + 1)) {
        if (hears(servos_[i])) write1(i, params[0], params.subspan(1));
      }
      reply = level >= 2;
      break;
    default:
      error = eb::kInstruction;
      reply = level >= 2;
      break;
  }
  if (reply)
    add_status1(first, static_cast<std::uint8_t>(error | state_error1(first)), scratch_, shared);
  schedule();
}

}  // namespace snake::sim
