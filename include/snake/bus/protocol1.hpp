#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

/// Dynamixel Protocol 1.0 codec (AX-12A, AX-18A, MX series in 1.0): packet layout, checksum,
/// instruction and status encoders and a streaming packet parser. Pure: no I/O, no threads, no
/// clock, never throws; encoders append to a caller-owned buffer.
///
/// Packet: `FF FF | ID | LEN | INST or ERR | params | CHK`, LEN = params + 2,
/// CHK = ~(ID + LEN + INST + sum(params)) & 0xFF. No byte stuffing; multi-byte fields are
/// little-endian. Instruction and status packets have the same layout (the byte after LEN is
/// the instruction in one, the error byte in the other).
namespace snake::dxl1 {

inline constexpr std::array<std::uint8_t, 2> kHeader{0xFF, 0xFF};
/// Header, id, LEN, instruction or error, checksum: a packet without parameters.
inline constexpr std::size_t kOverheadBytes = 6;
/// LEN is one byte: at most 253 parameters.
inline constexpr std::size_t kMaxParams = 253;
inline constexpr std::size_t kMaxPacketBytes = kOverheadBytes + kMaxParams;
inline constexpr std::uint8_t kBroadcastId = 0xFE;
inline constexpr std::uint8_t kMaxServoId = 253;

/// Instruction byte of an instruction packet.
enum class Instruction : std::uint8_t {
  Ping = 0x01,
  Read = 0x02,
  Write = 0x03,
  RegWrite = 0x04,
  Action = 0x05,
  Reset = 0x06,
  SyncWrite = 0x83,
  BulkRead = 0x92,  ///< MX series only (not AX)
};

/// Short upper-case name ("PING", "BULK_READ"), or "UNKNOWN".
std::string_view instruction_name(Instruction instruction);

// ---- Status error byte --------------------------------------------------------------------------

/// Bits of a status packet's error byte. Input voltage, overheating and overload are the servo's
/// state (reported in every status while they last); the others say what was wrong with the
/// request just answered.
namespace error_bit {
inline constexpr std::uint8_t kInputVoltage = 1u << 0;
inline constexpr std::uint8_t kAngleLimit = 1u << 1;
inline constexpr std::uint8_t kOverheating = 1u << 2;
inline constexpr std::uint8_t kRange = 1u << 3;
inline constexpr std::uint8_t kChecksum = 1u << 4;
inline constexpr std::uint8_t kOverload = 1u << 5;
inline constexpr std::uint8_t kInstruction = 1u << 6;
/// The servo's own hardware state (what ServoFeedback::hardware_error holds; the same bit
/// positions as the X-series Hardware Error Status).
inline constexpr std::uint8_t kHardware = kInputVoltage | kOverheating | kOverload;
/// What the request did wrong.
inline constexpr std::uint8_t kRequest = kAngleLimit | kRange | kChecksum | kInstruction;
}  // namespace error_bit

/// The e-manual's name of error bit `bit` (0..6): "input voltage", "angle limit",
/// "overheating", "range", "checksum", "overload", "instruction"; "" for bit 7 and beyond.
std::string_view error_bit_name(int bit);
/// Every set bit's name, comma-separated ("overheating, overload"), or "none".
std::string describe_error(std::uint8_t error);

// ---- Checksum and fields
// --------------------------------------------------------------------------

/// ~(sum of `bytes`) & 0xFF, over every byte from the id to the last parameter.
std::uint8_t checksum(std::span<const std::uint8_t> bytes);

std::uint16_t decode_u16(std::span<const std::uint8_t> bytes, std::size_t offset);
/// A sign-magnitude value of Present Speed or Present Load: bits 0..9 the magnitude, bit 10 the
/// direction (set: clockwise, returned negative).
int decode_signed10(std::uint16_t raw);

// ---- Encoders
// ----------------------------------------------------------------------------------------

/// Appends one packet (the byte after LEN is `instruction_or_error`); false, nothing appended,
/// when `params` has more than kMaxParams bytes or `id` is 0xFF.
bool encode_packet(std::uint8_t id, std::uint8_t instruction_or_error,
                   std::span<const std::uint8_t> params, std::vector<std::uint8_t>& out);
void encode_ping(std::uint8_t id, std::vector<std::uint8_t>& out);
void encode_read(std::uint8_t id, std::uint8_t address, std::uint8_t length,
                 std::vector<std::uint8_t>& out);
bool encode_write(std::uint8_t id, std::uint8_t address, std::span<const std::uint8_t> data,
                  std::vector<std::uint8_t>& out);
/// SYNC_WRITE to the broadcast id: `data` holds `length` bytes per id, in the order of `ids`.
/// False (nothing appended) when the sizes do not match or the packet would be too long.
bool encode_sync_write(std::uint8_t address, std::uint8_t length, std::span<const std::uint8_t> ids,
                       std::span<const std::uint8_t> data, std::vector<std::uint8_t>& out);

/// One servo's part of a BULK_READ.
struct BulkReadEntry {
  std::uint8_t id = 0;
  std::uint8_t address = 0;
  std::uint8_t length = 0;
};
/// BULK_READ (MX only) to the broadcast id: `00`, then length, id, address per entry. The servos
/// answer in the listed order, each after hearing the previous one's status.
bool encode_bulk_read(std::span<const BulkReadEntry> entries, std::vector<std::uint8_t>& out);
/// A status packet (the servo's side: the simulator and the emulator).
bool encode_status(std::uint8_t id, std::uint8_t error, std::span<const std::uint8_t> params,
                   std::vector<std::uint8_t>& out);

// ---- Parser
// --------------------------------------------------------------------------------------------

/// One complete packet with a good checksum. `raw` and `params` point into the parser's buffer:
/// valid until the parser is next called.
struct PacketView {
  std::uint8_t id = 0;
  /// The instruction (an instruction packet) or the error byte (a status packet).
  std::uint8_t code = 0;
  std::span<const std::uint8_t> raw;     ///< header to checksum
  std::span<const std::uint8_t> params;  ///< the parameters (status: the data read)

