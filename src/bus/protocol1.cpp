// The Dynamixel Protocol 1.0 codec and streaming packet parser (pure: no I/O, no clock).
#include "snake/bus/protocol1.hpp"

#include <algorithm>
#include <cstring>

namespace snake::dxl1 {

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
    case Instruction::Reset:
      return "RESET";
    case Instruction::SyncWrite:
      return "SYNC_WRITE";
    case Instruction::BulkRead:
      return "BULK_READ";
  }
  return "UNKNOWN";
}

std::string_view error_bit_name(int bit) {
  static constexpr std::array<std::string_view, 7> kNames{
      "input voltage", "angle limit", "overheating", "range",
      "checksum",      "overload",    "instruction"};
  return bit >= 0 && bit < static_cast<int>(kNames.size()) ? kNames[static_cast<std::size_t>(bit)]
                                                           : std::string_view{};
}

std::string describe_error(std::uint8_t error) {
  std::string out;
  for (int bit = 0; bit < 7; ++bit) {
    if ((error & (1u << bit)) == 0) continue;
    if (!out.empty()) out += ", ";
    out += error_bit_name(bit);
  }
  return out.empty() ? "none" : out;
}

std::uint8_t checksum(std::span<const std::uint8_t> bytes) {
  unsigned sum = 0;
  for (std::uint8_t b : bytes) sum += b;
  return static_cast<std::uint8_t>(~sum & 0xFFu);
}

std::uint16_t decode_u16(std::span<const std::uint8_t> bytes, std::size_t offset) {
  if (offset + 2 > bytes.size()) return 0;
  return static_cast<std::uint16_t>(bytes[offset] | (bytes[offset + 1] << 8));
}

int decode_signed10(std::uint16_t raw) {
  const int magnitude = raw & 0x3FF;
  return (raw & 0x400) != 0 ? -magnitude : magnitude;
}

bool encode_packet(std::uint8_t id, std::uint8_t instruction_or_error,
                   std::span<const std::uint8_t> params, std::vector<std::uint8_t>& out) {
  if (params.size() > kMaxParams || id == 0xFF) return false;
  const std::size_t start = out.size();
  out.push_back(kHeader[0]);
  out.push_back(kHeader[1]);
  out.push_back(id);
  out.push_back(static_cast<std::uint8_t>(params.size() + 2));
  out.push_back(instruction_or_error);
  out.insert(out.end(), params.begin(), params.end());
  out.push_back(checksum(std::span<const std::uint8_t>(out).subspan(start + 2)));
  return true;
}

void encode_ping(std::uint8_t id, std::vector<std::uint8_t>& out) {
  encode_packet(id, static_cast<std::uint8_t>(Instruction::Ping), {}, out);
}

void encode_read(std::uint8_t id, std::uint8_t address, std::uint8_t length,
                 std::vector<std::uint8_t>& out) {
  const std::array<std::uint8_t, 2> params{address, length};
  encode_packet(id, static_cast<std::uint8_t>(Instruction::Read), params, out);
}

bool encode_write(std::uint8_t id, std::uint8_t address, std::span<const std::uint8_t> data,
                  std::vector<std::uint8_t>& out) {
  if (data.size() + 1 > kMaxParams) return false;
  std::array<std::uint8_t, kMaxParams> params{};
  params[0] = address;
  std::copy(data.begin(), data.end(), params.begin() + 1);
  return encode_packet(id, static_cast<std::uint8_t>(Instruction::Write),
                       std::span<const std::uint8_t>(params.data(), data.size() + 1), out);
}

