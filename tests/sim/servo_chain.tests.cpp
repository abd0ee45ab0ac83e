#include "snake/sim/servo_chain.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <utility>
#include <vector>

#include "../bus/hex.hpp"
#include "snake/bus/protocol.hpp"
#include "snake/bus/status_parser.hpp"
#include "snake/sim/simulated_servo.hpp"

using namespace snake::sim;
namespace dxl2 = snake::dxl2;
namespace xs = snake::dxl2::xseries;
using Catch::Matchers::WithinAbs;
using snake::testing::hex;
using snake::testing::to_hex;

namespace {

using Bytes = std::vector<std::uint8_t>;

struct Reply {
  int id = 0;
  int error = 0;
  Bytes params;
};

/// A controller's view of the chain: send a request, wait until every reply is through, parse.
class Controller {
 public:
  explicit Controller(ChainConfig config) : chain(std::move(config)) {}

  std::vector<Reply> transact(const Bytes& request) {
    chain.feed(request, t);
    raw.clear();
    while (const std::optional<double> ready = chain.next_ready_s()) {
      t = std::max(t, *ready);
      chain.pop_ready(t, raw);
    }
    std::vector<Reply> replies;
    parser.feed(raw, [&](const dxl2::PacketView& p) {
      const auto params = p.params();
      replies.push_back({p.id, p.error(), Bytes(params.begin(), params.end())});
    });
    t += 0.001;  // the controller's turnaround before its next request
    return replies;
  }

  void wait(double seconds) {
    t += seconds;
    chain.advance(t);
  }

  SimulatedServoChain chain;
  dxl2::StatusParser parser{dxl2::Accept::Status};
  Bytes raw;  // the bytes of the last transaction's replies
  double t = 0.0;
};

SimulatedServoConfig quick_servo() {
  SimulatedServoConfig config;
  config.return_delay_2us = 0;
  config.boot_time_s = 0.0;
  return config;
}

ChainConfig chain_of(std::initializer_list<std::uint8_t> ids,
                     const SimulatedServoConfig& base = quick_servo()) {
  const std::vector<std::uint8_t> list(ids);
  return make_chain_config(list, base);
}

Bytes ping(std::uint8_t id) {
  Bytes out;
  dxl2::encode_ping(id, out);
  return out;
}

Bytes read(std::uint8_t id, dxl2::ControlItem item) {
  Bytes out;
  dxl2::encode_read(id, item.address, item.size, out);
  return out;
}

Bytes write(std::uint8_t id, dxl2::ControlItem item, std::int64_t value) {
  Bytes data;
  for (std::uint16_t b = 0; b < item.size; ++b) {
    data.push_back(
        static_cast<std::uint8_t>((static_cast<std::uint64_t>(value) >> (8 * b)) & 0xFF));
  }
  Bytes out;
  REQUIRE(dxl2::encode_write(id, item.address, data, out));
  return out;
}

Bytes reboot(std::uint8_t id) {
  Bytes out;
  dxl2::encode_reboot(id, out);
  return out;
}

Bytes sync_read(dxl2::ControlItem item, const std::vector<std::uint8_t>& ids, bool fast = false) {
  Bytes out;
  if (fast) {
    REQUIRE(dxl2::encode_fast_sync_read(item.address, item.size, ids, out));
  } else {
    REQUIRE(dxl2::encode_sync_read(item.address, item.size, ids, out));
  }
  return out;
}

std::vector<int> ids_of(const std::vector<Reply>& replies) {
  std::vector<int> ids;
  for (const Reply& r : replies) ids.push_back(r.id);
  return ids;
}

std::int32_t position_of(const Reply& reply) {
  REQUIRE(reply.params.size() == 4);
  return dxl2::decode_i32(reply.params);
}

}  // namespace