  std::uint8_t error() const { return code; }
  Instruction instruction() const { return static_cast<Instruction>(code); }
};

/// What a PacketParser has seen. At every moment
/// bytes_in == packet_bytes + garbage_bytes + buffered().
struct ParserStats {
  std::uint64_t bytes_in = 0;
  std::uint64_t packets = 0;
  std::uint64_t packet_bytes = 0;
  std::uint64_t garbage_bytes = 0;  ///< dropped while resynchronising, or by reset()
  std::uint64_t checksum_errors = 0;
  std::uint64_t bad_lengths = 0;  ///< LEN below 2
};

/// Streaming Protocol 1.0 parser: feed it bytes in any chunks and it hands out every complete
/// packet whose checksum matches. Resynchronises byte by byte: a wrong header, an id of 0xFF
/// (an extra FF before the header), a LEN below 2 or a bad checksum drops only the first byte,
/// so a good packet right after a damaged one is still found. Bounded and allocation-free after
/// construction; never reads past its buffer. A packet incomplete when the line goes quiet stays
/// buffered: call reset() after a timeout. Instruction and status packets look alike: the caller
/// knows which side of the bus it is on.
class PacketParser {
 public:
  PacketParser();

  /// Takes all of `bytes` and calls on_packet(const PacketView&) for each packet completed.
  template <typename OnPacket>
  void feed(std::span<const std::uint8_t> bytes, OnPacket&& on_packet) {
    while (!bytes.empty()) {
      bytes = bytes.subspan(push(bytes));
      while (const std::optional<PacketView> packet = next()) on_packet(*packet);
    }
  }
  /// Copies as many of `bytes` as fit and returns how many; 0 only when the buffer is full.
  std::size_t push(std::span<const std::uint8_t> bytes);
  /// The next complete packet, or nothing when more bytes are needed.
  std::optional<PacketView> next();
  /// Drops a partly received packet (counted as garbage).
  void reset();
  std::size_t buffered() const { return end_ - begin_; }
  const ParserStats& stats() const { return stats_; }

 private:
  void discard(std::size_t count);

  ParserStats stats_;
  std::vector<std::uint8_t> buffer_;
  std::size_t begin_ = 0;
  std::size_t end_ = 0;
};

}  // namespace snake::dxl1
