// The Dynamixel Protocol 2.0 codec: packets built and decoded, CRC, byte stuffing (pure).
#include "snake/bus/protocol.hpp"

#include <algorithm>
#include <cassert>

namespace snake::dxl2 {
namespace {

constexpr std::uint16_t kCrcPolynomial = 0x8005;

constexpr std::array<std::uint16_t, 256> make_crc_table() {
  std::array<std::uint16_t, 256> table{};
  for (std::size_t i = 0; i < table.size(); ++i) {
    auto crc = static_cast<std::uint16_t>(i << 8);
    for (int bit = 0; bit < 8; ++bit) {
      const bool top = (crc & 0x8000) != 0;
      crc = static_cast<std::uint16_t>(crc << 1);
      if (top) crc ^= kCrcPolynomial;
    }
    table[i] = crc;
  }
  return table;
}
constexpr std::array<std::uint16_t, 256> kCrcTable = make_crc_table();

constexpr std::uint8_t low(std::uint16_t v) {
  return static_cast<std::uint8_t>(v & 0xFF);
}
constexpr std::uint8_t high(std::uint16_t v) {
  return static_cast<std::uint8_t>(v >> 8);
}

/// Appends bytes, inserting the stuffing FD after every FF FF FD of the original bytes.
class Stuffer {
 public:
  explicit Stuffer(std::vector<std::uint8_t>& out) : out_(out) {}

  void put(std::uint8_t b) {
    out_.push_back(b);
    if (b == 0xFD && prev1_ == 0xFF && prev2_ == 0xFF) out_.push_back(0xFD);
    prev2_ = prev1_;
    prev1_ = b;
  }

 private:
  std::vector<std::uint8_t>& out_;
  // The window starts empty at the instruction byte: stuffing never looks back into LEN.
  std::uint8_t prev1_ = 0;
  std::uint8_t prev2_ = 0;
};

/// Builds one stuffed packet in place at the end of `out`, so no temporary buffer is needed.
class PacketWriter {
 public:
  PacketWriter(std::uint8_t id, std::uint8_t instruction, std::vector<std::uint8_t>& out)
      : out_(out), start_(out.size()), stuffer_(out) {
    out_.insert(out_.end(), kHeader.begin(), kHeader.end());
    out_.push_back(id);
    out_.push_back(0);  // LEN, patched by finish() once the stuffed size is known
    out_.push_back(0);
    stuffer_.put(instruction);
  }

  void put(std::uint8_t b) { stuffer_.put(b); }
  void put(std::span<const std::uint8_t> bytes) {
    for (const std::uint8_t b : bytes) stuffer_.put(b);
  }
  void put_u16(std::uint16_t v) {
    stuffer_.put(low(v));
    stuffer_.put(high(v));
  }

  /// Patches LEN and appends the CRC; removes the packet again when it came out too long.
  bool finish() {
    const std::size_t total = out_.size() - start_ + 2;
    if (total > kMaxPacketBytes) {
      out_.resize(start_);
      return false;
    }
    const auto len = static_cast<std::uint16_t>(total - kPrefixBytes);
    out_[start_ + 5] = low(len);
    out_[start_ + 6] = high(len);
    const std::uint16_t crc = crc16(std::span<const std::uint8_t>(out_).subspan(start_));
    out_.push_back(low(crc));
    out_.push_back(high(crc));
    return true;
  }