TEST_CASE("PING id 1 is answered with the codec's status for model and firmware", "[bus]") {
  Controller c(chain_of({1}));
  c.transact(ping(1));
  Bytes expected;
  REQUIRE(dxl2::encode_status(1, 0, std::array<std::uint8_t, 3>{0xFC, 0x03, 46}, expected));
  CHECK(to_hex(c.raw) == to_hex(expected));
  CHECK(to_hex(c.raw) == "FF FF FD 00 01 07 00 55 00 FC 03 2E 1D 43");

  SimulatedServoConfig old = quick_servo();
  old.model = "xl430-w250";
  old.firmware_version = 44;
  Controller xl(chain_of({5}, old));
  const std::vector<Reply> replies = xl.transact(ping(5));
  REQUIRE(replies.size() == 1);
  CHECK(replies[0].id == 5);
  CHECK(replies[0].params == Bytes{0x24, 0x04, 44});  // 1060
}

TEST_CASE("A broadcast PING is answered by every servo in id order", "[bus]") {
  Controller c(chain_of({9, 2, 5}));
  const std::vector<Reply> replies = c.transact(ping(dxl2::kBroadcastId));
  CHECK(ids_of(replies) == std::vector<int>{2, 5, 9});
  CHECK(c.chain.counters().requests == 1);
  CHECK(c.chain.counters().replies == 3);
  // An id nobody has gets nothing.
  CHECK(c.transact(ping(4)).empty());
}

TEST_CASE(
    "A READ after a WRITE of Goal Position shows the servo moving within its profile and "
    "then at the goal",
    "[bus]") {
  Controller c(chain_of({1}));
  REQUIRE(c.transact(write(1, xs::kProfileAcceleration, 50)).size() == 1);
  REQUIRE(c.transact(write(1, xs::kProfileVelocity, 100)).size() == 1);  // 1563 ticks/s
  REQUIRE(c.transact(write(1, xs::kTorqueEnable, 1)).size() == 1);
  const std::vector<Reply> written = c.transact(write(1, xs::kGoalPosition, 3548));
  REQUIRE(written.size() == 1);
  CHECK(written[0].error == 0);
  CHECK(written[0].params.empty());

  const double start = c.t;
  std::int32_t previous = 2048;
  int moving_samples = 0;
  double largest_step = 0.0;
  while (c.t < start + 2.0) {
    c.wait(0.02);
    const std::vector<Reply> replies = c.transact(read(1, xs::kPresentPosition));
    REQUIRE(replies.size() == 1);
    const std::int32_t now = position_of(replies[0]);
    CHECK(now >= previous);
    if (now > previous) ++moving_samples;
    largest_step = std::max(largest_step, static_cast<double>(now - previous));
    previous = now;
    const std::vector<Reply> velocity = c.transact(read(1, xs::kPresentVelocity));
    REQUIRE(velocity.size() == 1);
    CHECK(dxl2::decode_i32(velocity[0].params) <= 100);
  }
  CHECK(moving_samples > 20);
  // Each sample is 20 ms plus two transactions apart: never faster than the profile allows.
  CHECK(largest_step <= 1563.3 * 0.0225);
  CHECK(std::abs(previous - 3548) <= 23);  // within 2 degrees
}

TEST_CASE("Writing EEPROM through the bus with torque on gets an access error", "[bus]") {
  Controller c(chain_of({1}));
  REQUIRE(c.transact(write(1, xs::kTorqueEnable, 1)).size() == 1);
  const std::vector<Reply> replies = c.transact(write(1, xs::kOperatingMode, 4));
  REQUIRE(replies.size() == 1);
  CHECK(dxl2::status_error(static_cast<std::uint8_t>(replies[0].error)) ==
        dxl2::StatusError::Access);
  const std::vector<Reply> mode = c.transact(read(1, xs::kOperatingMode));
  REQUIRE(mode.size() == 1);
  CHECK(mode[0].params == Bytes{3});
}

TEST_CASE("SYNC_READ replies come in the listed order with each servo's own id", "[bus]") {
  Controller c(chain_of({3, 4, 7}));
  c.chain.servo(3)->set_present_position(166);
  c.chain.servo(7)->set_present_position(2079);
  c.chain.servo(4)->set_present_position(1023);
  const std::vector<Reply> replies = c.transact(sync_read(xs::kPresentPosition, {3, 7, 4}));
  REQUIRE(ids_of(replies) == std::vector<int>{3, 7, 4});
  CHECK(position_of(replies[0]) == 166);
  CHECK(position_of(replies[1]) == 2079);
  CHECK(position_of(replies[2]) == 1023);
  CHECK(c.parser.stats().crc_errors == 0);
}

