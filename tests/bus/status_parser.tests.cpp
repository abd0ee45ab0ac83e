#include "snake/bus/status_parser.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "hex.hpp"

using namespace snake::dxl2;
using snake::testing::hex;
using snake::testing::Lcg;
using snake::testing::to_hex;

namespace {

using Bytes = std::vector<std::uint8_t>;

/// A packet copied out of the parser's view, with its fields as hex for readable failures.
struct Parsed {
  int id = 0;
  int instruction = 0;
  int error = 0;
  std::string params;
  std::string raw;
  bool operator==(const Parsed&) const = default;
};

std::ostream& operator<<(std::ostream& os, const Parsed& p) {
  return os << "{id " << p.id << ", inst " << p.instruction << ", err " << p.error << ", params ["
            << p.params << "]}";
}

Parsed copy(const PacketView& p) {
  return {p.id, static_cast<int>(p.instruction), p.error(), to_hex(p.params()), to_hex(p.raw)};
}

std::vector<Parsed> feed(StatusParser& parser, std::span<const std::uint8_t> bytes) {
  std::vector<Parsed> out;
  parser.feed(bytes, [&](const PacketView& p) { out.push_back(copy(p)); });
  return out;
}

std::vector<Parsed> parse(std::span<const std::uint8_t> bytes, Accept accept = Accept::Status) {
  StatusParser parser(accept);
  return feed(parser, bytes);
}

/// Every byte is accounted for: in a packet, dropped as garbage, or still buffered.
void check_accounting(const StatusParser& parser) {
  const ParserStats& s = parser.stats();
  CHECK(s.bytes_in == s.packet_bytes + s.garbage_bytes + parser.buffered());
  CHECK(parser.buffered() < kMaxPacketBytes);
}

Bytes concat(std::initializer_list<Bytes> parts) {
  Bytes all;
  for (const Bytes& p : parts) all.insert(all.end(), p.begin(), p.end());
  return all;
}

const char* const kReadStatus = "FF FF FD 00 01 08 00 55 00 A6 00 00 00 8C C0";
const char* const kFastReply =
    "FF FF FD 00 FE 19 00 55 00 03 A6 00 00 00 84 08 00 07 1F 08 00 00 16 CA 00 04 FF 03 00 00 "
    "D1 9E";

/// The status rows of the reference table, and the instruction rows, back to back.
Bytes all_reference_packets() {
  return hex(
      "FF FF FD 00 01 07 00 55 00 06 04 26 65 5D"
      "FF FF FD 00 01 08 00 55 00 A6 00 00 00 8C C0"
      "FF FF FD 00 01 04 00 55 00 A1 0C"
      "FF FF FD 00 17 09 00 55 00 FF FF FD FD 00 F2 DD"
      "FF FF FD 00 16 05 00 55 80 24 96 49"
      "FF FF FD 00 FE 19 00 55 00 03 A6 00 00 00 84 08 00 07 1F 08 00 00 16 CA 00 04 FF 03 00 00 "
      "D1 9E"
      "FF FF FD 00 01 03 00 01 19 4E"
      "FF FF FD 00 01 0A 00 03 74 00 FF FF FD FD 00 21 E7"
      "FF FF FD 00 FE 16 00 83 74 00 04 00 01 E8 03 00 00 02 00 08 00 00 03 B8 0B 00 00 13 3F"
      "FF FF FD 00 FE 0D 00 92 01 90 00 02 00 02 92 00 01 00 1A 05");
}
constexpr std::size_t kReferencePackets = 10;

}  // namespace

