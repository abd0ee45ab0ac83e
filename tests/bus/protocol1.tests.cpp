// Conformance of the Protocol 1.0 codec: dynamixel.md's P1.0 vectors and the e-manual's packet
// examples, every byte checked, and the parser's resynchronisation and bounds.
#include "snake/bus/protocol1.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "hex.hpp"

using namespace snake;
using snake::testing::hex;

namespace {

std::vector<dxl1::PacketView> parse_all(dxl1::PacketParser& parser,
                                        const std::vector<std::uint8_t>& bytes,
                                        std::vector<std::vector<std::uint8_t>>& params) {
  std::vector<dxl1::PacketView> out;
  parser.feed(bytes, [&](const dxl1::PacketView& p) {
    out.push_back(p);
    params.emplace_back(p.params.begin(), p.params.end());
  });
  return out;
}

}  // namespace

TEST_CASE("P1.0 checksum is ~(sum from the id to the last parameter) & 0xFF", "[protocol1]") {
  CHECK(dxl1::checksum(hex("01 02 01")) == 0xFB);
  CHECK(dxl1::checksum(hex("01 04 02 24 02")) == 0xD2);
  CHECK(dxl1::checksum(hex("01 02 24")) == 0xD8);
  CHECK(dxl1::checksum({}) == 0xFF);
}

TEST_CASE("P1.0 instructions encode as dynamixel.md's vectors", "[protocol1]") {
  std::vector<std::uint8_t> out;
  dxl1::encode_ping(1, out);
  CHECK(out == hex("FF FF 01 02 01 FB"));
  out.clear();
  dxl1::encode_read(1, 36, 2, out);  // Present Position
  CHECK(out == hex("FF FF 01 04 02 24 02 D2"));
  out.clear();
  REQUIRE(dxl1::encode_status(1, 0x24, {}, out));
  CHECK(out == hex("FF FF 01 02 24 D8"));
}

TEST_CASE("P1.0 packets encode as the e-manual's examples", "[protocol1]") {
  std::vector<std::uint8_t> out;
  SECTION("READ of the internal temperature (43, 1) and its status") {
    dxl1::encode_read(1, 0x2B, 1, out);
    CHECK(out == hex("FF FF 01 04 02 2B 01 CC"));
    out.clear();
    const std::uint8_t temperature[] = {0x20};
    REQUIRE(dxl1::encode_status(1, 0, temperature, out));
    CHECK(out == hex("FF FF 01 03 00 20 DB"));
  }
  SECTION("PING status") {
    REQUIRE(dxl1::encode_status(1, 0, {}, out));
    CHECK(out == hex("FF FF 01 02 00 FC"));
  }
  SECTION("WRITE of ID 1 to the broadcast id") {
    const std::uint8_t id[] = {0x01};
    REQUIRE(dxl1::encode_write(dxl1::kBroadcastId, 3, id, out));
    CHECK(out == hex("FF FF FE 04 03 03 01 F6"));
  }
  SECTION("SYNC_WRITE of Goal Position and Moving Speed to ids 0..3") {
    const std::uint8_t ids[] = {0, 1, 2, 3};
    const auto data = hex("10 00 50 01  20 02 60 03  30 00 70 01  20 02 80 03");
    REQUIRE(dxl1::encode_sync_write(0x1E, 4, ids, data, out));
    CHECK(out == hex("FF FF FE 18 83 1E 04 00 10 00 50 01 01 20 02 60 03 02 30 00 70 01 03 20 02 "
                     "80 03 12"));
  }
  SECTION("BULK_READ of Goal Position of id 1 and Present Position of id 2") {
    const dxl1::BulkReadEntry entries[] = {{1, 0x1E, 2}, {2, 0x24, 2}};
    REQUIRE(dxl1::encode_bulk_read(entries, out));
    CHECK(out == hex("FF FF FE 09 92 00 02 01 1E 02 02 24 1D"));
  }
}

TEST_CASE("P1.0 encoders refuse what cannot be a packet, appending nothing", "[protocol1]") {
  std::vector<std::uint8_t> out;
  const std::uint8_t ids[] = {1, 2};
  const std::uint8_t three[] = {1, 2, 3};
  CHECK_FALSE(dxl1::encode_sync_write(30, 2, ids, three, out));  // 3 bytes for 2 x 2
  CHECK_FALSE(dxl1::encode_sync_write(30, 0, {}, {}, out));
  std::vector<std::uint8_t> many_ids(100, 1);
  std::vector<std::uint8_t> many_data(200, 0);
  CHECK_FALSE(dxl1::encode_sync_write(30, 2, many_ids, many_data, out));  // 302 > 253 params
  CHECK_FALSE(dxl1::encode_bulk_read({}, out));
  std::vector<std::uint8_t> big(253, 0);
  CHECK_FALSE(dxl1::encode_write(1, 30, big, out));
  CHECK_FALSE(dxl1::encode_packet(0xFF, 1, {}, out));
  CHECK(out.empty());
  // The largest WRITE fits exactly.
  big.resize(252);
  CHECK(dxl1::encode_write(1, 0, big, out));
  CHECK(out.size() == dxl1::kMaxPacketBytes);
}