TEST_CASE("FAST_SYNC_READ of ids 3 7 4 equals the reference reply byte for byte", "[bus]") {
  Controller c(chain_of({3, 4, 7}));
  c.chain.servo(3)->set_present_position(166);
  c.chain.servo(7)->set_present_position(2079);
  c.chain.servo(4)->set_present_position(1023);
  const Bytes request = sync_read(xs::kPresentPosition, {3, 7, 4}, true);
  REQUIRE(to_hex(request) == "FF FF FD 00 FE 0A 00 8A 84 00 04 00 03 07 04 20 F2");
  c.transact(request);
  CHECK(to_hex(c.raw) ==
        "FF FF FD 00 FE 19 00 55 00 03 A6 00 00 00 84 08 00 07 1F 08 00 00 16 CA 00 04 FF 03 "
        "00 00 D1 9E");
}

TEST_CASE("A FAST_SYNC_READ reply splits into one block per servo with valid CRCs", "[bus]") {
  Controller c(chain_of({3, 4, 7}));
  c.wait(0.3);
  c.transact(sync_read({126, 21}, {3, 7, 4}, true));
  dxl2::StatusParser parser;
  int packets = 0;
  parser.feed(c.raw, [&](const dxl2::PacketView& p) {
    ++packets;
    REQUIRE(p.is_fast_status());
    std::vector<dxl2::FastStatusBlock> blocks;
    REQUIRE(dxl2::split_fast_status(p, 21, blocks));
    REQUIRE(blocks.size() == 3);
    CHECK(blocks[0].id == 3);
    CHECK(blocks[1].id == 7);
    CHECK(blocks[2].id == 4);
    for (const dxl2::FastStatusBlock& b : blocks) {
      CHECK(b.crc_ok);
      CHECK(b.error == 0);
      CHECK(dxl2::decode_i32(b.data, 6) == 2048);  // Present Position at 132
      CHECK(b.data[20] == 28);                     // Present Temperature at 146
    }
  });
  CHECK(packets == 1);
  CHECK(parser.stats().crc_errors == 0);
}

TEST_CASE("Servos with firmware before 45 do not answer FAST_SYNC_READ but answer SYNC_READ",
          "[bus]") {
  SimulatedServoConfig old = quick_servo();
  old.firmware_version = 44;
  Controller c(chain_of({1, 2}, old));
  CHECK(c.transact(sync_read(xs::kPresentPosition, {1, 2}, true)).empty());
  CHECK(c.chain.queued_replies() == 0);
  CHECK(ids_of(c.transact(sync_read(xs::kPresentPosition, {1, 2}))) == std::vector<int>{1, 2});
}

TEST_CASE("A silent id is missing from SYNC_READ and FAST_SYNC_READ while the others answer",
          "[bus]") {
  ChainConfig config = chain_of({1, 2, 3});
  config.faults.silent_ids = {2};
  Controller c(std::move(config));
  CHECK(ids_of(c.transact(sync_read(xs::kPresentPosition, {1, 2, 3}))) == std::vector<int>{1, 3});
  CHECK(c.transact(ping(2)).empty());
  // A silent servo still obeys.
  CHECK(c.transact(write(2, xs::kLed, 1)).empty());
  CHECK(c.chain.servo(2)->control_table()[xs::kLed.address] == 1);

  const std::vector<Reply> fast = c.transact(sync_read(xs::kPresentPosition, {1, 2, 3}, true));
  REQUIRE(fast.size() == 1);
  dxl2::StatusParser parser;
  parser.feed(c.raw, [&](const dxl2::PacketView& p) {
    std::vector<dxl2::FastStatusBlock> blocks;
    REQUIRE(dxl2::split_fast_status(p, 4, blocks));
    REQUIRE(blocks.size() == 2);
    CHECK(blocks[0].id == 1);
    CHECK(blocks[1].id == 3);
    CHECK(blocks[0].crc_ok);
  });

  c.chain.faults().silent_ids.clear();
  CHECK(ids_of(c.transact(sync_read(xs::kPresentPosition, {1, 2, 3}))) ==
        std::vector<int>{1, 2, 3});
}