TEST_CASE("Every reference status vector parses to its id, error byte and parameters", "[bus]") {
  struct Row {
    const char* name;
    const char* bytes;
    int id;
    int error;
    const char* params;
  };
  const Row row = GENERATE(values<Row>({
      {"PING reply", "FF FF FD 00 01 07 00 55 00 06 04 26 65 5D", 1, 0, "06 04 26"},
      {"READ reply", kReadStatus, 1, 0, "A6 00 00 00"},
      {"empty status", "FF FF FD 00 01 04 00 55 00 A1 0C", 1, 0, ""},
      {"stuffed READ reply", "FF FF FD 00 17 09 00 55 00 FF FF FD FD 00 F2 DD", 23, 0,
       "FF FF FD 00"},
      {"alert status", "FF FF FD 00 16 05 00 55 80 24 96 49", 22, 0x80, "24"},
  }));
  CAPTURE(row.name);
  StatusParser parser;
  const Bytes bytes = hex(row.bytes);
  const std::vector<Parsed> packets = feed(parser, bytes);
  REQUIRE(packets.size() == 1);
  CHECK(packets[0].id == row.id);
  CHECK(packets[0].instruction == 0x55);
  CHECK(packets[0].error == row.error);
  CHECK(packets[0].params == to_hex(hex(row.params)));
  CHECK(packets[0].raw == to_hex(bytes));
  CHECK(parser.stats().packets == 1);
  CHECK(parser.stats().garbage_bytes == 0);
  CHECK(parser.buffered() == 0);
}

TEST_CASE("A parsed PING reply and READ reply decode to model, firmware and position", "[bus]") {
  StatusParser parser;
  std::vector<std::int32_t> values;
  parser.feed(concat({hex("FF FF FD 00 01 07 00 55 00 06 04 26 65 5D"), hex(kReadStatus)}),
              [&](const PacketView& p) {
                if (p.params().size() == 3) {
                  values.push_back(decode_u16(p.params()));
                  values.push_back(p.params()[2]);
                } else {
                  values.push_back(decode_i32(p.params()));
                }
              });
  CHECK(values == std::vector<std::int32_t>{1030, 38, 166});
}

TEST_CASE("An alert status carries the Alert bit and its data names the hardware errors", "[bus]") {
  StatusParser parser;
  int seen = 0;
  parser.feed(hex("FF FF FD 00 16 05 00 55 80 24 96 49"), [&](const PacketView& p) {
    ++seen;
    CHECK(p.id == 22);
    CHECK(has_alert(p.error()));
    CHECK(status_error(p.error()) == StatusError::None);
    REQUIRE(p.params().size() == 1);
    CHECK(describe_hardware_error(p.params()[0]) == "overheating, overload");
  });
  CHECK(seen == 1);
}

TEST_CASE("The FAST_SYNC_READ reply splits into one block per servo with checked CRCs", "[bus]") {
  StatusParser parser;
  std::vector<FastStatusBlock> blocks;
  std::vector<std::int32_t> positions;
  std::vector<int> ids;
  int seen = 0;
  parser.feed(hex(kFastReply), [&](const PacketView& p) {
    ++seen;
    CHECK(p.is_fast_status());
    REQUIRE(split_fast_status(p, 4, blocks));
    for (const FastStatusBlock& b : blocks) {
      CHECK(b.crc_ok);
      CHECK(b.error == 0);
      ids.push_back(b.id);
      positions.push_back(decode_i32(b.data));
    }
    // The per-block-length form gives the same answer.
    const std::array<std::uint16_t, 3> lengths{4, 4, 4};
    std::vector<FastStatusBlock> again;
    REQUIRE(split_fast_status(p, lengths, again));
    REQUIRE(again.size() == 3);
    CHECK(again[2].id == 4);
    CHECK(decode_i32(again[2].data) == 1023);
  });
  CHECK(seen == 1);
  CHECK(ids == std::vector<int>{3, 7, 4});
  CHECK(positions == std::vector<std::int32_t>{166, 2079, 1023});
}

