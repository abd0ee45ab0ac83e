// Several simulated servos on one half-duplex wire: request parsing, who answers, and reply timing.
#include "snake/sim/servo_chain.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "snake/bus/protocol.hpp"
#include "snake/bus/status_parser.hpp"
#include "snake/sim/simulated_servo.hpp"

namespace snake::sim {

namespace {

using dxl2::Instruction;
using dxl2::kBroadcastId;
using dxl2::StatusError;

/// Spreads one seed into independent-looking ones (SplitMix64), so neighbouring servos do not
/// get neighbouring generator states.
std::uint64_t split_seed(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (index + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::uint8_t with_error(const SimulatedServo& servo, StatusError error) {
  return static_cast<std::uint8_t>(static_cast<std::uint8_t>(error) | servo.error_flags());
}

/// One servo's part of a FAST reply, owning its data until the reply is encoded.
struct FastPart {
  std::uint8_t id = 0;
  std::uint8_t error = 0;
  std::vector<std::uint8_t> data;
  const SimulatedServo* servo = nullptr;
};

}  // namespace

ChainConfig make_chain_config(std::span<const std::uint8_t> ids, const SimulatedServoConfig& base) {
  ChainConfig config;
  for (const std::uint8_t id : ids) {
    SimulatedServoConfig servo = base;
    servo.id = id;
    config.servos.push_back(servo);
  }
  return config;
}

SimulatedServoChain::SimulatedServoChain(ChainConfig config)
    : baud_bps_(config.baud_bps),
      baud_code_(baud_rate_code(config.baud_bps)),
      inter_byte_timeout_s_(config.inter_byte_timeout_s),
      faults_(std::move(config.faults)),
      rng_(config.seed),
      now_s_(config.start_s),
      last_rx_s_(config.start_s),
      line_free_s_(config.start_s),
      protocol1_(config.protocol_version == 1.0) {
  if (protocol1_) prepare_protocol1(config);
  servos_.reserve(config.servos.size());
  for (std::size_t i = 0; i < config.servos.size(); ++i) {
    SimulatedServoConfig servo = config.servos[i];
    if (!servo.baud_rate_code) servo.baud_rate_code = baud_code_.value_or(3);
    servos_.emplace_back(servo, split_seed(config.seed, i));
  }
}

double SimulatedServoChain::wire_time_s(std::size_t bytes) const {
  return static_cast<double>(bytes) * 10.0 / static_cast<double>(baud_bps_);
}

// ---- Time and traffic ------------------------------------------------------------------------

void SimulatedServoChain::advance(double now_s) {
  if (!(now_s > now_s_)) return;
  const double dt = now_s - now_s_;
  for (SimulatedServo& servo : servos_) servo.step(dt);
  now_s_ = now_s;
}

void SimulatedServoChain::feed(std::span<const std::uint8_t> bytes, double now_s) {
  if (bytes.empty()) return;
  if (protocol1_) {
    feed_protocol1(bytes, now_s);
    return;
  }
  if (inter_byte_timeout_s_ > 0.0 && parser_.buffered() > 0 &&
      now_s - last_rx_s_ > inter_byte_timeout_s_) {
    parser_.reset();
  }
  last_rx_s_ = now_s;
  parser_.feed(bytes, [&](const dxl2::PacketView& packet) {
    advance(now_s);
    handle(packet);
  });
}

std::optional<double> SimulatedServoChain::next_ready_s() const {
  if (replies_.empty()) return std::nullopt;
  return replies_.front().ready_s;
}

void SimulatedServoChain::pop_ready(double now_s, std::vector<std::uint8_t>& out) {
  while (!replies_.empty() && replies_.front().ready_s <= now_s) {
    const std::vector<std::uint8_t>& bytes = replies_.front().bytes;
    out.insert(out.end(), bytes.begin(), bytes.end());
    replies_.pop_front();
  }
}

const QueuedReply* SimulatedServoChain::peek_reply() const {
  return replies_.empty() ? nullptr : &replies_.front();
}

std::optional<QueuedReply> SimulatedServoChain::pop_reply() {
  if (replies_.empty()) return std::nullopt;
  QueuedReply reply = std::move(replies_.front());
  replies_.pop_front();
  return reply;
}

SimulatedServo* SimulatedServoChain::servo(std::uint8_t id) {
  for (SimulatedServo& s : servos_) {
    if (s.id() == id) return &s;
  }
  return nullptr;
}

const SimulatedServo* SimulatedServoChain::servo(std::uint8_t id) const {
  for (const SimulatedServo& s : servos_) {
    if (s.id() == id) return &s;
  }
  return nullptr;
}

bool SimulatedServoChain::hears(const SimulatedServo& servo) const {
  return servo.listening() && (!baud_code_ || servo.baud_rate_code() == *baud_code_);
}

bool SimulatedServoChain::is_silent(std::uint8_t id) const {
  return std::find(faults_.silent_ids.begin(), faults_.silent_ids.end(), id) !=
         faults_.silent_ids.end();
}

bool SimulatedServoChain::mismaps(std::uint8_t id, std::uint16_t address) const {
  const ControlTable& t = kXSeriesControlTable;
  return address >= t.indirect_address_1.address && address < t.indirect_data_1.address &&
         std::find(faults_.mismapped_ids.begin(), faults_.mismapped_ids.end(), id) !=
             faults_.mismapped_ids.end();
}

std::span<const std::uint8_t> SimulatedServoChain::mismapped(std::uint16_t address,
                                                             std::span<const std::uint8_t> data) {
  mismap_.assign(data.begin(), data.end());
  // Each 2-byte Indirect Address (they start at an even offset from Indirect Address 1) + 1.
  const std::size_t first = (address - kXSeriesControlTable.indirect_address_1.address) % 2;
  for (std::size_t i = first; i + 1 < mismap_.size(); i += 2) {
    const auto v = static_cast<std::uint16_t>(dxl2::decode_u16(mismap_, i) + 1);
    mismap_[i] = static_cast<std::uint8_t>(v & 0xFF);
    mismap_[i + 1] = static_cast<std::uint8_t>(v >> 8);
  }
  return mismap_;
}

double SimulatedServoChain::uniform() {
  return static_cast<double>(rng_() >> 11) * 0x1.0p-53;
}

// ---- Requests --------------------------------------------------------------------------------

void SimulatedServoChain::handle(const dxl2::PacketView& packet) {
  ++counters_.requests;
  outgoing_.clear();
  const bool broadcast = packet.id == kBroadcastId;
  for (SimulatedServo& s : servos_) {
    if (hears(s) && (broadcast || s.id() == packet.id)) s.note_traffic();
  }

  switch (packet.instruction) {
    case Instruction::Ping:
      handle_ping(packet.id);
      break;
    case Instruction::SyncRead:
    case Instruction::FastSyncRead:
      if (broadcast) handle_group_read(packet, packet.instruction == Instruction::FastSyncRead);
      break;
    case Instruction::BulkRead:
    case Instruction::FastBulkRead:
      if (broadcast) handle_bulk_read(packet, packet.instruction == Instruction::FastBulkRead);
      break;
    case Instruction::SyncWrite:
      if (broadcast) handle_sync_write(packet.params());
      break;
    case Instruction::BulkWrite:
      if (broadcast) handle_bulk_write(packet.params());
      break;
    default:
      if (broadcast) {
        handle_broadcast(packet);
      } else if (SimulatedServo* target = servo(packet.id); target && hears(*target)) {
        handle_unicast(packet, *target);
      }
      break;
  }
  schedule();
}

void SimulatedServoChain::handle_ping(std::uint8_t id) {
  std::vector<const SimulatedServo*> answering;
  for (const SimulatedServo& s : servos_) {
    if (hears(s) && (id == kBroadcastId || s.id() == id)) answering.push_back(&s);
    if (id != kBroadcastId && !answering.empty()) break;
  }
  std::stable_sort(
      answering.begin(), answering.end(),
      [](const SimulatedServo* a, const SimulatedServo* b) { return a->id() < b->id(); });
  for (const SimulatedServo* s : answering) {
    scratch_.clear();
    s->ping_data(scratch_);
    add_status(s->id(), *s, s->error_flags(), scratch_);
  }
}

void SimulatedServoChain::handle_unicast(const dxl2::PacketView& packet, SimulatedServo& target) {
  const std::span<const std::uint8_t> params = packet.params();
  // The reply carries the id the request was sent to, even when the request changed it.
  const std::uint8_t id = packet.id;
  const std::uint8_t level_before = target.status_return_level();
  scratch_.clear();
  switch (packet.instruction) {
    case Instruction::Read: {
      const std::uint8_t error =
          params.size() != 4
              ? with_error(target, StatusError::DataLength)
              : target.read(dxl2::decode_u16(params), dxl2::decode_u16(params, 2), scratch_);
      if (target.status_return_level() >= 1) add_status(id, target, error, scratch_);
      break;
    }
    case Instruction::Write:
    case Instruction::RegWrite: {
      std::uint8_t error = with_error(target, StatusError::DataLength);
      if (params.size() >= 3) {
        const std::uint16_t address = dxl2::decode_u16(params);
        std::span<const std::uint8_t> data = params.subspan(2);
        if (mismaps(id, address)) data = mismapped(address, data);
        error = packet.instruction == Instruction::Write ? target.write(address, data)
                                                         : target.reg_write(address, data);
      }
      if (target.status_return_level() >= 2) add_status(id, target, error, {});
      break;
    }
    case Instruction::Action:
      target.action();
      if (target.status_return_level() >= 2) add_status(id, target, target.error_flags(), {});
      break;
    case Instruction::FactoryReset: {
      const std::uint8_t error = params.size() != 1 ? with_error(target, StatusError::DataLength)
                                                    : target.factory_reset(params[0]);
      if (level_before >= 2) add_status(id, target, error, {});
      break;
    }
    case Instruction::Reboot:
      // The status goes out before the restart, so it still shows the latched error.
      if (level_before >= 2) add_status(id, target, target.error_flags(), {});
      target.reboot();
      break;
    default:
      if (level_before >= 2)
        add_status(id, target, with_error(target, StatusError::Instruction), {});
      break;
  }
}

void SimulatedServoChain::handle_broadcast(const dxl2::PacketView& packet) {
  const std::span<const std::uint8_t> params = packet.params();
  for (SimulatedServo& s : servos_) {
    if (!hears(s)) continue;
    switch (packet.instruction) {
      case Instruction::Write:
        if (params.size() >= 3) s.write(dxl2::decode_u16(params), params.subspan(2));
        break;
      case Instruction::RegWrite:
        if (params.size() >= 3) s.reg_write(dxl2::decode_u16(params), params.subspan(2));
        break;
      case Instruction::Action:
        s.action();
        break;
      case Instruction::Reboot:
        s.reboot();
        break;
      case Instruction::FactoryReset:
        // The firmware refuses a broadcast reset of everything (it would give every servo ID 1).
        if (params.size() == 1 && params[0] != 0xFF) s.factory_reset(params[0]);
        break;
      default:
        break;  // READ and unknown instructions are not answered on broadcast
    }
  }
}

void SimulatedServoChain::handle_group_read(const dxl2::PacketView& packet, bool fast) {
  const std::span<const std::uint8_t> params = packet.params();
  if (params.size() < 5) return;
  const std::uint16_t address = dxl2::decode_u16(params);
  const std::uint16_t length = dxl2::decode_u16(params, 2);
  std::vector<FastPart> parts;
  for (const std::uint8_t id : params.subspan(4)) {
    const SimulatedServo* s = servo(id);
    if (s == nullptr || !hears(*s) || s->status_return_level() < 1) continue;
    if (!fast) {
      scratch_.clear();
      const std::uint8_t error = s->read(address, length, scratch_);
      add_status(id, *s, error, scratch_);
      continue;
    }
    if (!s->model().supports_fast_read(s->firmware_version()) || is_silent(id)) continue;
    FastPart part{id, 0, {}, s};
    part.error = s->read(address, length, part.data);
    part.data.resize(length, 0);  // a servo that failed the read still fills its slot
    parts.push_back(std::move(part));
  }
  if (fast && !parts.empty()) {
    std::vector<dxl2::FastStatusBlock> blocks;
    for (const FastPart& p : parts) blocks.push_back({p.id, p.error, p.data, true});
    add_fast(blocks, *parts.front().servo);
  }
}

void SimulatedServoChain::handle_bulk_read(const dxl2::PacketView& packet, bool fast) {
  const std::span<const std::uint8_t> params = packet.params();
  if (params.empty() || params.size() % 5 != 0) return;
  std::vector<FastPart> parts;
  for (std::size_t at = 0; at < params.size(); at += 5) {
    const std::uint8_t id = params[at];
    const std::uint16_t address = dxl2::decode_u16(params, at + 1);
    const std::uint16_t length = dxl2::decode_u16(params, at + 3);
    const SimulatedServo* s = servo(id);
    if (s == nullptr || !hears(*s) || s->status_return_level() < 1) continue;
    if (!fast) {
      scratch_.clear();
      const std::uint8_t error = s->read(address, length, scratch_);
      add_status(id, *s, error, scratch_);
      continue;
    }
    if (!s->model().supports_fast_read(s->firmware_version()) || is_silent(id)) continue;
    FastPart part{id, 0, {}, s};
    part.error = s->read(address, length, part.data);
    part.data.resize(length, 0);
    parts.push_back(std::move(part));
  }
  if (fast && !parts.empty()) {
    std::vector<dxl2::FastStatusBlock> blocks;
    for (const FastPart& p : parts) blocks.push_back({p.id, p.error, p.data, true});
    add_fast(blocks, *parts.front().servo);
  }
}

void SimulatedServoChain::handle_sync_write(std::span<const std::uint8_t> params) {
  if (params.size() < 4) return;
  const std::uint16_t address = dxl2::decode_u16(params);
  const std::uint16_t length = dxl2::decode_u16(params, 2);
  const std::span<const std::uint8_t> entries = params.subspan(4);
  const std::size_t entry = std::size_t{length} + 1;
  if (length == 0 || entries.empty() || entries.size() % entry != 0) return;
  for (std::size_t at = 0; at < entries.size(); at += entry) {
    SimulatedServo* s = servo(entries[at]);
    if (s != nullptr && hears(*s)) s->write(address, entries.subspan(at + 1, length));
  }
}

void SimulatedServoChain::handle_bulk_write(std::span<const std::uint8_t> params) {
  struct Entry {
    std::uint8_t id;
    std::uint16_t address;
    std::span<const std::uint8_t> data;
  };
  // A malformed packet is ignored whole rather than applied up to the damage.
  std::vector<Entry> entries;
  std::size_t at = 0;
  while (at < params.size()) {
    if (at + 5 > params.size()) return;
    const std::uint16_t length = dxl2::decode_u16(params, at + 3);
    if (length == 0 || at + 5 + length > params.size()) return;
    entries.push_back(
        {params[at], dxl2::decode_u16(params, at + 1), params.subspan(at + 5, length)});
    at += 5 + std::size_t{length};
  }
  for (const Entry& e : entries) {
    SimulatedServo* s = servo(e.id);
    if (s != nullptr && hears(*s)) s->write(e.address, e.data);
  }
}

// ---- Replies ---------------------------------------------------------------------------------

void SimulatedServoChain::add_status(std::uint8_t id, const SimulatedServo& servo,
                                     std::uint8_t error, std::span<const std::uint8_t> params) {
  if (is_silent(id)) return;
  Outgoing reply{id, servo.return_delay_s(), {}};
  if (dxl2::encode_status(id, error, params, reply.bytes)) outgoing_.push_back(std::move(reply));
}

void SimulatedServoChain::add_fast(std::span<const dxl2::FastStatusBlock> blocks,
                                   const SimulatedServo& first) {
  Outgoing reply{kBroadcastId, first.return_delay_s(), {}};
  if (dxl2::encode_fast_sync_status(blocks, reply.bytes)) outgoing_.push_back(std::move(reply));
}

void SimulatedServoChain::schedule() {
  double cursor = now_s_ + faults_.extra_latency_s;
  for (Outgoing& reply : outgoing_) {
    const double start = std::max(cursor + reply.return_delay_s, line_free_s_);
    const double ready = start + wire_time_s(reply.bytes.size());
    cursor = ready;
    line_free_s_ = ready;
    if (uniform() < faults_.drop_probability) {
      ++counters_.dropped;
      continue;
    }
    if (uniform() < faults_.corrupt_probability) {
      // From the byte after the instruction on, so the packet still frames and its CRC fails.
      // Protocol 1.0: from the error byte on (its packets are shorter).
      const std::size_t kFirst = protocol1_ ? 4 : dxl2::kPrefixBytes + 1;
      const std::size_t at =
          kFirst + static_cast<std::size_t>(rng_() % (reply.bytes.size() - kFirst));
      reply.bytes[at] ^= static_cast<std::uint8_t>(1u << (rng_() % 8));
      ++counters_.corrupted;
    }
    ++counters_.replies;
    replies_.push_back({start, ready, std::move(reply.bytes)});
  }
  outgoing_.clear();
}

}  // namespace snake::sim