TEST_CASE("Drop probability one gives no replies", "[bus]") {
  ChainConfig config = chain_of({1, 2});
  config.faults.drop_probability = 1.0;
  Controller c(std::move(config));
  for (int i = 0; i < 20; ++i) {
    CHECK(c.transact(ping(1)).empty());
    CHECK(c.transact(sync_read(xs::kPresentPosition, {1, 2})).empty());
  }
  CHECK(c.chain.counters().requests == 40);
  CHECK(c.chain.counters().dropped == 60);
  CHECK(c.chain.counters().replies == 0);
}

TEST_CASE("Drop probability one half with a fixed seed gives a repeatable count", "[bus]") {
  const auto count = [](std::uint64_t seed) {
    ChainConfig config = chain_of({1});
    config.seed = seed;
    config.faults.drop_probability = 0.5;
    Controller c(std::move(config));
    int answered = 0;
    for (int i = 0; i < 200; ++i) answered += static_cast<int>(c.transact(ping(1)).size());
    CHECK(c.chain.counters().dropped + c.chain.counters().replies == 200);
    return answered;
  };
  const int first = count(1234);
  CHECK(first == count(1234));
  CHECK(first > 70);
  CHECK(first < 130);
}

TEST_CASE("Corrupted replies fail the parser's CRC check", "[bus]") {
  ChainConfig config = chain_of({1, 2, 3});
  config.faults.corrupt_probability = 1.0;
  Controller c(std::move(config));
  for (int i = 0; i < 30; ++i) {
    CHECK(c.transact(ping(1)).empty());
    CHECK(c.transact(sync_read(xs::kPresentPosition, {1, 2, 3}, true)).empty());
  }
  CHECK(c.chain.counters().corrupted == 60);
  CHECK(c.chain.counters().replies == 60);
  CHECK(c.parser.stats().crc_errors == 60);
  CHECK(c.parser.stats().packets == 0);
}

TEST_CASE("A PING status is ready after its wire time at 1 Mbps", "[bus]") {
  SimulatedServoChain chain(chain_of({1}));
  chain.feed(ping(1), 1.0);
  REQUIRE(chain.next_ready_s().has_value());
  CHECK_THAT(*chain.next_ready_s(), WithinAbs(1.0 + 140e-6, 1e-12));  // 14 bytes x 10 us
  CHECK_THAT(chain.peek_reply()->start_s, WithinAbs(1.0, 1e-12));
  Bytes out;
  chain.pop_ready(1.0 + 139e-6, out);
  CHECK(out.empty());
  chain.pop_ready(1.0 + 140e-6, out);
  CHECK(out.size() == 14);
  CHECK_FALSE(chain.next_ready_s().has_value());

  // The factory Return Delay Time (500 us) and an adapter's latency come first.
  ChainConfig slow = make_chain_config(std::vector<std::uint8_t>{1});
  slow.baud_bps = 57600;
  slow.faults.extra_latency_s = 0.002;
  SimulatedServoChain factory(std::move(slow));
  factory.feed(ping(1), 2.0);
  REQUIRE(factory.peek_reply() != nullptr);
  CHECK_THAT(factory.peek_reply()->start_s, WithinAbs(2.0 + 0.002 + 500e-6, 1e-12));
  CHECK_THAT(factory.peek_reply()->ready_s,
             WithinAbs(2.0 + 0.002 + 500e-6 + 140.0 / 57600.0, 1e-12));
}

