#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <random>
#include <span>
#include <vector>

#include "snake/bus/protocol.hpp"
#include "snake/bus/protocol1.hpp"
#include "snake/bus/status_parser.hpp"
#include "snake/sim/simulated_servo.hpp"

namespace snake::sim {

/// Faults a SimulatedServoChain injects into its replies. May be changed between calls.
struct ChainFaults {
  /// Chance that a reply a servo would send is lost (it still takes its time on the wire).
  double drop_probability = 0.0;
  /// Chance that one byte of a sent reply (after the instruction byte, so the packet still
  /// frames) has one bit flipped: its CRC then fails.
  double corrupt_probability = 0.0;
  /// Servos that never answer. They still hear and obey (a broken TX line), so a WRITE to
  /// one still takes effect.
  std::vector<std::uint8_t> silent_ids;
  /// Seconds added once per request before its first reply (an adapter's latency).
  double extra_latency_s = 0.0;
  /// Servos that store every Indirect Address written to them one byte further on (a firmware
  /// or control table that maps differently): what they return through Indirect Data is not
  /// what was asked, and a read-back of the mapping shows it.
  std::vector<std::uint8_t> mismapped_ids;
};

/// How a SimulatedServoChain starts.
struct ChainConfig {
  /// The servos, in their bus order (ids may come in any order). A servo whose baud_rate_code
  /// is unset runs at the bus's rate.
  std::vector<SimulatedServoConfig> servos;
  /// The bus's bit rate: it times the replies (10 bits per byte) and decides which servos hear
  /// (those whose Baud Rate item gives this rate).
  int baud_bps = 1000000;
  /// Seeds the faults and each servo's noise: same seed, same inputs, same bytes.
  std::uint64_t seed = 1;
  /// The clock value at which the servos power on (the caller's clock, seconds).
  double start_s = 0.0;
  /// A partly received request is dropped when its next bytes come later than this, as the
  /// firmware does after 1.5 ms; 0 disables it.
  double inter_byte_timeout_s = 1.5e-3;
  ChainFaults faults;
  /// 2.0: the servos speak Protocol 2.0 (X-series). 1.0: they speak Protocol 1.0 and each
  /// SimulatedServoConfig::model must be a Protocol 1.0 model of the table (AX, MX in 1.0);
  /// see SimulatedServoChain for how those are simulated.
  double protocol_version = 2.0;
};

/// A config with one default servo per id (each taking `base` with its id set).
ChainConfig make_chain_config(std::span<const std::uint8_t> ids,
                              const SimulatedServoConfig& base = {});

/// One reply on its way to the controller: its first byte goes on the wire at start_s, its last
/// is through at ready_s (start_s + bytes * 10 / baud). Times on the caller's clock.
struct QueuedReply {
  double start_s = 0.0;
  double ready_s = 0.0;
  std::vector<std::uint8_t> bytes;
};

/// What a SimulatedServoChain has done since it started.
struct ChainCounters {
  std::uint64_t requests = 0;   ///< instruction packets received with a good CRC
  std::uint64_t replies = 0;    ///< replies queued for the wire, corrupted ones included
  std::uint64_t dropped = 0;    ///< replies lost to drop_probability
  std::uint64_t corrupted = 0;  ///< replies sent with a flipped byte
};

/// Several simulated servos on one half-duplex Protocol 2.0 bus: the server side of the wire.
/// The controller's bytes go in through feed(); the servos' replies come out, each at the time
/// it would be complete on the wire, through pop_ready() (or peek_reply()/pop_reply() to pace
/// bytes at the wire rate). Deterministic: no wall clock, one std::mt19937_64 seeded from
/// ChainConfig::seed. Not thread-safe: one thread drives it.
///
/// Instructions: PING (broadcast: every listening servo in ascending id order), READ, WRITE,
/// REG_WRITE, ACTION, FACTORY_RESET, REBOOT, SYNC_READ, SYNC_WRITE, FAST_SYNC_READ, BULK_READ,
/// BULK_WRITE, FAST_BULK_READ. Unicast unknown instructions get an instruction error;
/// broadcast WRITE, SYNC/BULK_WRITE, REG_WRITE, ACTION and REBOOT get no reply. Status Return
/// Level: 0 only PING answers, 1 PING and the reads, 2 everything.
///
/// Timing: a request's replies start after it ends (`now_s` of the feed() that completed it)
/// plus extra_latency_s once. Each reply then waits its servo's Return Delay Time after the
/// previous reply's end, so with SYNC_READ, BULK_READ and broadcast PING the delays add up per
/// servo; a FAST reply pays one Return Delay Time, that of its first block's servo. A reply
/// never starts before the previous one has left the wire.
///
/// Missing servos: a silent, deaf (booting, other baud rate) or non-answering servo takes no
/// wire time in SYNC_READ/BULK_READ: the next one answers at once. In a FAST reply its block is
/// left out (the reply has fewer blocks than ids asked for, so the controller sees which is
/// missing by the ids); servos with firmware before 45 do not take part in FAST reads at all
/// (no FAST reply when none can). A dropped reply is lost but keeps its wire time.
///
/// Protocol 1.0 (ChainConfig::protocol_version 1.0, protocol1_chain.cpp): each servo's mechanism
/// is the X-series simulation of the XL430-W250 (a load sensor, 1.5 N m, 57 rpm: the AX-12A's
/// figures), so positions, loads and temperatures follow the same physics, and
/// SimulatedServo::present_position_ticks() and the config's initial_position_ticks stay in its
/// 4096-per-turn ticks. In front of it sits the model's Protocol 1.0 control table (0..49 on AX,
/// 0..73 on MX): Model Number, ID, Return Delay Time, Torque Enable, LED, Goal Position (checked
/// against the Angle Limits: an angle limit error), Moving Speed, Present Position, Speed, Load
/// (sign-magnitude), Voltage, Temperature and Moving map onto the mechanism, the other items are
/// stored. The status error byte carries input voltage, overheating and overload from the
/// mechanism's hardware errors, which a write of Torque Enable 1 clears (there is no REBOOT; a
/// lasting cause latches them again at once). PING,
/// READ, WRITE, SYNC_WRITE and (MX only) BULK_READ are served, others get an instruction error.
/// A BULK_READ is answered in order until the first servo that does not answer: each servo
/// waits for the reply before its own, as the firmware does. Broadcast PING is not answered;
/// two servos with one id answer together, which the controller receives garbled.
class SimulatedServoChain {
 public:
  explicit SimulatedServoChain(ChainConfig config);