 private:
  std::vector<std::uint8_t>& out_;
  std::size_t start_;
  Stuffer stuffer_;
};

/// Whether `params` unstuffed bytes can fit at all; stuffing only adds, so this rejects huge
/// arguments before anything is written.
constexpr bool may_fit(std::size_t params) {
  return params <= kMaxPacketBytes - kMinPacketBytes;
}

std::uint8_t code(Instruction instruction) {
  return static_cast<std::uint8_t>(instruction);
}

bool encode_group_read(Instruction instruction, std::uint16_t address, std::uint16_t length,
                       std::span<const std::uint8_t> ids, std::vector<std::uint8_t>& out) {
  if (!may_fit(4 + ids.size())) return false;
  PacketWriter w(kBroadcastId, code(instruction), out);
  w.put_u16(address);
  w.put_u16(length);
  w.put(ids);
  return w.finish();
}

bool encode_bulk(Instruction instruction, std::span<const BulkReadEntry> entries,
                 std::vector<std::uint8_t>& out) {
  if (!may_fit(5 * entries.size())) return false;
  PacketWriter w(kBroadcastId, code(instruction), out);
  for (const BulkReadEntry& e : entries) {
    w.put(e.id);
    w.put_u16(e.address);
    w.put_u16(e.length);
  }
  return w.finish();
}

/// Splits a FAST reply given each block's data length (length_of(i) for block i < count).
template <typename LengthOf>
bool split_blocks(const PacketView& packet, std::size_t count, LengthOf length_of,
                  std::vector<FastStatusBlock>& out) {
  out.clear();
  const std::span<const std::uint8_t> body = packet.body;
  if (!packet.is_fast_status() || count == 0 || body.size() + 3 > 0xFFFF) return false;
  std::size_t expected = 0;
  for (std::size_t i = 0; i < count; ++i) expected += length_of(i) + 4;
  // The last block's CRC is the packet CRC, which is not part of the body.
  if (expected != body.size() + 2) return false;

  const auto len = static_cast<std::uint16_t>(body.size() + 3);
  const std::array<std::uint8_t, 8> prefix{
      kHeader[0],   kHeader[1], kHeader[2], kHeader[3],
      kBroadcastId, low(len),   high(len),  code(Instruction::Status)};
  std::uint16_t crc = crc16(prefix);
  std::size_t pos = 0;
  std::size_t crc_from = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t data_length = length_of(i);
    FastStatusBlock block;
    block.error = body[pos];
    block.id = body[pos + 1];
    block.data = body.subspan(pos + 2, data_length);
    pos += 2 + data_length;
    if (i + 1 < count) {
      // The running CRC covers the earlier blocks' CRC bytes too: each servo sums what it heard.
      crc = crc16(body.subspan(crc_from, pos - crc_from), crc);
      block.crc_ok = decode_u16(body, pos) == crc;
      crc_from = pos;
      pos += 2;
    }
    out.push_back(block);
  }
  return true;
}

}  // namespace

std::string_view instruction_name(Instruction instruction) {
  switch (instruction) {
    case Instruction::Ping:
      return "PING";
    case Instruction::Read:
      return "READ";
    case Instruction::Write:
      return "WRITE";
    case Instruction::RegWrite:
      return "REG_WRITE";
    case Instruction::Action:
      return "ACTION";
    case Instruction::FactoryReset:
      return "FACTORY_RESET";
    case Instruction::Reboot:
      return "REBOOT";
    case Instruction::Status:
      return "STATUS";
    case Instruction::SyncRead:
      return "SYNC_READ";
    case Instruction::SyncWrite:
      return "SYNC_WRITE";
    case Instruction::FastSyncRead:
      return "FAST_SYNC_READ";
    case Instruction::BulkRead:
      return "BULK_READ";
    case Instruction::BulkWrite:
      return "BULK_WRITE";
    case Instruction::FastBulkRead:
      return "FAST_BULK_READ";
  }
  return "UNKNOWN";
}

std::uint16_t crc16(std::span<const std::uint8_t> bytes, std::uint16_t init) {
  std::uint16_t crc = init;
  for (const std::uint8_t b : bytes) {
    crc = static_cast<std::uint16_t>((crc << 8) ^ kCrcTable[((crc >> 8) ^ b) & 0xFF]);
  }
  return crc;
}

void stuff(std::span<const std::uint8_t> bytes, std::vector<std::uint8_t>& out) {
  Stuffer s(out);
  for (const std::uint8_t b : bytes) s.put(b);
}

std::size_t unstuff(std::span<const std::uint8_t> stuffed, std::span<std::uint8_t> out) {
  std::size_t n = 0;
  std::uint8_t prev1 = 0;
  std::uint8_t prev2 = 0;
  bool skip_fd = false;  // the byte just written completed FF FF FD: an FD next is stuffing
  for (const std::uint8_t b : stuffed) {
    if (skip_fd) {
      skip_fd = false;
      if (b == 0xFD) continue;
    }
    if (n == out.size()) break;
    out[n++] = b;
    skip_fd = b == 0xFD && prev1 == 0xFF && prev2 == 0xFF;
    prev2 = prev1;
    prev1 = b;
  }
  return n;
}

void unstuff(std::span<const std::uint8_t> stuffed, std::vector<std::uint8_t>& out) {
  const std::size_t start = out.size();
  out.resize(start + stuffed.size());
  const std::size_t n = unstuff(stuffed, std::span<std::uint8_t>(out).subspan(start));
  out.resize(start + n);
}