TEST_CASE("Return delay adds up per servo in SYNC_READ but is paid once in FAST_SYNC_READ",
          "[bus]") {
  SimulatedServoConfig factory;  // Return Delay Time 250 = 500 us
  factory.boot_time_s = 0.0;
  SimulatedServoChain chain(chain_of({1, 2, 3}, factory));
  chain.feed(sync_read(xs::kPresentPosition, {1, 2, 3}), 1.0);
  REQUIRE(chain.queued_replies() == 3);
  double end = 1.0;
  for (int i = 0; i < 3; ++i) {
    const std::optional<QueuedReply> reply = chain.pop_reply();
    REQUIRE(reply.has_value());
    CHECK(reply->bytes.size() == 15);
    CHECK_THAT(reply->start_s, WithinAbs(end + 500e-6, 1e-12));
    CHECK_THAT(reply->ready_s, WithinAbs(end + 500e-6 + 150e-6, 1e-12));
    end = reply->ready_s;
  }
  CHECK_THAT(end, WithinAbs(1.0 + 3 * 650e-6, 1e-12));

  chain.feed(sync_read(xs::kPresentPosition, {1, 2, 3}, true), 2.0);
  REQUIRE(chain.queued_replies() == 1);
  const QueuedReply* fast = chain.peek_reply();
  CHECK(fast->bytes.size() == 8 + 3 * 8);
  CHECK_THAT(fast->start_s, WithinAbs(2.0 + 500e-6, 1e-12));
  CHECK_THAT(fast->ready_s, WithinAbs(2.0 + 500e-6 + 320e-6, 1e-12));
}

TEST_CASE("Broadcast WRITE SYNC_WRITE and REBOOT get no reply but take effect", "[bus]") {
  Controller c(chain_of({1, 2, 3}));
  CHECK(c.transact(write(dxl2::kBroadcastId, xs::kTorqueEnable, 1)).empty());
  for (const SimulatedServo& s : c.chain.servos()) CHECK(s.torque_enabled());

  const std::vector<std::uint8_t> ids{1, 2, 3};
  Bytes goals;
  for (const std::int32_t g : {1000, 2048, 3000}) dxl2::append_i32(g, goals);
  Bytes request;
  REQUIRE(dxl2::encode_sync_write(xs::kGoalPosition.address, 4, ids, goals, request));
  REQUIRE(to_hex(request) ==
          "FF FF FD 00 FE 16 00 83 74 00 04 00 01 E8 03 00 00 02 00 08 00 00 "
          "03 B8 0B 00 00 13 3F");
  CHECK(c.transact(request).empty());
  CHECK(c.chain.servo(1)->goal_position_ticks() == 1000);
  CHECK(c.chain.servo(2)->goal_position_ticks() == 2048);
  CHECK(c.chain.servo(3)->goal_position_ticks() == 3000);

  CHECK(c.transact(reboot(dxl2::kBroadcastId)).empty());
  for (const SimulatedServo& s : c.chain.servos()) CHECK_FALSE(s.torque_enabled());
  CHECK(c.chain.counters().replies == 0);
  CHECK(c.chain.counters().requests == 3);
}

TEST_CASE("BULK_WRITE and BULK_READ address each servo's own item", "[bus]") {
  Controller c(chain_of({1, 2}));
  // BULK_WRITE: id 1 LED = 1, id 2 Profile Velocity = 77.
  const Bytes params{1, 65, 0, 1, 0, 1, 2, 112, 0, 4, 0, 77, 0, 0, 0};
  Bytes request;
  REQUIRE(
      dxl2::encode_instruction(dxl2::kBroadcastId, dxl2::Instruction::BulkWrite, params, request));
  CHECK(c.transact(request).empty());

  const std::array<dxl2::BulkReadEntry, 2> entries{{{2, 112, 4}, {1, 65, 1}}};
  request.clear();
  REQUIRE(dxl2::encode_bulk_read(entries, request));
  const std::vector<Reply> replies = c.transact(request);
  REQUIRE(ids_of(replies) == std::vector<int>{2, 1});
  CHECK(dxl2::decode_u32(replies[0].params) == 77);
  CHECK(replies[1].params == Bytes{1});

  // The reference BULK_READ: Present Input Voltage of 1, Present Temperature of 2.
  const std::vector<Reply> reference =
      c.transact(hex("FF FF FD 00 FE 0D 00 92 01 90 00 02 00 02 92 00 01 00 1A 05"));
  REQUIRE(ids_of(reference) == std::vector<int>{1, 2});
  CHECK(dxl2::decode_u16(reference[0].params) == 120);
  CHECK(reference[1].params == Bytes{28});

  request.clear();
  REQUIRE(dxl2::encode_fast_bulk_read(entries, request));
  c.transact(request);
  dxl2::StatusParser parser;
  parser.feed(c.raw, [&](const dxl2::PacketView& p) {
    std::vector<dxl2::FastStatusBlock> blocks;
    REQUIRE(dxl2::split_fast_status(p, std::array<std::uint16_t, 2>{4, 1}, blocks));
    CHECK(blocks[0].id == 2);
    CHECK(blocks[0].crc_ok);
    CHECK(dxl2::decode_u32(blocks[0].data) == 77);
    CHECK(blocks[1].id == 1);
  });
  CHECK(parser.stats().packets == 1);
}

