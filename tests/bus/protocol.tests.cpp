#include "snake/bus/protocol.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hex.hpp"

using namespace snake::dxl2;
using snake::testing::hex;
using snake::testing::Lcg;
using snake::testing::to_hex;

namespace {

using Bytes = std::vector<std::uint8_t>;

/// One row of the reference table (dynamixel.md, "Test vectors").
struct Vector {
  const char* name;
  const char* bytes;
};

/// The reference row written out: "NN 00 08 00 00 for NN = 01..10" between header and CRC.
std::string sync_write_16_servos_all_2048() {
  Bytes bytes = hex("FF FF FD 00 FE 57 00 83 74 00 04 00");
  for (std::uint8_t id = 1; id <= 16; ++id) {
    bytes.push_back(id);
    for (const int b : {0x00, 0x08, 0x00, 0x00}) bytes.push_back(static_cast<std::uint8_t>(b));
  }
  bytes.push_back(0x4A);
  bytes.push_back(0x1C);
  return to_hex(bytes);
}

const std::array<std::uint8_t, 16> kIds1To16{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};

}  // namespace

TEST_CASE("The CRC of the check string 123456789 is 0xFEE8", "[bus]") {
  const std::string check = "123456789";
  const Bytes bytes(check.begin(), check.end());
  CHECK(crc16(bytes) == 0xFEE8);
  CHECK(crc16({}) == 0);
}

TEST_CASE("A CRC continues from a previous result over more bytes", "[bus]") {
  const Bytes all = hex("FF FF FD 00 01 07 00 02 84 00 04 00");
  const std::size_t split = GENERATE(range(std::size_t{0}, std::size_t{12}));
  const std::span<const std::uint8_t> bytes(all);
  CHECK(crc16(bytes.subspan(split), crc16(bytes.first(split))) == crc16(bytes));
}

TEST_CASE("Every reference test vector carries its own CRC, low byte first", "[bus]") {
  const Vector v = GENERATE(values<Vector>({
      {"PING id 1", "FF FF FD 00 01 03 00 01 19 4E"},
      {"PING status", "FF FF FD 00 01 07 00 55 00 06 04 26 65 5D"},
      {"PING broadcast", "FF FF FD 00 FE 03 00 01 31 42"},
      {"READ", "FF FF FD 00 01 07 00 02 84 00 04 00 1D 15"},
      {"READ status", "FF FF FD 00 01 08 00 55 00 A6 00 00 00 8C C0"},
      {"WRITE goal", "FF FF FD 00 01 09 00 03 74 00 00 02 00 00 CA 89"},
      {"WRITE torque", "FF FF FD 00 01 06 00 03 40 00 01 DB 66"},
      {"empty status", "FF FF FD 00 01 04 00 55 00 A1 0C"},
      {"REBOOT", "FF FF FD 00 01 03 00 08 2F 4E"},
      {"stuffed WRITE", "FF FF FD 00 01 0A 00 03 74 00 FF FF FD FD 00 21 E7"},
      {"stuffed status", "FF FF FD 00 17 09 00 55 00 FF FF FD FD 00 F2 DD"},
      {"alert status", "FF FF FD 00 16 05 00 55 80 24 96 49"},
      {"FAST reply",
       "FF FF FD 00 FE 19 00 55 00 03 A6 00 00 00 84 08 00 07 1F 08 00 00 16 CA 00 04 FF 03 00 "
       "00 D1 9E"},
      {"BULK_READ", "FF FF FD 00 FE 0D 00 92 01 90 00 02 00 02 92 00 01 00 1A 05"},
  }));
  CAPTURE(v.name);
  const Bytes bytes = hex(v.bytes);
  const std::span<const std::uint8_t> all(bytes);
  CHECK(crc16(all.first(bytes.size() - 2)) == decode_u16(all, bytes.size() - 2));
  CHECK(decode_u16(all, 5) == bytes.size() - kPrefixBytes);  // LEN
}