bool encode_instruction(std::uint8_t id, Instruction instruction,
                        std::span<const std::uint8_t> params, std::vector<std::uint8_t>& out) {
  if (!may_fit(params.size())) return false;
  PacketWriter w(id, code(instruction), out);
  w.put(params);
  return w.finish();
}

void encode_ping(std::uint8_t id, std::vector<std::uint8_t>& out) {
  PacketWriter w(id, code(Instruction::Ping), out);
  w.finish();
}

void encode_read(std::uint8_t id, std::uint16_t address, std::uint16_t length,
                 std::vector<std::uint8_t>& out) {
  PacketWriter w(id, code(Instruction::Read), out);
  w.put_u16(address);
  w.put_u16(length);
  w.finish();
}

bool encode_write(std::uint8_t id, std::uint16_t address, std::span<const std::uint8_t> data,
                  std::vector<std::uint8_t>& out) {
  if (!may_fit(2 + data.size())) return false;
  PacketWriter w(id, code(Instruction::Write), out);
  w.put_u16(address);
  w.put(data);
  return w.finish();
}

void encode_reboot(std::uint8_t id, std::vector<std::uint8_t>& out) {
  PacketWriter w(id, code(Instruction::Reboot), out);
  w.finish();
}

bool encode_sync_read(std::uint16_t address, std::uint16_t length,
                      std::span<const std::uint8_t> ids, std::vector<std::uint8_t>& out) {
  return encode_group_read(Instruction::SyncRead, address, length, ids, out);
}

bool encode_fast_sync_read(std::uint16_t address, std::uint16_t length,
                           std::span<const std::uint8_t> ids, std::vector<std::uint8_t>& out) {
  return encode_group_read(Instruction::FastSyncRead, address, length, ids, out);
}

bool encode_sync_write(std::uint16_t address, std::uint16_t length,
                       std::span<const std::uint8_t> ids, std::span<const std::uint8_t> data,
                       std::vector<std::uint8_t>& out) {
  if (data.size() != ids.size() * length) return false;
  if (!may_fit(4 + ids.size() + data.size())) return false;
  PacketWriter w(kBroadcastId, code(Instruction::SyncWrite), out);
  w.put_u16(address);
  w.put_u16(length);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    w.put(ids[i]);
    w.put(data.subspan(i * length, length));
  }
  return w.finish();
}

bool encode_bulk_read(std::span<const BulkReadEntry> entries, std::vector<std::uint8_t>& out) {
  return encode_bulk(Instruction::BulkRead, entries, out);
}

bool encode_fast_bulk_read(std::span<const BulkReadEntry> entries, std::vector<std::uint8_t>& out) {
  return encode_bulk(Instruction::FastBulkRead, entries, out);
}

bool encode_status(std::uint8_t id, std::uint8_t error, std::span<const std::uint8_t> params,
                   std::vector<std::uint8_t>& out) {
  if (!may_fit(1 + params.size())) return false;
  PacketWriter w(id, code(Instruction::Status), out);
  w.put(error);
  w.put(params);
  return w.finish();
}

bool encode_fast_sync_status(std::span<const FastStatusBlock> blocks,
                             std::vector<std::uint8_t>& out) {
  if (blocks.empty()) return false;
  std::size_t blocks_bytes = 0;
  for (const FastStatusBlock& b : blocks) blocks_bytes += b.data.size() + 4;
  // LEN = instruction + blocks; the last block's CRC doubles as the packet CRC.
  if (kPrefixBytes + 1 + blocks_bytes > kMaxPacketBytes) return false;
  const auto len = static_cast<std::uint16_t>(1 + blocks_bytes);

  const std::size_t start = out.size();
  out.insert(out.end(), kHeader.begin(), kHeader.end());
  out.push_back(kBroadcastId);
  out.push_back(low(len));
  out.push_back(high(len));
  out.push_back(code(Instruction::Status));
  std::uint16_t crc = 0;
  std::size_t crc_from = start;
  for (const FastStatusBlock& b : blocks) {
    out.push_back(b.error);
    out.push_back(b.id);
    out.insert(out.end(), b.data.begin(), b.data.end());
    crc = crc16(std::span<const std::uint8_t>(out).subspan(crc_from), crc);
    crc_from = out.size();
    const std::uint16_t sent = b.crc_ok ? crc : static_cast<std::uint16_t>(~crc);
    out.push_back(low(sent));
    out.push_back(high(sent));
  }
  return true;
}