TEST_CASE("P1.0 error bits have the e-manual's names", "[protocol1]") {
  CHECK(dxl1::error_bit_name(0) == "input voltage");
  CHECK(dxl1::error_bit_name(1) == "angle limit");
  CHECK(dxl1::error_bit_name(2) == "overheating");
  CHECK(dxl1::error_bit_name(3) == "range");
  CHECK(dxl1::error_bit_name(4) == "checksum");
  CHECK(dxl1::error_bit_name(5) == "overload");
  CHECK(dxl1::error_bit_name(6) == "instruction");
  CHECK(dxl1::error_bit_name(7).empty());
  CHECK(dxl1::describe_error(0) == "none");
  CHECK(dxl1::describe_error(0x24) == "overheating, overload");
  CHECK(dxl1::describe_error(0x7F) ==
        "input voltage, angle limit, overheating, range, checksum, overload, instruction");
  CHECK(dxl1::error_bit::kHardware == 0x25);
}

TEST_CASE("P1.0 sign-magnitude Present Load and Speed: bit 10 is the direction", "[protocol1]") {
  CHECK(dxl1::decode_signed10(0) == 0);
  CHECK(dxl1::decode_signed10(512) == 512);
  CHECK(dxl1::decode_signed10(1023) == 1023);
  CHECK(dxl1::decode_signed10(1024) == 0);
  CHECK(dxl1::decode_signed10(1024 + 300) == -300);
  CHECK(dxl1::decode_signed10(2047) == -1023);
  CHECK(dxl1::decode_u16(hex("34 12"), 0) == 0x1234);
  CHECK(dxl1::decode_u16(hex("34"), 0) == 0);  // never past the span
}

TEST_CASE("P1.0 parser hands out good packets whatever the chunking", "[protocol1]") {
  const auto stream = hex("FF FF 01 03 00 20 DB FF FF 01 02 24 D8 FF FF 02 04 00 00 02 F7");
  for (std::size_t chunk = 1; chunk <= stream.size(); ++chunk) {
    CAPTURE(chunk);
    dxl1::PacketParser parser;
    std::vector<std::uint8_t> ids, codes;
    std::vector<std::vector<std::uint8_t>> params;
    for (std::size_t at = 0; at < stream.size(); at += chunk) {
      const std::size_t n = std::min(chunk, stream.size() - at);
      parser.feed(std::span<const std::uint8_t>(stream.data() + at, n),
                  [&](const dxl1::PacketView& p) {
                    ids.push_back(p.id);
                    codes.push_back(p.error());
                    params.emplace_back(p.params.begin(), p.params.end());
                  });
    }
    CHECK(ids == std::vector<std::uint8_t>{1, 1, 2});
    CHECK(codes == std::vector<std::uint8_t>{0, 0x24, 0});
    REQUIRE(params.size() == 3);
    CHECK(params[0] == hex("20"));
    CHECK(params[1].empty());
    CHECK(params[2] == hex("00 02"));
    CHECK(parser.stats().packets == 3);
    CHECK(parser.stats().bytes_in == stream.size());
    CHECK(parser.buffered() == 0);
  }
}

TEST_CASE("P1.0 parser resynchronises on garbage and counts checksum errors", "[protocol1]") {
  dxl1::PacketParser parser;
  std::vector<std::vector<std::uint8_t>> params;
  // Noise, an extra FF before a header, a damaged packet (checksum), a LEN of 1, then good ones.
  const auto stream =
      hex("00 13 FF FF FF 01 03 00 20 DB  FF FF 01 03 00 21 DB  FF FF 05 01 00 "
          "FF FF 01 02 24 D8");
  const auto packets = parse_all(parser, stream, params);
  REQUIRE(packets.size() == 2);
  CHECK(packets[0].id == 1);
  CHECK(params[0] == hex("20"));
  CHECK(packets[1].error() == 0x24);
  CHECK(parser.stats().checksum_errors == 1);
  CHECK(parser.stats().bad_lengths == 1);
  const auto& s = parser.stats();
  CHECK(s.bytes_in == s.packet_bytes + s.garbage_bytes + parser.buffered());
}

TEST_CASE("P1.0 parser waits for an incomplete packet and reset() drops it", "[protocol1]") {
  dxl1::PacketParser parser;
  std::vector<std::vector<std::uint8_t>> params;
  CHECK(parse_all(parser, hex("FF FF 01 FF 00"), params).empty());  // LEN 255: waits for 259
  CHECK(parser.buffered() == 5);
  parser.reset();
  CHECK(parser.buffered() == 0);
  CHECK(parse_all(parser, hex("FF FF 01 02 00 FC"), params).size() == 1);
  const auto& s = parser.stats();
  CHECK(s.bytes_in == s.packet_bytes + s.garbage_bytes + parser.buffered());
}