TEST_CASE("A FAST reply block with a wrong CRC is flagged and the other blocks stay valid",
          "[bus]") {
  const Bytes d1{0x10, 0x00}, d2{0x20, 0x00}, d3{0x30, 0x00};
  std::array<FastStatusBlock, 3> sent{{{1, 0, d1}, {2, 0, d2}, {3, 0, d3}}};
  sent[1].crc_ok = false;  // servo 2's block was damaged on its way past servo 3
  Bytes bytes;
  REQUIRE(encode_fast_sync_status(sent, bytes));

  StatusParser parser;
  std::vector<FastStatusBlock> blocks;
  std::vector<bool> ok;
  parser.feed(bytes, [&](const PacketView& p) {
    REQUIRE(split_fast_status(p, 2, blocks));
    for (const FastStatusBlock& b : blocks) ok.push_back(b.crc_ok);
    CHECK(decode_u16(blocks[2].data) == 0x30);
  });
  CHECK(ok == std::vector<bool>{true, false, true});
}

TEST_CASE("Splitting a FAST reply fails when the sizes do not fit whole blocks", "[bus]") {
  StatusParser parser(Accept::All);
  std::vector<FastStatusBlock> blocks{FastStatusBlock{}};
  parser.feed(concat({hex(kFastReply), hex(kReadStatus)}), [&](const PacketView& p) {
    if (p.is_fast_status()) {
      CHECK_FALSE(split_fast_status(p, 3, blocks));
      CHECK_FALSE(split_fast_status(p, 5, blocks));
      CHECK_FALSE(split_fast_status(p, 100000, blocks));
      const std::array<std::uint16_t, 2> two{4, 4};
      CHECK_FALSE(split_fast_status(p, two, blocks));
      CHECK_FALSE(split_fast_status(p, std::span<const std::uint16_t>{}, blocks));
    } else {
      CHECK_FALSE(split_fast_status(p, 4, blocks));  // not a FAST reply
    }
    CHECK(blocks.empty());
  });
}

TEST_CASE("A FAST reply is not unstuffed even when its data holds FF FF FD FD", "[bus]") {
  const Bytes data = hex("FF FF FD FD");
  const std::array<FastStatusBlock, 2> sent{{{5, 0, data}, {6, 0, data}}};
  Bytes bytes;
  REQUIRE(encode_fast_sync_status(sent, bytes));
  StatusParser parser;
  std::vector<FastStatusBlock> blocks;
  std::vector<std::string> got;
  parser.feed(bytes, [&](const PacketView& p) {
    REQUIRE(split_fast_status(p, 4, blocks));
    for (const FastStatusBlock& b : blocks) {
      CHECK(b.crc_ok);
      got.push_back(to_hex(b.data));
    }
  });
  CHECK(got == std::vector<std::string>{"FF FF FD FD", "FF FF FD FD"});
}

TEST_CASE("Packets parse the same however the bytes are split", "[bus]") {
  const Bytes all = all_reference_packets();
  const std::vector<Parsed> whole = parse(all, Accept::All);
  REQUIRE(whole.size() == kReferencePackets);

  SECTION("split in two at every offset") {
    for (std::size_t split = 0; split <= all.size(); ++split) {
      CAPTURE(split);
      StatusParser parser(Accept::All);
      const std::span<const std::uint8_t> bytes(all);
      std::vector<Parsed> got = feed(parser, bytes.first(split));
      const std::vector<Parsed> rest = feed(parser, bytes.subspan(split));
      got.insert(got.end(), rest.begin(), rest.end());
      CHECK(got == whole);
      CHECK(parser.stats().garbage_bytes == 0);
    }
  }
  SECTION("one byte at a time") {
    StatusParser parser(Accept::All);
    std::vector<Parsed> got;
    for (const std::uint8_t b : all) {
      const std::vector<Parsed> some = feed(parser, std::span<const std::uint8_t>(&b, 1));
      got.insert(got.end(), some.begin(), some.end());
    }
    CHECK(got == whole);
  }
  SECTION("in random chunks") {
    Lcg rng{GENERATE(11u, 12u, 13u, 14u)};
    StatusParser parser(Accept::All);
    std::vector<Parsed> got;
    std::span<const std::uint8_t> rest(all);
    while (!rest.empty()) {
      const std::size_t n = std::min(rest.size(), 1 + rng.below(40));
      const std::vector<Parsed> some = feed(parser, rest.first(n));
      got.insert(got.end(), some.begin(), some.end());
      rest = rest.subspan(n);
    }
    CHECK(got == whole);
  }
}

