#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "snake/bus/protocol.hpp"

namespace snake::dxl2 {

/// Which packets a StatusParser hands out. Good packets of the other kind are skipped whole (so a
/// half-duplex echo of the console's own request is not mistaken for garbage).
enum class Accept : std::uint8_t {
  Status,        ///< replies from servos: the console's side of the bus
  Instructions,  ///< requests from a controller: the servo emulator's side
  All,
};

/// What a StatusParser has seen since it was made. At every moment
/// bytes_in == packet_bytes + garbage_bytes + buffered().
struct ParserStats {
  std::uint64_t bytes_in = 0;         ///< every byte fed
  std::uint64_t packets = 0;          ///< packets handed out
  std::uint64_t skipped_packets = 0;  ///< good packets of the kind not accepted
  std::uint64_t packet_bytes = 0;     ///< bytes of the handed-out and the skipped packets
  std::uint64_t garbage_bytes = 0;    ///< bytes dropped while resynchronising, or by reset()
  std::uint64_t crc_errors = 0;       ///< complete candidates whose CRC did not match
  std::uint64_t bad_lengths = 0;      ///< candidates with LEN too small or beyond kMaxPacketBytes
};

/// Streaming Protocol 2.0 packet parser: feed it bytes in whatever chunks the transport delivers
/// and it hands out every complete packet whose CRC matches, unstuffed.
///
/// Resynchronisation is byte by byte: anything that cannot start a packet (a wrong header, an id
/// of 0xFD or 0xFF, a LEN below 3 or beyond kMaxPacketBytes, a bad CRC, a status packet without
/// its error byte) drops only its first byte and scanning resumes at the next, so a good packet
/// right after a damaged one is still found. Despite its name it parses instruction packets too
/// (see Accept), which is what the servo emulator needs.
///
/// Bounded and allocation-free after construction (2 * kMaxPacketBytes of buffer plus
/// kMaxPacketBytes for unstuffing); never throws, never blocks. A packet still incomplete when
/// the line goes quiet stays buffered until more bytes arrive: call reset() after a timeout.
/// Not thread-safe: one thread feeds it.
class StatusParser {
 public:
  explicit StatusParser(Accept accept = Accept::Status);

  /// Takes all of `bytes` and calls on_packet(const PacketView&) for each packet completed, in
  /// order. The view is valid during the call only; on_packet must not call into this parser.
  template <typename OnPacket>
  void feed(std::span<const std::uint8_t> bytes, OnPacket&& on_packet) {
    while (!bytes.empty()) {
      bytes = bytes.subspan(push(bytes));
      while (const std::optional<PacketView> packet = next()) on_packet(*packet);
    }
  }

  /// Low-level half of feed(): copies as many of `bytes` as fit into the buffer and returns how
  /// many that was. It is 0 only when the buffer is full; next() until it returns nothing always
  /// makes room.
  std::size_t push(std::span<const std::uint8_t> bytes);

  /// The next complete packet among the buffered bytes, or nothing when more bytes are needed.
  /// The view is valid until the next call to push(), next(), feed() or reset().
  std::optional<PacketView> next();

  /// Drops a partly received packet (counted as garbage), e.g. after a reply timeout.
  void reset();

  /// Bytes held for an incomplete packet; below kMaxPacketBytes whenever next() has returned
  /// nothing.
  std::size_t buffered() const { return end_ - begin_; }
  const ParserStats& stats() const { return stats_; }
  Accept accept() const { return accept_; }

 private:
  void discard(std::size_t count);
  bool accepts(bool status) const;

  Accept accept_;
  ParserStats stats_;
  std::vector<std::uint8_t> buffer_;  // bytes [begin_, end_) are a candidate packet's start
  std::vector<std::uint8_t> body_;    // the unstuffed body of the packet last handed out
  std::size_t begin_ = 0;
  std::size_t end_ = 0;
};

}  // namespace snake::dxl2