TEST_CASE("P1.0 parser never reads past its buffer on a flood of headers", "[protocol1]") {
  dxl1::PacketParser parser;
  std::vector<std::uint8_t> flood;
  for (int n = 0; n < 5000; ++n) {
    flood.push_back(0xFF);
    flood.push_back(static_cast<std::uint8_t>(n * 37));
  }
  std::size_t got = 0;
  parser.feed(flood, [&](const dxl1::PacketView& p) {
    ++got;
    CHECK(p.raw.size() == 4u + p.raw[3]);
  });
  CHECK(parser.buffered() < dxl1::kMaxPacketBytes);
  const auto& s = parser.stats();
  CHECK(s.bytes_in == s.packet_bytes + s.garbage_bytes + parser.buffered());
}

TEST_CASE("P1.0 round trip: every encoded packet parses back to itself", "[protocol1]") {
  std::vector<std::uint8_t> out;
  const std::uint8_t ids[] = {1, 2, 3};
  const auto goals = hex("00 02 FF 03 00 00");
  REQUIRE(dxl1::encode_sync_write(30, 2, ids, goals, out));
  dxl1::PacketParser parser;
  std::vector<std::vector<std::uint8_t>> params;
  const auto packets = parse_all(parser, out, params);
  REQUIRE(packets.size() == 1);
  CHECK(packets[0].id == dxl1::kBroadcastId);
  CHECK(packets[0].instruction() == dxl1::Instruction::SyncWrite);
  CHECK(params[0] == hex("1E 02 01 00 02 02 FF 03 03 00 00"));
  CHECK(dxl1::instruction_name(dxl1::Instruction::BulkRead) == "BULK_READ");
  CHECK(dxl1::instruction_name(static_cast<dxl1::Instruction>(0x77)) == "UNKNOWN");
}

TEST_CASE("P1.0 parser smoke: random bytes around good packets, whole or in chunks",
          "[protocol1]") {
  // Deterministic (a fixed seed): garbage never crashes it, the byte accounting always holds,
  // every good packet planted in the garbage is found, and the chunking never changes what
  // comes out.
  std::uint64_t state = 0x9E3779B97F4A7C15ULL;
  auto next = [&] {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return state;
  };
  int false_packets = 0;
  for (int round = 0; round < 2000; ++round) {
    std::vector<std::uint8_t> stream;
    std::vector<std::vector<std::uint8_t>> planted;
    for (int part = 0; part < 4; ++part) {
      const std::size_t garbage = next() % 12;
      for (std::size_t i = 0; i < garbage; ++i) {
        stream.push_back(static_cast<std::uint8_t>(next() % 3 == 0 ? 0xFF : next()));
      }
      std::vector<std::uint8_t> params(next() % 6);
      for (std::uint8_t& b : params) b = static_cast<std::uint8_t>(next() % 0xFE);
      const std::size_t at = stream.size();
      REQUIRE(dxl1::encode_status(static_cast<std::uint8_t>(next() % 0xFE), 0, params, stream));
      planted.emplace_back(stream.begin() + static_cast<std::ptrdiff_t>(at), stream.end());
    }
    // A false header in the garbage waits for up to 259 bytes: the line going on with zeros
    // completes it (and it fails its checksum) so every planted packet behind it comes out.
    stream.insert(stream.end(), dxl1::kMaxPacketBytes, 0x00);
    dxl1::PacketParser whole;
    std::vector<std::vector<std::uint8_t>> a;
    whole.feed(stream,
               [&](const dxl1::PacketView& p) { a.emplace_back(p.raw.begin(), p.raw.end()); });
    dxl1::PacketParser chunked;
    std::vector<std::vector<std::uint8_t>> b;
    for (std::size_t at = 0; at < stream.size();) {
      const std::size_t n = std::min<std::size_t>(1 + next() % 7, stream.size() - at);
      chunked.feed(std::span<const std::uint8_t>(stream.data() + at, n),
                   [&](const dxl1::PacketView& p) { b.emplace_back(p.raw.begin(), p.raw.end()); });
      at += n;
    }
    CHECK(a == b);
    // A false header in the garbage whose one-byte checksum happens to match (1 in 256) is a
    // packet too, and swallows what it covers: Protocol 1.0's own weakness, counted, not failed.
    const bool false_packet = std::any_of(a.begin(), a.end(), [&](const auto& raw) {
      return std::find(planted.begin(), planted.end(), raw) == planted.end();
    });
    if (false_packet) {
      ++false_packets;
    } else {
      CHECK(a == planted);
    }
    for (const auto& raw : a) {
      CHECK(raw.size() == 4u + raw[3]);
      CHECK(dxl1::checksum(std::span<const std::uint8_t>(raw).subspan(2, raw.size() - 3)) ==
            raw.back());
    }
    const auto& s = whole.stats();
    CHECK(s.bytes_in == s.packet_bytes + s.garbage_bytes + whole.buffered());
  }
  CHECK(false_packets < 40);  // 2 %: a handful of false headers per round, 1 in 256 each
}