TEST_CASE("Garbage before and between packets is skipped and counted", "[bus]") {
  const Bytes bytes = concat({hex("00 12 FF FF FD"), hex(kReadStatus), hex("FF FF FF FD 00 55"),
                              hex(kReadStatus), hex("FD FD")});
  StatusParser parser;
  const std::vector<Parsed> packets = feed(parser, bytes);
  CHECK(packets.size() == 2);
  CHECK(parser.stats().garbage_bytes == 5 + 6 + 2);
  CHECK(parser.stats().crc_errors == 0);
  CHECK(parser.buffered() == 0);
  check_accounting(parser);
}

TEST_CASE("A packet with a corrupted CRC is dropped and the good packet after it is parsed",
          "[bus]") {
  Bytes bad = hex(kReadStatus);
  bad.back() ^= 0x01;
  StatusParser parser;
  const std::vector<Parsed> packets = feed(parser, concat({bad, hex(kReadStatus)}));
  REQUIRE(packets.size() == 1);
  CHECK(packets[0].raw == to_hex(hex(kReadStatus)));
  CHECK(parser.stats().crc_errors == 1);
  CHECK(parser.stats().garbage_bytes == bad.size());
  check_accounting(parser);
}

TEST_CASE("A flipped bit anywhere in a packet loses that packet and no other", "[bus]") {
  const Bytes good = hex(kReadStatus);
  const std::size_t index = GENERATE(range(std::size_t{0}, std::size_t{15}));
  const std::uint8_t flip = GENERATE(std::uint8_t{0x01}, std::uint8_t{0x80});
  CAPTURE(index, flip);
  Bytes bytes = good;
  bytes[index] ^= flip;
  // A damaged LEN may announce up to 0x8008 bytes; 1024 bytes of good packets follow, so the
  // parser gives up on that candidate and recovers them all.
  constexpr std::size_t kCopies = 70;
  for (std::size_t i = 0; i < kCopies; ++i) bytes.insert(bytes.end(), good.begin(), good.end());
  StatusParser parser;
  const std::vector<Parsed> packets = feed(parser, bytes);
  CHECK(packets.size() == kCopies);
  CHECK(parser.stats().garbage_bytes == good.size());
  CHECK(parser.buffered() == 0);
  check_accounting(parser);
}

TEST_CASE("A truncated packet followed by a good one loses only the truncated one", "[bus]") {
  const Bytes good = hex(kReadStatus);
  const std::size_t cut = GENERATE(range(std::size_t{1}, std::size_t{15}));
  CAPTURE(cut);
  const Bytes bytes =
      concat({Bytes(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(cut)), good});
  StatusParser parser;
  const std::vector<Parsed> packets = feed(parser, bytes);
  REQUIRE(packets.size() == 1);
  CHECK(packets[0].raw == to_hex(good));
  CHECK(parser.stats().garbage_bytes == cut);
  CHECK(parser.buffered() == 0);
  check_accounting(parser);
}

TEST_CASE("A packet cut off at the end stays buffered until reset", "[bus]") {
  const Bytes good = hex(kReadStatus);
  StatusParser parser;
  CHECK(feed(parser, std::span<const std::uint8_t>(good).first(10)).empty());
  CHECK(parser.buffered() == 10);
  parser.reset();
  CHECK(parser.buffered() == 0);
  CHECK(parser.stats().garbage_bytes == 10);
  CHECK(feed(parser, good).size() == 1);
  check_accounting(parser);
}

