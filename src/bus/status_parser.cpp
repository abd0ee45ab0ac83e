// The streaming parser of status packets: resynchronises byte by byte, never blocks (pure).
#include "snake/bus/status_parser.hpp"

#include <algorithm>
#include <cstring>

namespace snake::dxl2 {

// Twice the largest packet: a compaction then moves less than one packet and frees more than one,
// so copying stays linear in the bytes fed however they are chunked.
StatusParser::StatusParser(Accept accept)
    : accept_(accept), buffer_(2 * kMaxPacketBytes), body_(kMaxPacketBytes) {}

std::size_t StatusParser::push(std::span<const std::uint8_t> bytes) {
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

std::optional<PacketView> StatusParser::next() {
  for (;;) {
    const std::size_t n = end_ - begin_;
    const std::uint8_t* p = buffer_.data() + begin_;
    if (!std::equal(p, p + std::min(n, kHeader.size()), kHeader.begin())) {
      discard(1);
      continue;
    }
    if (n <= 4) return std::nullopt;
    const std::uint8_t id = p[4];
    if (id > kMaxServoId && id != kBroadcastId) {
      discard(1);
      continue;
    }
    if (n < kPrefixBytes) return std::nullopt;
    const std::size_t len = decode_u16({p, n}, 5);
    // Rejected before waiting for the bytes: a corrupted LEN must not stall the parser for up to
    // 64 KiB of input.
    if (len < 3 || kPrefixBytes + len > kMaxPacketBytes) {
      ++stats_.bad_lengths;
      discard(1);
      continue;
    }
    const std::size_t total = kPrefixBytes + len;
    if (n < total) return std::nullopt;
    const std::span<const std::uint8_t> raw(p, total);
    if (crc16(raw.first(total - 2)) != decode_u16(raw, total - 2)) {
      ++stats_.crc_errors;
      discard(1);
      continue;
    }
    const auto instruction = static_cast<Instruction>(p[7]);
    const bool status = instruction == Instruction::Status;
    if (status && len < 4) {
      ++stats_.bad_lengths;
      discard(1);
      continue;
    }

    begin_ += total;
    stats_.packet_bytes += total;
    // Rewinding an empty buffer costs nothing and leaves `raw` intact until the next push().
    if (begin_ == end_) begin_ = end_ = 0;
    if (!accepts(status)) {
      ++stats_.skipped_packets;
      continue;
    }

    PacketView view;
    view.id = id;
    view.instruction = instruction;
    view.raw = raw;
    const std::span<const std::uint8_t> sent = raw.subspan(kPrefixBytes + 1, len - 3);
    if (status && id == kBroadcastId) {
      view.body = sent;  // FAST replies are not stuffed
    } else {
      view.body = std::span<const std::uint8_t>(body_.data(),
                                                unstuff(sent, std::span<std::uint8_t>(body_)));
    }
    ++stats_.packets;
    return view;
  }
}

void StatusParser::reset() {
  discard(end_ - begin_);
  begin_ = end_ = 0;
}

void StatusParser::discard(std::size_t count) {
  begin_ += count;
  stats_.garbage_bytes += count;
}

bool StatusParser::accepts(bool status) const {
  switch (accept_) {
    case Accept::Status:
      return status;
    case Accept::Instructions:
      return !status;
    case Accept::All:
      return true;
  }
  return false;
}

}  // namespace snake::dxl2