TEST_CASE("PING, READ, WRITE and REBOOT encode exactly as the reference vectors", "[bus]") {
  Bytes out;
  SECTION("PING id 1") {
    encode_ping(1, out);
    CHECK(to_hex(out) == "FF FF FD 00 01 03 00 01 19 4E");
  }
  SECTION("PING broadcast") {
    encode_ping(kBroadcastId, out);
    CHECK(to_hex(out) == "FF FF FD 00 FE 03 00 01 31 42");
  }
  SECTION("READ id 1 Present Position") {
    encode_read(1, xseries::kPresentPosition.address, xseries::kPresentPosition.size, out);
    CHECK(to_hex(out) == "FF FF FD 00 01 07 00 02 84 00 04 00 1D 15");
  }
  SECTION("WRITE id 1 Goal Position 512") {
    Bytes goal;
    append_u32(512, goal);
    REQUIRE(encode_write(1, xseries::kGoalPosition.address, goal, out));
    CHECK(to_hex(out) == "FF FF FD 00 01 09 00 03 74 00 00 02 00 00 CA 89");
  }
  SECTION("WRITE id 1 Torque Enable 1") {
    REQUIRE(encode_write(1, xseries::kTorqueEnable.address, Bytes{1}, out));
    CHECK(to_hex(out) == "FF FF FD 00 01 06 00 03 40 00 01 DB 66");
  }
  SECTION("REBOOT id 1") {
    encode_reboot(1, out);
    CHECK(to_hex(out) == "FF FF FD 00 01 03 00 08 2F 4E");
  }
}

TEST_CASE("A WRITE whose data contains FF FF FD is stuffed, LEN and CRC included", "[bus]") {
  Bytes goal;
  append_u32(0x00FDFFFF, goal);
  Bytes out;
  REQUIRE(encode_write(1, xseries::kGoalPosition.address, goal, out));
  CHECK(to_hex(out) == "FF FF FD 00 01 0A 00 03 74 00 FF FF FD FD 00 21 E7");
}

TEST_CASE("SYNC_WRITE encodes exactly as the reference vectors", "[bus]") {
  Bytes out;
  SECTION("Goal Position of ids 1..3 = 1000, 2048, 3000") {
    const Bytes ids{1, 2, 3};
    Bytes data;
    for (const std::uint32_t goal : {1000u, 2048u, 3000u}) append_u32(goal, data);
    REQUIRE(encode_sync_write(116, 4, ids, data, out));
    CHECK(to_hex(out) ==
          "FF FF FD 00 FE 16 00 83 74 00 04 00 01 E8 03 00 00 02 00 08 00 00 03 B8 0B 00 00 13 3F");
  }
  SECTION("Goal Position of ids 1..16 all 2048, 94 bytes") {
    Bytes data;
    for (int i = 0; i < 16; ++i) append_u32(2048, data);
    REQUIRE(encode_sync_write(116, 4, kIds1To16, data, out));
    CHECK(out.size() == 94);
    CHECK(to_hex(out) == sync_write_16_servos_all_2048());
  }
}

TEST_CASE("SYNC_READ and FAST_SYNC_READ encode exactly as the reference vectors", "[bus]") {
  Bytes out;
  const Bytes ids123{1, 2, 3};
  SECTION("SYNC_READ 132x4, ids 1..3") {
    REQUIRE(encode_sync_read(132, 4, ids123, out));
    CHECK(to_hex(out) == "FF FF FD 00 FE 0A 00 82 84 00 04 00 01 02 03 2A 6C");
  }
  SECTION("FAST_SYNC_READ 132x4, ids 1..3") {
    REQUIRE(encode_fast_sync_read(132, 4, ids123, out));
    CHECK(to_hex(out) == "FF FF FD 00 FE 0A 00 8A 84 00 04 00 01 02 03 1A EC");
  }
  SECTION("SYNC_READ 126x21, ids 1..16") {
    REQUIRE(encode_sync_read(126, 21, kIds1To16, out));
    CHECK(to_hex(out) ==
          "FF FF FD 00 FE 17 00 82 7E 00 15 00 01 02 03 04 05 06 07 08 09 0A 0B 0C 0D 0E 0F 10 "
          "4B 8D");
  }
  SECTION("FAST_SYNC_READ 126x21, ids 1..16") {
    REQUIRE(encode_fast_sync_read(126, 21, kIds1To16, out));
    CHECK(to_hex(out) ==
          "FF FF FD 00 FE 17 00 8A 7E 00 15 00 01 02 03 04 05 06 07 08 09 0A 0B 0C 0D 0E 0F 10 "
          "C2 C5");
  }
  SECTION("FAST_SYNC_READ 132x4, ids 3, 7, 4") {
    REQUIRE(encode_fast_sync_read(132, 4, Bytes{3, 7, 4}, out));
    CHECK(to_hex(out) == "FF FF FD 00 FE 0A 00 8A 84 00 04 00 03 07 04 20 F2");
  }
}