TEST_CASE("Status Return Level decides which instructions are answered", "[bus]") {
  Controller c(chain_of({1}));
  CHECK(c.transact(write(1, xs::kStatusReturnLevel, 1)).empty());  // applied, then level 1
  CHECK(c.transact(write(1, xs::kLed, 1)).empty());
  CHECK(c.transact(read(1, xs::kLed)).size() == 1);
  CHECK(c.transact(sync_read(xs::kLed, {1})).size() == 1);
  CHECK(c.transact(ping(1)).size() == 1);
  CHECK(c.transact(write(1, xs::kStatusReturnLevel, 0)).empty());
  CHECK(c.transact(read(1, xs::kLed)).empty());
  CHECK(c.transact(sync_read(xs::kLed, {1}, true)).empty());
  CHECK(c.transact(ping(1)).size() == 1);
  CHECK(c.transact(write(1, xs::kStatusReturnLevel, 2)).size() == 1);
}

TEST_CASE("Overheating sets the alert bit on every reply until REBOOT brings torque back",
          "[bus]") {
  Controller c(chain_of({1, 2}));
  REQUIRE(c.transact(write(dxl2::kBroadcastId, xs::kTorqueEnable, 1)).empty());
  c.chain.servo(1)->force_overheat();
  c.wait(5.0);

  const std::vector<Reply> status = c.transact(read(1, xs::kHardwareErrorStatus));
  REQUIRE(status.size() == 1);
  CHECK(status[0].error == dxl2::kAlertBit);
  CHECK(status[0].params == Bytes{0x04});
  CHECK(c.transact(read(1, xs::kTorqueEnable))[0].params == Bytes{0});
  CHECK(c.transact(ping(1))[0].error == dxl2::kAlertBit);
  const std::vector<Reply> sync = c.transact(sync_read(xs::kPresentTemperature, {1, 2}));
  REQUIRE(sync.size() == 2);
  CHECK(sync[0].error == dxl2::kAlertBit);
  CHECK(sync[0].params[0] > 80);
  CHECK(sync[1].error == 0);  // the other servo is fine
  CHECK(c.transact(write(1, xs::kTorqueEnable, 1))[0].error == dxl2::kAlertBit);
  CHECK(c.transact(read(1, xs::kTorqueEnable))[0].params == Bytes{0});

  // Cooled down, REBOOT clears it; its own status still shows the alert.
  c.chain.servo(1)->set_temperature_c(45.0);
  const std::vector<Reply> rebooted = c.transact(reboot(1));
  REQUIRE(rebooted.size() == 1);
  CHECK(rebooted[0].error == dxl2::kAlertBit);
  CHECK(c.transact(ping(1))[0].error == 0);
  CHECK(c.transact(read(1, xs::kHardwareErrorStatus))[0].params == Bytes{0});
  CHECK(c.transact(write(1, xs::kTorqueEnable, 1))[0].error == 0);
  CHECK(c.transact(read(1, xs::kTorqueEnable))[0].params == Bytes{1});
}