bool split_fast_status(const PacketView& packet, std::size_t data_length,
                       std::vector<FastStatusBlock>& out) {
  if (data_length > kMaxPacketBytes) {
    out.clear();
    return false;
  }
  const std::size_t block = data_length + 4;
  const std::size_t blocks_bytes = packet.body.size() + 2;
  if (blocks_bytes % block != 0) {
    out.clear();
    return false;
  }
  return split_blocks(
      packet, blocks_bytes / block, [data_length](std::size_t) { return data_length; }, out);
}

bool split_fast_status(const PacketView& packet, std::span<const std::uint16_t> data_lengths,
                       std::vector<FastStatusBlock>& out) {
  return split_blocks(
      packet, data_lengths.size(),
      [data_lengths](std::size_t i) { return static_cast<std::size_t>(data_lengths[i]); }, out);
}

std::uint16_t decode_u16(std::span<const std::uint8_t> bytes, std::size_t offset) {
  assert(offset + 2 <= bytes.size());
  return static_cast<std::uint16_t>(bytes[offset] | (bytes[offset + 1] << 8));
}

std::uint32_t decode_u32(std::span<const std::uint8_t> bytes, std::size_t offset) {
  assert(offset + 4 <= bytes.size());
  return static_cast<std::uint32_t>(bytes[offset]) |
         (static_cast<std::uint32_t>(bytes[offset + 1]) << 8) |
         (static_cast<std::uint32_t>(bytes[offset + 2]) << 16) |
         (static_cast<std::uint32_t>(bytes[offset + 3]) << 24);
}

std::int16_t decode_i16(std::span<const std::uint8_t> bytes, std::size_t offset) {
  return static_cast<std::int16_t>(decode_u16(bytes, offset));
}

std::int32_t decode_i32(std::span<const std::uint8_t> bytes, std::size_t offset) {
  return static_cast<std::int32_t>(decode_u32(bytes, offset));
}

void append_u16(std::uint16_t value, std::vector<std::uint8_t>& out) {
  out.push_back(low(value));
  out.push_back(high(value));
}

void append_u32(std::uint32_t value, std::vector<std::uint8_t>& out) {
  for (int shift = 0; shift < 32; shift += 8) {
    out.push_back(static_cast<std::uint8_t>((value >> shift) & 0xFF));
  }
}

void append_i32(std::int32_t value, std::vector<std::uint8_t>& out) {
  append_u32(static_cast<std::uint32_t>(value), out);
}

std::string_view status_error_name(StatusError error) {
  switch (error) {
    case StatusError::None:
      return "ok";
    case StatusError::ResultFail:
      return "result fail";
    case StatusError::Instruction:
      return "instruction error";
    case StatusError::Crc:
      return "crc error";
    case StatusError::DataRange:
      return "data range error";
    case StatusError::DataLength:
      return "data length error";
    case StatusError::DataLimit:
      return "data limit error";
    case StatusError::Access:
      return "access error";
  }
  return "unknown error";
}

std::string describe_status_error(std::uint8_t error) {
  const StatusError number = status_error(error);
  if (!has_alert(error)) return std::string(status_error_name(number));
  std::string text = "alert";
  if (number != StatusError::None) {
    text += ", ";
    text += status_error_name(number);
  }
  return text;
}

std::string_view hardware_error_name(HardwareError bit) {
  switch (bit) {
    case HardwareError::InputVoltage:
      return "input voltage";
    case HardwareError::Overheating:
      return "overheating";
    case HardwareError::Encoder:
      return "encoder";
    case HardwareError::ElectricalShock:
      return "electrical shock";
    case HardwareError::Overload:
      return "overload";
  }
  return "unknown";
}

std::string describe_hardware_error(std::uint8_t status) {
  if (status == 0) return "none";
  std::string text;
  for (int bit = 0; bit < 8; ++bit) {
    const auto mask = static_cast<std::uint8_t>(1u << bit);
    if ((status & mask) == 0) continue;
    if (!text.empty()) text += ", ";
    const auto named = static_cast<HardwareError>(mask);
    if (std::find(kHardwareErrors.begin(), kHardwareErrors.end(), named) != kHardwareErrors.end()) {
      text += hardware_error_name(named);
    } else {
      text += "bit " + std::to_string(bit);
    }
  }
  return text;
}

}  // namespace snake::dxl2
