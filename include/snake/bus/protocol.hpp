#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "snake/model/servo_model.hpp"

/// Dynamixel Protocol 2.0 codec: packet layout, CRC, byte stuffing, instruction and status
/// encoders, and decoders for the fields inside a status packet. Pure: no I/O, no threads, no
/// clock, never throws. Every function may be called from any thread; encoders append to a
/// caller-owned buffer, so a control loop that reuses its buffers allocates nothing after warm-up.
///
/// The namespace names the protocol version, so a Protocol 1.0 codec (AX-12A) can sit beside it.
namespace snake::dxl2 {

// ---- Packet layout -------------------------------------------------------------------------

/// Every packet starts with these four bytes (the fourth is "reserved", always 0).
inline constexpr std::array<std::uint8_t, 4> kHeader{0xFF, 0xFF, 0xFD, 0x00};
/// Bytes before the instruction: header, id, LEN (2).
inline constexpr std::size_t kPrefixBytes = 7;
/// The smallest packet: prefix, instruction, CRC (2).
inline constexpr std::size_t kMinPacketBytes = kPrefixBytes + 3;
/// The largest packet this codec writes or accepts, header to CRC. The vendor SDK's limit too; a
/// 16-servo bus never comes near it (the largest FAST_SYNC_READ reply for 16 servos is ~410 bytes).
inline constexpr std::size_t kMaxPacketBytes = 1024;

inline constexpr std::uint8_t kBroadcastId = 0xFE;
inline constexpr std::uint8_t kMaxServoId = 252;

/// Instruction byte of a packet. A packet's byte may hold a value not listed here.
enum class Instruction : std::uint8_t {
  Ping = 0x01,
  Read = 0x02,
  Write = 0x03,
  RegWrite = 0x04,
  Action = 0x05,
  FactoryReset = 0x06,
  Reboot = 0x08,
  Status = 0x55,  ///< a reply from a servo
  SyncRead = 0x82,
  SyncWrite = 0x83,
  FastSyncRead = 0x8A,
  BulkRead = 0x92,
  BulkWrite = 0x93,
  FastBulkRead = 0x9A,
};

/// Short upper-case name ("PING", "SYNC_WRITE"), or "UNKNOWN".
std::string_view instruction_name(Instruction instruction);

// ---- X-series control table ------------------------------------------------------------------

/// One control-table item: where it is and how many bytes it takes (the model table's type).
using ControlItem = snake::ControlItem;

/// The X-series items the console uses, by name: views of the one servo-model table
/// (snake/model/servo_model.hpp), so the codec, the bus, the simulator and the emulator cannot
/// disagree on an address. EEPROM items (below kRamStart) are writable only with torque off.
namespace xseries {
inline constexpr const ControlTable& kTable = kXSeriesControlTable;
inline constexpr std::uint16_t kRamStart = kTable.ram_start;

inline constexpr ControlItem kModelNumber = kTable.model_number;
inline constexpr ControlItem kFirmwareVersion = kTable.firmware_version;
inline constexpr ControlItem kId = kTable.id;
inline constexpr ControlItem kBaudRate = kTable.baud_rate;
inline constexpr ControlItem kReturnDelayTime = kTable.return_delay_time;  ///< 2 us units
inline constexpr ControlItem kDriveMode = kTable.drive_mode;
inline constexpr ControlItem kOperatingMode = kTable.operating_mode;
inline constexpr ControlItem kTemperatureLimit = kTable.temperature_limit;
inline constexpr ControlItem kMaxVoltageLimit = kTable.max_voltage_limit;
inline constexpr ControlItem kMinVoltageLimit = kTable.min_voltage_limit;
inline constexpr ControlItem kCurrentLimit = kTable.current_limit;  ///< with a current sensor
inline constexpr ControlItem kVelocityLimit = kTable.velocity_limit;
inline constexpr ControlItem kMaxPositionLimit = kTable.max_position_limit;
inline constexpr ControlItem kMinPositionLimit = kTable.min_position_limit;
inline constexpr ControlItem kShutdown = kTable.shutdown;
inline constexpr ControlItem kTorqueEnable = kTable.torque_enable;
inline constexpr ControlItem kLed = kTable.led;
inline constexpr ControlItem kStatusReturnLevel = kTable.status_return_level;
inline constexpr ControlItem kHardwareErrorStatus = kTable.hardware_error_status;
inline constexpr ControlItem kBusWatchdog = kTable.bus_watchdog;  ///< 20 ms units
inline constexpr ControlItem kProfileAcceleration = kTable.profile_acceleration;
inline constexpr ControlItem kProfileVelocity = kTable.profile_velocity;
inline constexpr ControlItem kGoalPosition = kTable.goal_position;  ///< ticks, 4096 per turn
inline constexpr ControlItem kMoving = kTable.moving;
inline constexpr ControlItem kMovingStatus = kTable.moving_status;
/// Signed; Present Load on models without a current sensor (XL430).
inline constexpr ControlItem kPresentCurrent = kTable.present_current;
inline constexpr ControlItem kPresentVelocity = kTable.present_velocity;
inline constexpr ControlItem kPresentPosition = kTable.present_position;
inline constexpr ControlItem kPresentInputVoltage = kTable.present_input_voltage;  ///< 0.1 V
inline constexpr ControlItem kPresentTemperature = kTable.present_temperature;     ///< deg C
inline constexpr ControlItem kIndirectAddress1 = kTable.indirect_address_1;
inline constexpr ControlItem kIndirectData1 = kTable.indirect_data_1;
}  // namespace xseries

// ---- CRC and byte stuffing ---------------------------------------------------------------------

/// CRC-16/BUYPASS (poly 0x8005, no reflection, no final XOR), table-driven. Pass a previous
/// result as `init` to continue over more bytes: crc16(b, crc16(a)) == crc16(a followed by b).
std::uint16_t crc16(std::span<const std::uint8_t> bytes, std::uint16_t init = 0);

/// Appends `bytes` to `out` with an FD inserted after every FF FF FD, so the header can never
/// appear inside a packet. Applied from the instruction byte onward.
void stuff(std::span<const std::uint8_t> bytes, std::vector<std::uint8_t>& out);

/// Appends `stuffed` to `out` with the stuffing removed (the exact inverse of stuff()). An FF FF
/// FD not followed by the stuffing FD is kept as it is.
void unstuff(std::span<const std::uint8_t> stuffed, std::vector<std::uint8_t>& out);

/// As above into a fixed buffer: writes at most out.size() bytes (never more than
/// stuffed.size()) and returns how many it wrote.
std::size_t unstuff(std::span<const std::uint8_t> stuffed, std::span<std::uint8_t> out);

// ---- Instruction encoders ----------------------------------------------------------------------
//
// Each appends one complete packet to `out` (existing contents are kept) and never clears it.
// Ids are not checked: the caller's robot model decides which ids exist. Those returning bool
// return false, and append nothing, when the arguments are inconsistent or the packet would be
// longer than kMaxPacketBytes.

/// One entry of a BULK_READ: read `length` bytes at `address` from servo `id`.
struct BulkReadEntry {
  std::uint8_t id = 0;
  std::uint16_t address = 0;
  std::uint16_t length = 0;
};

/// Any instruction with raw (unstuffed) parameters; the specific encoders below are built on it.
[[nodiscard]] bool encode_instruction(std::uint8_t id, Instruction instruction,
                                      std::span<const std::uint8_t> params,
                                      std::vector<std::uint8_t>& out);

void encode_ping(std::uint8_t id, std::vector<std::uint8_t>& out);
void encode_read(std::uint8_t id, std::uint16_t address, std::uint16_t length,
                 std::vector<std::uint8_t>& out);
[[nodiscard]] bool encode_write(std::uint8_t id, std::uint16_t address,
                                std::span<const std::uint8_t> data, std::vector<std::uint8_t>& out);
void encode_reboot(std::uint8_t id, std::vector<std::uint8_t>& out);

/// SYNC_READ to broadcast: each listed servo replies with its own status packet, in list order.
[[nodiscard]] bool encode_sync_read(std::uint16_t address, std::uint16_t length,
                                    std::span<const std::uint8_t> ids,
                                    std::vector<std::uint8_t>& out);
/// FAST_SYNC_READ: as SYNC_READ, but the servos answer together in one packet from id 0xFE.
[[nodiscard]] bool encode_fast_sync_read(std::uint16_t address, std::uint16_t length,
                                         std::span<const std::uint8_t> ids,
                                         std::vector<std::uint8_t>& out);
/// SYNC_WRITE: `data` holds `length` bytes per id, in the order of `ids` (so its size must be
/// ids.size() * length).
[[nodiscard]] bool encode_sync_write(std::uint16_t address, std::uint16_t length,
                                     std::span<const std::uint8_t> ids,
                                     std::span<const std::uint8_t> data,
                                     std::vector<std::uint8_t>& out);
[[nodiscard]] bool encode_bulk_read(std::span<const BulkReadEntry> entries,
                                    std::vector<std::uint8_t>& out);
[[nodiscard]] bool encode_fast_bulk_read(std::span<const BulkReadEntry> entries,
                                         std::vector<std::uint8_t>& out);

// ---- Status encoders (what a servo sends; used by the emulator)
// ----------------------------------

/// A status packet: instruction 0x55, the error byte, then `params` (stuffed like any packet).
[[nodiscard]] bool encode_status(std::uint8_t id, std::uint8_t error,
                                 std::span<const std::uint8_t> params,
                                 std::vector<std::uint8_t>& out);

/// One servo's part of a FAST_SYNC_READ / FAST_BULK_READ reply.
struct FastStatusBlock {
  std::uint8_t id = 0;
  std::uint8_t error = 0;
  std::span<const std::uint8_t> data;
  /// Decoding: whether the block's own CRC matched. Encoding: false writes a wrong block CRC on
  /// purpose (fault injection; on the last block that spoils the packet CRC itself).
  bool crc_ok = true;
};

/// The combined FAST reply, from id 0xFE, not stuffed: ERR ID data CRC per block, where each
/// block CRC is the running CRC of the packet up to the end of that block's data and the last
/// block's CRC is the packet CRC. False for no blocks.
[[nodiscard]] bool encode_fast_sync_status(std::span<const FastStatusBlock> blocks,
                                           std::vector<std::uint8_t>& out);

// ---- Decoded packets ---------------------------------------------------------------------------

/// One packet, CRC checked, as the StatusParser yields it. The spans point into the parser's
/// buffers: valid until the parser is next fed, asked for a packet, or reset.
struct PacketView {
  std::uint8_t id = 0;
  Instruction instruction = Instruction::Status;
  /// Everything between the instruction byte and the CRC, unstuffed (FAST replies are never
  /// stuffed, so theirs is as sent). For a status packet it starts with the error byte.
  std::span<const std::uint8_t> body;
  /// The packet as received, header to CRC, still stuffed. Empty when built by hand.
  std::span<const std::uint8_t> raw;