TEST_CASE("BULK_READ encodes exactly as the reference vector", "[bus]") {
  const std::array<BulkReadEntry, 2> entries{{{1, 144, 2}, {2, 146, 1}}};
  Bytes out;
  REQUIRE(encode_bulk_read(entries, out));
  CHECK(to_hex(out) == "FF FF FD 00 FE 0D 00 92 01 90 00 02 00 02 92 00 01 00 1A 05");

  // FAST_BULK_READ differs only in the instruction byte (and so the CRC).
  Bytes fast;
  REQUIRE(encode_fast_bulk_read(entries, fast));
  REQUIRE(fast.size() == out.size());
  CHECK(fast[7] == 0x9A);
  CHECK(std::equal(fast.begin() + 8, fast.end() - 2, out.begin() + 8));
}

TEST_CASE("Status packets encode exactly as the reference vectors", "[bus]") {
  Bytes out;
  SECTION("PING reply: model 1030, firmware 38") {
    Bytes params;
    append_u16(1030, params);
    params.push_back(38);
    REQUIRE(encode_status(1, 0, params, out));
    CHECK(to_hex(out) == "FF FF FD 00 01 07 00 55 00 06 04 26 65 5D");
  }
  SECTION("READ reply: position 166") {
    Bytes params;
    append_i32(166, params);
    REQUIRE(encode_status(1, 0, params, out));
    CHECK(to_hex(out) == "FF FF FD 00 01 08 00 55 00 A6 00 00 00 8C C0");
  }
  SECTION("empty status") {
    REQUIRE(encode_status(1, 0, {}, out));
    CHECK(to_hex(out) == "FF FF FD 00 01 04 00 55 00 A1 0C");
  }
  SECTION("READ reply id 23 with data FF FF FD 00, stuffed") {
    REQUIRE(encode_status(23, 0, hex("FF FF FD 00"), out));
    CHECK(to_hex(out) == "FF FF FD 00 17 09 00 55 00 FF FF FD FD 00 F2 DD");
  }
  SECTION("alert status id 22 with data 0x24") {
    REQUIRE(encode_status(22, kAlertBit, Bytes{0x24}, out));
    CHECK(to_hex(out) == "FF FF FD 00 16 05 00 55 80 24 96 49");
  }
}

TEST_CASE("The FAST_SYNC_READ reply encodes with running block CRCs as the reference vector",
          "[bus]") {
  Bytes d3, d7, d4;
  append_i32(166, d3);
  append_i32(2079, d7);
  append_i32(1023, d4);
  const std::array<FastStatusBlock, 3> blocks{{{3, 0, d3}, {7, 0, d7}, {4, 0, d4}}};
  Bytes out;
  REQUIRE(encode_fast_sync_status(blocks, out));
  CHECK(to_hex(out) ==
        "FF FF FD 00 FE 19 00 55 00 03 A6 00 00 00 84 08 00 07 1F 08 00 00 16 CA 00 04 FF 03 00 "
        "00 D1 9E");
  CHECK_FALSE(encode_fast_sync_status({}, out));
}

TEST_CASE("A FAST reply block marked bad gets a wrong block CRC for fault injection", "[bus]") {
  const Bytes data{1, 2, 3, 4};
  std::array<FastStatusBlock, 2> blocks{{{1, 0, data}, {2, 0, data}}};
  Bytes good, bad;
  REQUIRE(encode_fast_sync_status(blocks, good));
  blocks[0].crc_ok = false;
  REQUIRE(encode_fast_sync_status(blocks, bad));
  REQUIRE(good.size() == bad.size());
  // Block 1's CRC (bytes 14, 15) differs; so does the packet CRC, which covers it.
  CHECK(std::equal(good.begin(), good.begin() + 14, bad.begin()));
  CHECK((good[14] != bad[14] || good[15] != bad[15]));
  const std::span<const std::uint8_t> b(bad);
  CHECK(crc16(b.first(bad.size() - 2)) == decode_u16(b, bad.size() - 2));
}