TEST_CASE("A servo does not hear the bus while it reboots", "[bus]") {
  SimulatedServoConfig config = quick_servo();
  config.boot_time_s = 0.1;
  Controller c(chain_of({1}, config));
  REQUIRE(c.transact(reboot(1)).size() == 1);
  CHECK(c.transact(ping(1)).empty());
  c.wait(0.05);
  CHECK(c.transact(ping(1)).empty());
  c.wait(0.06);
  CHECK(c.transact(ping(1)).size() == 1);
}

TEST_CASE("A servo set to another baud rate drops off the bus", "[bus]") {
  Controller c(chain_of({1, 2}));
  CHECK(c.chain.servo(1)->baud_rate_code() == 3);               // taken from the bus
  REQUIRE(c.transact(write(1, xs::kBaudRate, 1)).size() == 1);  // replied at the old rate
  CHECK(ids_of(c.transact(ping(dxl2::kBroadcastId))) == std::vector<int>{2});
}

TEST_CASE("Requests fed one byte at a time are handled like whole packets", "[bus]") {
  SimulatedServoChain chain(chain_of({1}));
  const Bytes request = read(1, xs::kPresentPosition);
  double t = 0.0;
  for (const std::uint8_t b : request) {
    t += 10e-6;
    chain.feed(std::span<const std::uint8_t>(&b, 1), t);
  }
  REQUIRE(chain.queued_replies() == 1);
  CHECK_THAT(chain.peek_reply()->ready_s, WithinAbs(t + 150e-6, 1e-12));
  CHECK(to_hex(chain.peek_reply()->bytes) ==
        to_hex(hex("FF FF FD 00 01 08 00 55 00 00 08 00 00 1C 38")));
}

TEST_CASE("A request whose bytes come more than 1.5 ms apart is dropped", "[bus]") {
  SimulatedServoChain chain(chain_of({1}));
  const Bytes request = ping(1);
  const std::span<const std::uint8_t> bytes(request);
  chain.feed(bytes.first(4), 1.0);
  chain.feed(bytes.subspan(4), 1.002);
  CHECK(chain.queued_replies() == 0);
  CHECK(chain.counters().requests == 0);
  chain.feed(bytes.first(4), 1.003);
  chain.feed(bytes.subspan(4), 1.0031);
  CHECK(chain.queued_replies() == 1);
}

TEST_CASE("An unknown instruction to one servo gets an instruction error", "[bus]") {
  Controller c(chain_of({1}));
  Bytes request;
  REQUIRE(dxl2::encode_instruction(1, static_cast<dxl2::Instruction>(0x42), {}, request));
  const std::vector<Reply> replies = c.transact(request);
  REQUIRE(replies.size() == 1);
  CHECK(dxl2::status_error(static_cast<std::uint8_t>(replies[0].error)) ==
        dxl2::StatusError::Instruction);
  request.clear();
  REQUIRE(dxl2::encode_instruction(dxl2::kBroadcastId, static_cast<dxl2::Instruction>(0x42), {},
                                   request));
  CHECK(c.transact(request).empty());
}

TEST_CASE("The same seed and the same inputs give the same bytes", "[bus]") {
  const auto run = [](std::uint64_t seed) {
    ChainConfig config = chain_of({1, 2, 3});
    config.seed = seed;
    config.faults.drop_probability = 0.2;
    config.faults.corrupt_probability = 0.2;
    Controller c(std::move(config));
    c.transact(write(dxl2::kBroadcastId, xs::kTorqueEnable, 1));
    c.chain.servo(2)->set_load_ma(300.0);
    Bytes all;
    for (int i = 0; i < 100; ++i) {
      c.transact(write(static_cast<std::uint8_t>(1 + i % 3), xs::kGoalPosition, 1000 + 20 * i));
      all.insert(all.end(), c.raw.begin(), c.raw.end());
      c.transact(sync_read({126, 10}, {1, 2, 3}, i % 2 == 0));
      all.insert(all.end(), c.raw.begin(), c.raw.end());
      c.wait(0.01);
    }
    return all;
  };
  const Bytes first = run(99);
  CHECK(first.size() > 1000);
  CHECK(first == run(99));
  CHECK(first != run(100));
}