  bool is_status() const { return instruction == Instruction::Status; }
  /// The combined reply to FAST_SYNC_READ / FAST_BULK_READ: split it with split_fast_status().
  bool is_fast_status() const { return is_status() && id == kBroadcastId; }
  /// The error byte of a status packet (0 for an instruction packet).
  std::uint8_t error() const { return is_status() && !body.empty() ? body[0] : 0; }
  /// The parameters: the body after the error byte for a status packet, the whole body otherwise.
  std::span<const std::uint8_t> params() const {
    return is_status() && !body.empty() ? body.subspan(1) : body;
  }
};

/// Splits a FAST reply whose blocks all carry `data_length` bytes (FAST_SYNC_READ) into `out`
/// (cleared first; its spans point into packet.body). Checks every block CRC but the last, which
/// is the packet CRC the parser already checked. False, with `out` empty, when `packet` is not a
/// FAST reply or its size does not fit whole blocks. A block with crc_ok == false has untrusted
/// id, error and data: match it to the request by position.
[[nodiscard]] bool split_fast_status(const PacketView& packet, std::size_t data_length,
                                     std::vector<FastStatusBlock>& out);

/// As above with one data length per block, in request order (FAST_BULK_READ).
[[nodiscard]] bool split_fast_status(const PacketView& packet,
                                     std::span<const std::uint16_t> data_lengths,
                                     std::vector<FastStatusBlock>& out);

// ---- Little-endian fields ----------------------------------------------------------------------
//
// Decoders read at `offset` in `bytes`; the caller has checked the size (precondition
// offset + width <= bytes.size(), asserted in debug builds).

std::uint16_t decode_u16(std::span<const std::uint8_t> bytes, std::size_t offset = 0);
std::uint32_t decode_u32(std::span<const std::uint8_t> bytes, std::size_t offset = 0);
std::int16_t decode_i16(std::span<const std::uint8_t> bytes, std::size_t offset = 0);
std::int32_t decode_i32(std::span<const std::uint8_t> bytes, std::size_t offset = 0);

void append_u16(std::uint16_t value, std::vector<std::uint8_t>& out);
void append_u32(std::uint32_t value, std::vector<std::uint8_t>& out);
void append_i32(std::int32_t value, std::vector<std::uint8_t>& out);

// ---- Error byte and Hardware Error Status ------------------------------------------------------

/// Bit 7 of a status packet's error byte: the servo has a hardware error (read Hardware Error
/// Status) and, if it is listed in Shutdown, has cut its torque.
inline constexpr std::uint8_t kAlertBit = 0x80;

/// The number in bits 0..6 of a status packet's error byte. The byte may hold other values.
enum class StatusError : std::uint8_t {
  None = 0,
  ResultFail = 1,
  Instruction = 2,
  Crc = 3,
  DataRange = 4,
  DataLength = 5,
  DataLimit = 6,
  Access = 7,
};

constexpr bool has_alert(std::uint8_t error) {
  return (error & kAlertBit) != 0;
}
constexpr StatusError status_error(std::uint8_t error) {
  return static_cast<StatusError>(error & 0x7F);
}
/// "ok", "result fail", "instruction error", "crc error", "data range error", "data length
/// error", "data limit error", "access error" or "unknown error".
std::string_view status_error_name(StatusError error);
/// The whole byte for logs and the UI, e.g. "alert, data range error", "ok" (allocates).
std::string describe_status_error(std::uint8_t error);

/// Bits of Hardware Error Status (address 70).
enum class HardwareError : std::uint8_t {
  InputVoltage = 0x01,
  Overheating = 0x04,
  Encoder = 0x08,
  ElectricalShock = 0x10,
  Overload = 0x20,
};
inline constexpr std::array<HardwareError, 5> kHardwareErrors{
    HardwareError::InputVoltage, HardwareError::Overheating, HardwareError::Encoder,
    HardwareError::ElectricalShock, HardwareError::Overload};

constexpr bool has_hardware_error(std::uint8_t status, HardwareError bit) {
  return (status & static_cast<std::uint8_t>(bit)) != 0;
}
/// "input voltage", "overheating", "encoder", "electrical shock", "overload" or "unknown".
std::string_view hardware_error_name(HardwareError bit);
/// The set bits for logs and the UI, e.g. "overheating, overload"; "none" for 0; bits without a
/// name as "bit 6" (allocates).
std::string describe_hardware_error(std::uint8_t status);

}  // namespace snake::dxl2