TEST_CASE("An announced LEN beyond the largest packet is rejected without waiting", "[bus]") {
  const char* const oversize = GENERATE("FF FF FD 00 01 FF FF", "FF FF FD 00 01 FA 03");
  CAPTURE(oversize);  // 0x03FA = 1018 is one more than fits in kMaxPacketBytes
  StatusParser parser;
  const std::vector<Parsed> packets = feed(parser, concat({hex(oversize), hex(kReadStatus)}));
  CHECK(packets.size() == 1);
  CHECK(parser.stats().bad_lengths == 1);
  CHECK(parser.stats().garbage_bytes == 7);
  check_accounting(parser);
}

TEST_CASE("A packet of exactly the largest size parses", "[bus]") {
  Lcg rng{7};
  Bytes params(kMaxPacketBytes - kMinPacketBytes - 1);
  for (std::uint8_t& b : params) b = rng.byte() & 0x7F;  // no FF, so no stuffing
  Bytes bytes;
  REQUIRE(encode_status(9, 0, params, bytes));
  REQUIRE(bytes.size() == kMaxPacketBytes);
  StatusParser parser;
  const std::vector<Parsed> packets = feed(parser, bytes);
  REQUIRE(packets.size() == 1);
  CHECK(packets[0].params == to_hex(params));
}

TEST_CASE("A LEN too small for its packet kind is rejected", "[bus]") {
  // LEN 2 leaves no room for the instruction; a status with LEN 3 has no error byte.
  Bytes short_status = hex("FF FF FD 00 01 03 00 55");
  const std::uint16_t crc = crc16(short_status);
  append_u16(crc, short_status);
  const Bytes bytes = concat({hex("FF FF FD 00 01 02 00"), short_status, hex(kReadStatus)});
  StatusParser parser(Accept::All);
  const std::vector<Parsed> packets = feed(parser, bytes);
  REQUIRE(packets.size() == 1);
  CHECK(packets[0].raw == to_hex(hex(kReadStatus)));
  CHECK(parser.stats().bad_lengths == 2);
  check_accounting(parser);
}

TEST_CASE("Ids 0xFD and 0xFF cannot start a packet", "[bus]") {
  const std::uint8_t id = GENERATE(std::uint8_t{0xFD}, std::uint8_t{0xFF});
  Bytes bad;
  REQUIRE(encode_status(id, 0, Bytes{1}, bad));
  StatusParser parser;
  CHECK(feed(parser, concat({bad, hex(kReadStatus)})).size() == 1);
  CHECK(parser.stats().garbage_bytes == bad.size());
  CHECK(parser.stats().crc_errors == 0);
}

TEST_CASE("Instruction packets parse in Instructions mode, unstuffed, and status is skipped",
          "[bus]") {
  StatusParser parser(Accept::Instructions);
  const std::vector<Parsed> packets = feed(parser, all_reference_packets());
  REQUIRE(packets.size() == 4);
  CHECK(packets[0] == Parsed{1, 0x01, 0, "", "FF FF FD 00 01 03 00 01 19 4E"});
  CHECK(packets[1].id == 1);
  CHECK(packets[1].instruction == 0x03);
  CHECK(packets[1].params == "74 00 FF FF FD 00");  // Goal Position 0x00FDFFFF
  CHECK(packets[2].id == kBroadcastId);
  CHECK(packets[2].instruction == static_cast<int>(Instruction::SyncWrite));
  CHECK(packets[2].params == "74 00 04 00 01 E8 03 00 00 02 00 08 00 00 03 B8 0B 00 00");
  CHECK(packets[3].instruction == static_cast<int>(Instruction::BulkRead));
  CHECK(parser.stats().skipped_packets == 6);
  CHECK(parser.stats().garbage_bytes == 0);
  check_accounting(parser);
}

TEST_CASE("In Status mode an echoed request is skipped whole, not scanned as garbage", "[bus]") {
  StatusParser parser;
  const std::vector<Parsed> packets =
      feed(parser, concat({hex("FF FF FD 00 01 07 00 02 84 00 04 00 1D 15"), hex(kReadStatus)}));
  CHECK(packets.size() == 1);
  CHECK(parser.stats().skipped_packets == 1);
  CHECK(parser.stats().garbage_bytes == 0);
  CHECK(parse(all_reference_packets()).size() == 6);
}