bool encode_sync_write(std::uint8_t address, std::uint8_t length, std::span<const std::uint8_t> ids,
                       std::span<const std::uint8_t> data, std::vector<std::uint8_t>& out) {
  const std::size_t params = 2 + ids.size() * (1u + length);
  if (length == 0 || data.size() != ids.size() * length || params > kMaxParams) return false;
  const std::size_t start = out.size();
  out.push_back(kHeader[0]);
  out.push_back(kHeader[1]);
  out.push_back(kBroadcastId);
  out.push_back(static_cast<std::uint8_t>(params + 2));
  out.push_back(static_cast<std::uint8_t>(Instruction::SyncWrite));
  out.push_back(address);
  out.push_back(length);
  for (std::size_t n = 0; n < ids.size(); ++n) {
    out.push_back(ids[n]);
    const auto first = data.begin() + static_cast<std::ptrdiff_t>(n * length);
    out.insert(out.end(), first, first + length);
  }
  out.push_back(checksum(std::span<const std::uint8_t>(out).subspan(start + 2)));
  return true;
}

bool encode_bulk_read(std::span<const BulkReadEntry> entries, std::vector<std::uint8_t>& out) {
  const std::size_t params = 1 + 3 * entries.size();
  if (entries.empty() || params > kMaxParams) return false;
  const std::size_t start = out.size();
  out.push_back(kHeader[0]);
  out.push_back(kHeader[1]);
  out.push_back(kBroadcastId);
  out.push_back(static_cast<std::uint8_t>(params + 2));
  out.push_back(static_cast<std::uint8_t>(Instruction::BulkRead));
  out.push_back(0x00);
  for (const BulkReadEntry& e : entries) {
    out.push_back(e.length);
    out.push_back(e.id);
    out.push_back(e.address);
  }
  out.push_back(checksum(std::span<const std::uint8_t>(out).subspan(start + 2)));
  return true;
}

bool encode_status(std::uint8_t id, std::uint8_t error, std::span<const std::uint8_t> params,
                   std::vector<std::uint8_t>& out) {
  return encode_packet(id, error, params, out);
}

// Twice the largest packet: a compaction moves less than one packet and frees more than one.
PacketParser::PacketParser() : buffer_(2 * kMaxPacketBytes) {}

std::size_t PacketParser::push(std::span<const std::uint8_t> bytes) {
  if (end_ == buffer_.size() && begin_ > 0) {
    std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
  }
  const std::size_t n = std::min(bytes.size(), buffer_.size() - end_);
  if (n > 0) std::memcpy(buffer_.data() + end_, bytes.data(), n);
  end_ += n;
  stats_.bytes_in += n;
  return n;
}

std::optional<PacketView> PacketParser::next() {
  for (;;) {
    const std::size_t n = end_ - begin_;
    if (n == 0) return std::nullopt;
    const std::uint8_t* p = buffer_.data() + begin_;
    if (p[0] != kHeader[0] || (n >= 2 && p[1] != kHeader[1])) {
      discard(1);
      continue;
    }
    if (n < 4) return std::nullopt;
    // FF FF FF: the first FF is noise before a header (no servo has id 0xFF).
    if (p[2] == 0xFF) {
      discard(1);
      continue;
    }
    const std::size_t len = p[3];
    if (len < 2) {
      ++stats_.bad_lengths;
      discard(1);
      continue;
    }
    // LEN is one byte, so a packet always fits the buffer: no corrupted LEN can stall the parser
    // for more than 259 bytes.
    const std::size_t total = 4 + len;
    if (n < total) return std::nullopt;
    const std::span<const std::uint8_t> raw(p, total);
    if (checksum(raw.subspan(2, total - 3)) != raw[total - 1]) {
      ++stats_.checksum_errors;
      discard(1);
      continue;
    }
    begin_ += total;
    stats_.packet_bytes += total;
    ++stats_.packets;
    PacketView view;
    view.id = p[2];
    view.code = p[4];
    view.raw = raw;
    view.params = raw.subspan(5, len - 2);
    // Rewinding an empty buffer leaves `raw` intact until the next push().
    if (begin_ == end_) begin_ = end_ = 0;
    return view;
  }
}

void PacketParser::reset() {
  discard(end_ - begin_);
  begin_ = end_ = 0;
}

void PacketParser::discard(std::size_t count) {
  begin_ += count;
  stats_.garbage_bytes += count;
}

}  // namespace snake::dxl1