TEST_CASE("Encoders append to the buffer and reuse its capacity", "[bus]") {
  Bytes out;
  out.reserve(256);
  const std::uint8_t* storage = out.data();
  encode_ping(1, out);
  encode_reboot(1, out);
  CHECK(to_hex(out) == "FF FF FD 00 01 03 00 01 19 4E FF FF FD 00 01 03 00 08 2F 4E");
  for (int cycle = 0; cycle < 100; ++cycle) {
    out.clear();
    REQUIRE(encode_sync_read(126, 21, kIds1To16, out));
  }
  CHECK(out.data() == storage);
}

TEST_CASE("Inconsistent or oversized encoder arguments append nothing", "[bus]") {
  Bytes out{0xAA};
  SECTION("SYNC_WRITE data that is not length bytes per id") {
    CHECK_FALSE(encode_sync_write(116, 4, Bytes{1, 2}, Bytes(7, 0), out));
  }
  SECTION("a WRITE longer than the largest packet") {
    CHECK_FALSE(encode_write(1, 116, Bytes(kMaxPacketBytes, 0), out));
  }
  SECTION("a WRITE that only stuffing makes too long") {
    // This much data makes a packet of exactly kMaxPacketBytes; one stuffing byte is too many.
    const std::size_t fits = kMaxPacketBytes - kMinPacketBytes - 2;
    Bytes plain(fits, 0);
    Bytes scratch;
    CHECK(encode_write(1, 116, plain, scratch));
    CHECK(scratch.size() == kMaxPacketBytes);
    Bytes stuffed_data(fits, 0);
    stuffed_data[0] = 0xFF;
    stuffed_data[1] = 0xFF;
    stuffed_data[2] = 0xFD;
    CHECK_FALSE(encode_write(1, 116, stuffed_data, out));
  }
  SECTION("a FAST reply longer than the largest packet") {
    const Bytes data(300, 0);
    const std::array<FastStatusBlock, 4> blocks{
        {{1, 0, data}, {2, 0, data}, {3, 0, data}, {4, 0, data}}};
    CHECK_FALSE(encode_fast_sync_status(blocks, out));
  }
  CHECK(to_hex(out) == "AA");
}

TEST_CASE("Stuffing inserts FD after every FF FF FD and unstuffing removes exactly that", "[bus]") {
  struct Case {
    const char* plain;
    const char* stuffed;
  };
  const Case c = GENERATE(values<Case>({
      {"", ""},
      {"FF FF FD", "FF FF FD FD"},
      {"FF FF FD 00", "FF FF FD FD 00"},
      {"FF FF FD FD", "FF FF FD FD FD"},
      {"FF FF FF FD", "FF FF FF FD FD"},
      {"FF FF FD FF FF FD", "FF FF FD FD FF FF FD FD"},
      {"FF FD FF FD", "FF FD FF FD"},
      {"00 FF FF FD FD FD 01", "00 FF FF FD FD FD FD 01"},
  }));
  CAPTURE(c.plain);
  Bytes stuffed;
  stuff(hex(c.plain), stuffed);
  CHECK(to_hex(stuffed) == to_hex(hex(c.stuffed)));
  Bytes plain;
  unstuff(stuffed, plain);
  CHECK(to_hex(plain) == to_hex(hex(c.plain)));
}

TEST_CASE("Unstuffing undoes stuffing for random bytes rich in FF and FD", "[bus]") {
  Lcg rng{GENERATE(1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u)};
  static constexpr std::array<std::uint8_t, 4> kAlphabet{0xFF, 0xFD, 0x00, 0x55};
  Bytes plain(rng.below(200));
  for (std::uint8_t& b : plain) b = kAlphabet[rng.below(kAlphabet.size())];
  Bytes stuffed;
  stuff(plain, stuffed);
  // The header can never appear in stuffed bytes.
  const std::span<const std::uint8_t> all(stuffed);
  for (std::size_t i = 0; i + 4 <= stuffed.size(); ++i) {
    const std::span<const std::uint8_t> four = all.subspan(i, 4);
    CHECK_FALSE(std::equal(four.begin(), four.end(), kHeader.begin()));
  }
  Bytes back;
  unstuff(stuffed, back);
  CHECK(back == plain);
  std::array<std::uint8_t, 256> fixed{};
  CHECK(unstuff(stuffed, fixed) == plain.size());
  CHECK(std::equal(plain.begin(), plain.end(), fixed.begin()));
}