  /// Bytes from the controller, in any chunks; `now_s` is when the last of them arrived (the
  /// caller's clock, never going back). Before each packet is handled all servos advance to
  /// `now_s`.
  void feed(std::span<const std::uint8_t> bytes, double now_s);
  /// Runs the servos' physics up to `now_s` without traffic.
  void advance(double now_s);

  /// When the next queued reply is complete on the wire, or nothing when none is queued.
  std::optional<double> next_ready_s() const;
  /// Appends to `out` the bytes of every queued reply with ready_s <= now_s, in order.
  void pop_ready(double now_s, std::vector<std::uint8_t>& out);
  /// The next queued reply (valid until the chain is next called), or nullptr.
  const QueuedReply* peek_reply() const;
  /// Takes the next queued reply whatever its time, or nothing.
  std::optional<QueuedReply> pop_reply();
  std::size_t queued_replies() const { return replies_.size(); }

  /// The servo answering to `id` now (the first in bus order if two share it), or nullptr.
  SimulatedServo* servo(std::uint8_t id);
  const SimulatedServo* servo(std::uint8_t id) const;
  std::span<SimulatedServo> servos() { return servos_; }
  std::span<const SimulatedServo> servos() const { return servos_; }

  ChainFaults& faults() { return faults_; }
  const ChainFaults& faults() const { return faults_; }
  const ChainCounters& counters() const { return counters_; }
  /// The request parser's counters (CRC errors and garbage in what the controller sent).
  const dxl2::ParserStats& request_stats() const { return parser_.stats(); }
  int baud_bps() const { return baud_bps_; }
  /// The chain's clock: the latest `now_s` it was given (start_s before that).
  double now_s() const { return now_s_; }
  /// Seconds `bytes` bytes take on this bus (8N1: 10 bits each).
  double wire_time_s(std::size_t bytes) const;