TEST_CASE("The pop interface hands out packets one at a time", "[bus]") {
  StatusParser parser;
  const Bytes bytes = concat({hex(kReadStatus), hex("00 00"), hex(kReadStatus)});
  CHECK(parser.push(bytes) == bytes.size());
  std::optional<PacketView> first = parser.next();
  REQUIRE(first);
  CHECK(first->id == 1);
  CHECK(to_hex(first->raw) == to_hex(hex(kReadStatus)));
  CHECK(parser.next().has_value());
  CHECK_FALSE(parser.next().has_value());
  CHECK(parser.stats().packets == 2);
  CHECK(parser.stats().garbage_bytes == 2);
}

TEST_CASE("A chunk larger than the buffer is taken whole and every packet in it parsed", "[bus]") {
  Bytes bytes;
  for (int i = 0; i < 300; ++i) {
    const Bytes one = hex(kReadStatus);
    bytes.insert(bytes.end(), one.begin(), one.end());
  }
  StatusParser parser;
  std::size_t count = 0;
  parser.feed(bytes, [&](const PacketView&) { ++count; });
  CHECK(count == 300);
  check_accounting(parser);

  SECTION("push takes only what fits and next() makes room again") {
    StatusParser pop;
    const std::size_t taken = pop.push(bytes);
    CHECK(taken < bytes.size());
    CHECK(pop.push(std::span<const std::uint8_t>(bytes).subspan(taken)) == 0);
    while (pop.next()) {
    }
    CHECK(pop.push(std::span<const std::uint8_t>(bytes).subspan(taken)) > 0);
  }
}

TEST_CASE("Random bytes never grow the buffer and every byte is accounted for", "[bus]") {
  Lcg rng{GENERATE(21u, 22u, 23u)};
  static constexpr std::array<std::uint8_t, 6> kAlphabet{0xFF, 0xFF, 0xFD, 0x00, 0x55, 0x01};
  StatusParser parser(Accept::All);
  Bytes chunk;
  for (int round = 0; round < 2000; ++round) {
    chunk.resize(rng.below(100));
    for (std::uint8_t& b : chunk) b = rng.below(2) ? kAlphabet[rng.below(6)] : rng.byte();
    parser.feed(chunk, [&](const PacketView& p) {
      CHECK(p.raw.size() <= kMaxPacketBytes);
      CHECK(p.body.size() + kMinPacketBytes <= p.raw.size());
    });
    REQUIRE(parser.buffered() < kMaxPacketBytes);
  }
  check_accounting(parser);
}

TEST_CASE("Random status packets survive encoding and parsing unchanged", "[bus]") {
  Lcg rng{GENERATE(31u, 32u, 33u, 34u, 35u)};
  static constexpr std::array<std::uint8_t, 4> kAlphabet{0xFF, 0xFD, 0x00, 0x55};
  Bytes stream;
  std::vector<Parsed> expected;
  for (int i = 0; i < 50; ++i) {
    const auto id = static_cast<std::uint8_t>(rng.below(kMaxServoId + 1));
    const std::uint8_t error = rng.byte();
    Bytes params(rng.below(60));
    for (std::uint8_t& b : params) b = kAlphabet[rng.below(kAlphabet.size())];
    const std::size_t start = stream.size();
    REQUIRE(encode_status(id, error, params, stream));
    expected.push_back({id, 0x55, error, to_hex(params),
                        to_hex(std::span<const std::uint8_t>(stream).subspan(start))});
    // Garbage without FF can never complete a header, so it cannot swallow the next packet.
    for (std::size_t g = rng.below(5); g > 0; --g) stream.push_back(rng.byte() & 0x7F);
  }
  CHECK(parse(stream) == expected);
}