TEST_CASE("Unstuffing into a short buffer stops when it is full", "[bus]") {
  std::array<std::uint8_t, 3> out{};
  CHECK(unstuff(hex("01 02 03 04 05"), out) == 3);
  CHECK(to_hex(out) == "01 02 03");
}

TEST_CASE("Little-endian fields decode and encode at an offset", "[bus]") {
  const Bytes bytes = hex("00 FF 7F 00 80 FE FF FF FF");
  CHECK(decode_u16(bytes, 1) == 0x7FFF);
  CHECK(decode_i16(bytes, 3) == -32768);
  CHECK(decode_u16(bytes, 3) == 0x8000);
  CHECK(decode_u32(bytes, 5) == 0xFFFFFFFE);
  CHECK(decode_i32(bytes, 5) == -2);
  CHECK(decode_i32(hex("1F 08 00 00")) == 2079);

  Bytes out;
  append_u16(0x1234, out);
  append_u32(0xDEADBEEF, out);
  append_i32(-2, out);
  CHECK(to_hex(out) == "34 12 EF BE AD DE FE FF FF FF");
}

TEST_CASE("The error byte splits into the Alert bit and a named error number", "[bus]") {
  CHECK_FALSE(has_alert(0x00));
  CHECK(has_alert(0x80));
  CHECK(has_alert(0x84));
  CHECK(status_error(0x84) == StatusError::DataRange);
  CHECK(status_error(0x80) == StatusError::None);
  CHECK(status_error_name(StatusError::Crc) == "crc error");
  CHECK(status_error_name(static_cast<StatusError>(0x33)) == "unknown error");
  CHECK(describe_status_error(0x00) == "ok");
  CHECK(describe_status_error(0x80) == "alert");
  CHECK(describe_status_error(0x84) == "alert, data range error");
  CHECK(describe_status_error(0x07) == "access error");
}

TEST_CASE("Hardware Error Status bits have short names", "[bus]") {
  CHECK(has_hardware_error(0x24, HardwareError::Overheating));
  CHECK(has_hardware_error(0x24, HardwareError::Overload));
  CHECK_FALSE(has_hardware_error(0x24, HardwareError::Encoder));
  CHECK(hardware_error_name(HardwareError::ElectricalShock) == "electrical shock");
  CHECK(describe_hardware_error(0x00) == "none");
  CHECK(describe_hardware_error(0x24) == "overheating, overload");
  CHECK(describe_hardware_error(0x3D) ==
        "input voltage, overheating, encoder, electrical shock, overload");
  CHECK(describe_hardware_error(0x42) == "bit 1, bit 6");
}

TEST_CASE("Control-table items sit at the X-series addresses", "[bus]") {
  CHECK(xseries::kModelNumber.address == 0);
  CHECK(xseries::kFirmwareVersion.address == 6);
  CHECK(xseries::kReturnDelayTime.address == 9);
  CHECK(xseries::kOperatingMode.address == 11);
  CHECK(xseries::kTorqueEnable.address == 64);
  CHECK(xseries::kLed.address == 65);
  CHECK(xseries::kStatusReturnLevel.address == 68);
  CHECK(xseries::kHardwareErrorStatus.address == 70);
  CHECK(xseries::kBusWatchdog.address == 98);
  CHECK(xseries::kProfileAcceleration.address == 108);
  CHECK(xseries::kProfileVelocity.address == 112);
  CHECK(xseries::kGoalPosition.address == 116);
  CHECK(xseries::kMoving.address == 122);
  CHECK(xseries::kPresentCurrent.address == 126);
  CHECK(xseries::kPresentPosition.address == 132);
  CHECK(xseries::kPresentTemperature.address == 146);
  // 126..146 is the 21-byte block the console reads each cycle.
  CHECK(xseries::kPresentTemperature.address + xseries::kPresentTemperature.size -
            xseries::kPresentCurrent.address ==
        21);
  CHECK(instruction_name(Instruction::FastSyncRead) == "FAST_SYNC_READ");
  CHECK(instruction_name(static_cast<Instruction>(0x77)) == "UNKNOWN");
}