  /// The protocol the servos speak (ChainConfig::protocol_version).
  double protocol_version() const { return protocol1_ ? 1.0 : 2.0; }
  /// The Protocol 1.0 model servo `index` (bus order) presents, or nullptr on a 2.0 chain.
  const ServoModelInfo* protocol1_model(std::size_t index) const;
  /// Protocol 1.0: the request parser's counters.
  const dxl1::ParserStats& protocol1_request_stats() const { return parser1_.stats(); }

 private:
  /// What a Protocol 1.0 servo has beyond its mechanism: its model and its own control table.
  struct Protocol1Face {
    const ServoModelInfo* model = nullptr;
    std::vector<std::uint8_t> table;
  };
  /// One reply a servo builds for the request being handled.
  struct Outgoing {
    std::uint8_t id = 0;
    double return_delay_s = 0.0;
    std::vector<std::uint8_t> bytes;
  };

  void handle(const dxl2::PacketView& packet);
  void handle_ping(std::uint8_t id);
  void handle_group_read(const dxl2::PacketView& packet, bool fast);
  void handle_bulk_read(const dxl2::PacketView& packet, bool fast);
  void handle_sync_write(std::span<const std::uint8_t> params);
  void handle_bulk_write(std::span<const std::uint8_t> params);
  void handle_unicast(const dxl2::PacketView& packet, SimulatedServo& target);
  void handle_broadcast(const dxl2::PacketView& packet);
  void add_status(std::uint8_t id, const SimulatedServo& servo, std::uint8_t error,
                  std::span<const std::uint8_t> params);
  void add_fast(std::span<const dxl2::FastStatusBlock> blocks, const SimulatedServo& first);
  void schedule();
  bool hears(const SimulatedServo& servo) const;
  bool is_silent(std::uint8_t id) const;
  /// ChainFaults::mismapped_ids: whether a write at `address` to `id` is stored off by one.
  bool mismaps(std::uint8_t id, std::uint16_t address) const;
  std::span<const std::uint8_t> mismapped(std::uint16_t address,
                                          std::span<const std::uint8_t> data);
  double uniform();

  // Protocol 1.0 (protocol1_chain.cpp).
  void prepare_protocol1(ChainConfig& config);
  void feed_protocol1(std::span<const std::uint8_t> bytes, double now_s);
  void handle1(const dxl1::PacketView& packet);
  void sync1(std::size_t index);
  std::uint8_t read1(std::size_t index, std::uint8_t address, std::uint8_t length,
                     std::vector<std::uint8_t>& out);
  std::uint8_t write1(std::size_t index, std::uint8_t address, std::span<const std::uint8_t> data);
  std::uint8_t state_error1(std::size_t index) const;
  void add_status1(std::size_t index, std::uint8_t error, std::span<const std::uint8_t> params,
                   bool garbled = false);
  std::size_t index_of(std::uint8_t id, std::size_t from = 0) const;

  std::vector<SimulatedServo> servos_;
  int baud_bps_;
  std::optional<std::uint8_t> baud_code_;  // nothing: a rate no Baud Rate value gives
  double inter_byte_timeout_s_;
  ChainFaults faults_;
  std::mt19937_64 rng_;
  dxl2::StatusParser parser_{dxl2::Accept::Instructions};
  ChainCounters counters_;
  double now_s_;
  double last_rx_s_;
  double line_free_s_;  // when the last queued reply leaves the wire
  std::vector<Outgoing> outgoing_;
  std::deque<QueuedReply> replies_;
  std::vector<std::uint8_t> scratch_;
  std::vector<std::uint8_t> mismap_;
  bool protocol1_ = false;
  std::vector<Protocol1Face> faces_;  // per servo, bus order (Protocol 1.0 only)
  dxl1::PacketParser parser1_;
};

}  // namespace snake::sim
