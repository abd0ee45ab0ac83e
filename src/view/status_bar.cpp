// The status bar: what the robot is doing, whether it is safe, whether the loop keeps up.

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "pad_inputs.hpp"
#include "snake/view/console_view.hpp"
#include "view_text.hpp"

namespace snake {
namespace view {

const char* state_word(MotionState state) {
  switch (state) {
    case MotionState::Disarmed:
      return "DISARMED";
    case MotionState::Armed:
      return "ARMED";
    case MotionState::Running:
      return "RUNNING";
    case MotionState::Stopping:
      return "STOPPING";
    case MotionState::Fault:
      return "FAULT";
    case MotionState::EStop:
      return "STOP";
  }
  return "?";
}

/// A running sequence at a gate: the operator's turn.
bool sequence_waits(const LoopSnapshot& snapshot) {
  return snapshot.state == MotionState::Running && snapshot.sequence.active &&
         snapshot.sequence.mode == SequenceMode::Waiting;
}

bool wants_banner(const LoopSnapshot& snapshot, const UiState& ui) {
  return ui.loop_silent_s > kStalledAfterS || snapshot.state == MotionState::Fault ||
         snapshot.state == MotionState::EStop || snapshot.recording_failed ||
         snapshot.commands_refused != 0 || sequence_waits(snapshot) ||
         (snapshot.state == MotionState::Disarmed && snapshot.arm_block[0] != '\0');
}

namespace {

/// The chord bound to `action` with no arguments ("servo.reboot" alone acts on the selected
/// servo; "servo.reboot 3" on servo 3 only), "" when none.
std::string_view chord_plain(const ConsoleInfo& info, std::string_view action) {
  for (const KeyHelp& k : info.keys) {
    if (k.action == action) return k.chord;
  }
  return {};
}

/// What to press for a servo's hardware error: select it, reboot it, clear the fault.
std::string fix_hint(const ConsoleInfo& info, const LoopSnapshot& snapshot, const UiState& ui) {
  const auto m = static_cast<std::size_t>(snapshot.fault_module);
  const std::string_view reboot = chord_plain(info, "servo.reboot");
  const std::string_view clear = chord_for(info, "motion.clear_fault");
  const std::string clear_text =
      clear.empty() ? std::string("then motion.clear_fault") : cat({"then ", clear, " to clear"});
  if (reboot.empty()) {
    const std::string id = info.robot != nullptr && m < info.robot->modules.size()
                               ? integer(static_cast<long long>(info.robot->modules[m].servo_id))
                               : integer(m);
    return cat({"run servo.reboot ", id, " (no key binds servo.reboot), ", clear_text});
  }
  if (ui.servo_cursor == m) return cat({"press ", reboot, " to reboot it, ", clear_text});
  const std::string_view prev = chord_for(info, "ui.servo_prev");
  const std::string_view next = chord_for(info, "ui.servo_next");
  const std::string how = prev.empty() || next.empty() ? std::string(" in the table")
                                                       : cat({" (", prev, "/", next, ")"});
  return cat(
      {"select module ", integer(m), how, " and press ", reboot, " to reboot, ", clear_text});
}

}  // namespace

std::vector<std::string> banner_lines(const ConsoleInfo& info, const LoopSnapshot& snapshot,
                                      const UiState& ui, int w) {
  const int room = std::max(1, w - 2);
  if (!wants_banner(snapshot, ui)) return {};
  const Glyphs& g = glyphs(info.ascii);
  // The most urgent first: a stalled loop makes everything else on screen stale.
  if (ui.loop_silent_s > kStalledAfterS) {
    const std::string text = cat({"CONTROL LOOP STALLED: no tick for ",
                                  integer(static_cast<long long>(ui.loop_silent_s * 1e3)),
                                  " ms; the values shown are old"});
    return {truncate(text, room, g.ellipsis)};
  }
  if (snapshot.state == MotionState::Fault || snapshot.state == MotionState::EStop) {
    const std::string_view reason(snapshot.reason.data());
    const std::string why = reason.empty() ? std::string("no reason given") : std::string(reason);
    const std::string labelled = cat({state_word(snapshot.state), ": ", why});
    std::string hint;
    if (snapshot.state == MotionState::Fault && snapshot.fault_module >= 0 &&
        static_cast<std::size_t>(snapshot.fault_module) < snapshot.feedback.size()) {
      hint = fix_hint(info, snapshot, ui);
    } else {
      const std::string_view chord = chord_for(info, "motion.clear_fault");
      hint = cat({chord.empty() ? "motion.clear_fault" : chord, " clears it"});
    }
    // The whole reason matters most, then what to press, then its label (the badge says it).
    for (const std::string* text : {&labelled, &why}) {
      if (text_width(*text) + 2 + text_width(hint) > room) continue;
      const auto gap = static_cast<std::size_t>(room - text_width(*text) - text_width(hint));
      return {cat({*text, std::string(gap, ' '), hint})};
    }
    std::vector<std::string> lines;
    const std::string& text = text_width(labelled) <= room ? labelled : why;
    lines = wrap(text, room);
    for (std::string& l : wrap(hint, room)) lines.push_back(std::move(l));
    if (lines.size() > kBannerMaxRows) {
      // The reason and its hint run on, so that they fit the banner's rows.
      lines = wrap(cat({why, "; ", hint}), room);
      lines.resize(std::min(lines.size(), kBannerMaxRows));
    }
    return lines;
  }
  // The operator's turn: in the banner too, the widest row of the screen (the panel may be
  // narrow, or covered by an overlay).
  if (sequence_waits(snapshot)) {
    const SequenceStatus& q = snapshot.sequence;
    const std::string_view next = chord_for(info, "sequence.next");
    const std::string_view back = chord_for(info, "sequence.back");
    std::string keys =
        next.empty() ? std::string("sequence.next goes on") : cat({"press ", next, " to go on"});
    if (q.can_back) {
      keys += back.empty() ? std::string(", sequence.back steps back")
                           : cat({", ", back, " to step back"});
    }
    const std::string name(q.phase_name.data());
    const std::string count = cat({integer(static_cast<long long>(q.phase) + 1), "/",
                                   integer(static_cast<long long>(q.phase_count))});
    std::string brief = cat({"WAITING FOR YOU: ", next.empty() ? "sequence.next" : next, " next"});
    if (q.can_back) brief += cat({", ", back.empty() ? "sequence.back" : back, " back"});
    // The keys matter most, then where it waits.
    for (const std::string& text : {cat({"SEQUENCE WAITING FOR YOU at phase ", count,
                                         name.empty() ? "" : " ", name, ": ", keys}),
                                    cat({"SEQUENCE WAITING FOR YOU at phase ", count, ": ", keys}),
                                    cat({"WAITING FOR YOU: ", keys})}) {
      if (text_width(text) <= room) return {text};
    }
    return {truncate(brief, room, g.ellipsis)};
  }
  std::string text;
  if (snapshot.recording_failed) {
    text = "RECORDING FAILED: the gait was stopped; see the log";
  } else if (snapshot.commands_refused != 0) {
    text = cat({integer(static_cast<long long>(snapshot.commands_refused)),
                " commands lost: the command queue was full"});
  } else {
    text = cat({"cannot arm: ", snapshot.arm_block.data()});
  }
  std::vector<std::string> lines = wrap(text, room);
  lines.resize(std::min(lines.size(), kBannerMaxRows));
  return lines;
}

void draw_banner(TextCanvas& canvas, int x, int y, int w, const ConsoleInfo& info,
                 const LoopSnapshot& snapshot, const UiState& ui) {
  const std::vector<std::string> lines = banner_lines(info, snapshot, ui, w);
  const bool warn_only = ui.loop_silent_s <= kStalledAfterS &&
                         snapshot.state != MotionState::Fault &&
                         snapshot.state != MotionState::EStop;
  const Role role = warn_only ? Role::Warn : Role::Fault;
  Area area(canvas, x, y, w, static_cast<int>(lines.size()));
  area.fill(0, 0, w, static_cast<int>(lines.size()), U' ', role);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    area.put(1, static_cast<int>(i), lines[i], role);
  }
}

}  // namespace view

namespace {

using view::fixed;
using view::integer;
using view::Piece;
using view::Shrink;

constexpr int kBadgeWidth = 10;  ///< the widest word plus a space each side: nothing shifts

std::string badge_text(MotionState state) {
  const std::string word = view::state_word(state);
  const int pad = kBadgeWidth - static_cast<int>(word.size());
  const int left = pad / 2;
  return std::string(static_cast<std::size_t>(left), ' ') + word +
         std::string(static_cast<std::size_t>(pad - left), ' ');
}

std::string speed_text(double speed) {
  std::string s = fixed(speed, 2);
  if (s.size() > 3 && s.back() == '0') s.pop_back();
  return view::cat({"x", s});
}

Piece piece(Role role, std::vector<Piece::Form> forms) {
  Piece p;
  p.forms = std::move(forms);
  p.role = role;
  return p;
}

Piece dropped() {
  return piece(Role::Normal, {{"", ""}});
}

struct BusText {
  std::string full, brief;
  Role role;
  std::string tail;  ///< the brief form's end, for a long port name on a narrow screen
};

constexpr int kBusTail = 24;

/// The last `width` cells of `s` after an ellipsis: a by-id port differs at its end.
std::string tail_of(const std::string& s, int width, std::string_view ellipsis) {
  if (text_width(s) <= width) return s;
  std::size_t i = 0;
  const int skip = text_width(s) - width + text_width(ellipsis);
  for (int n = 0; n < skip && i < s.size(); ++n) view::decode_utf8(s, i);
  return view::cat({ellipsis, std::string_view(s).substr(i)});
}

/// The bus as the header names it. Whether it is up comes from the snapshot: the text built at
/// start-up may say "no bus" for a port that appeared later. A real port is plain text; the dry
/// run stands out, so nobody takes it for the robot.
BusText bus_text(const ConsoleInfo& info, const LoopSnapshot& s) {
  // A replay drives no bus at all: the header says so before anything else.
  if (!info.replay_file.empty()) {
    return {view::cat({"REPLAY ", info.replay_file}), "REPLAY", Role::Highlight, {}};
  }
  if (info.dry_run) return {info.bus, "DRY RUN", Role::Highlight, {}};
  std::string name = info.port;
  if (name.empty() && info.bus != "no bus") name = info.bus;
  std::string brief = name;
  if (const auto at = name.find(" at "); at != std::string::npos) brief = name.substr(0, at);
  if (!s.bus.connected) {
    return {name.empty() ? std::string("NO BUS") : view::cat({"NO BUS: ", name}),
            "NO BUS",
            Role::Fault,
            {}};
  }
  // The port asked for is the one in use; the start-up text adds its baud rate when it had it.
  if (!info.port.empty() && info.bus.rfind(info.port, 0) == 0) name = info.bus;
  if (name.empty()) name = brief = "bus up";
  return {name, brief, Role::Normal, {}};
}

void draw_line1(view::Area& area, const ConsoleInfo& info, const LoopSnapshot& s) {
  const view::Glyphs& g = view::glyphs(info.ascii);
  const SourceInfo* source = view::selected_source(info, s);
  const std::string gait = source != nullptr ? source->name : std::string("no gait");
  BusText bus = bus_text(info, s);
  bus.tail = tail_of(bus.brief, kBusTail, g.ellipsis);
  // A sequence's phase is one of its phases, not an angle of a cycle.
  const std::string phase =
      s.sequence.active ? view::cat({integer(static_cast<long long>(s.sequence.phase) + 1), "/",
                                     integer(static_cast<long long>(s.sequence.phase_count))})
                        : integer(static_cast<long long>(std::floor(s.gait_phase_deg))) +
                              std::string(info.ascii ? "" : g.degree);
  std::string rate = s.measured_rate_hz > 0.0
                         ? integer(static_cast<long long>(std::lround(s.measured_rate_hz)))
                         : std::string("--");
  const std::string target = integer(static_cast<long long>(std::lround(info.target_rate_hz)));
  Role rate_role = Role::Ok;
  if (s.measured_rate_hz <= 0.0) {
    rate_role = Role::Dim;
  } else if (s.measured_rate_hz < 0.8 * info.target_rate_hz) {
    rate_role = Role::Fault;
  } else if (s.measured_rate_hz < 0.95 * info.target_rate_hz) {
    rate_role = Role::Warn;
  }

  std::vector<Piece> pieces;
  pieces.push_back(piece(Role::Title, {{"", "snake-console"}, {"", ""}}));
  pieces.push_back(piece(bus.role, {{"", bus.full}, {"", bus.brief}, {"", bus.tail}}));
  pieces.push_back(piece(Role::Inverse, {{"", badge_text(s.state)}}));
  pieces.push_back(piece(Role::Title, {{"", gait}}));
  pieces.push_back(piece(
      Role::Normal, {{"", std::string(s.direction < 0 ? "rev " : "fwd ") + speed_text(s.speed)}}));
  pieces.push_back(piece(Role::Normal, {{"phase", phase}, {"", phase}, {"", ""}}));
  // Where the dry run's body goes: its ground speed and heading (a real robot has no model). They
  // say what the gait does, so they stay longer than the run time and the phase's label.
  if (info.dry_run && s.world.valid) {
    // Their compact forms drop a space: "12cm/s", "hdg 37deg".
    auto tight = [](std::string text) {
      if (const auto at = text.rfind(' '); at != std::string::npos) text.erase(at, 1);
      return text;
    };
    const std::string speed = view::ground_speed(s.world.speed_m_s);
    const std::string hdg = view::heading_text(s.world.heading_deg, info.ascii);
    pieces.push_back(piece(Role::Normal, {{"", speed}, {"", tight(speed)}}));
    pieces.push_back(piece(Role::Normal, {{"hdg", hdg}, {"hdg", tight(hdg)}}));
  } else {
    pieces.push_back(dropped());
    pieces.push_back(dropped());
  }
  pieces.push_back(s.on_side ? piece(Role::Warn, {{"", "ON SIDE"}}) : dropped());
  pieces.push_back(s.blending ? piece(Role::Warn, {{"", "blending"}, {"", ""}}) : dropped());
  pieces.push_back(piece(Role::Dim, {{"t", fixed(s.t_s, 1) + "s"}, {"", ""}}));
  Piece rate_piece = piece(rate_role, {{"", rate + "/" + target + " Hz"}, {"", rate + " Hz"}});
  rate_piece.right = true;
  pieces.push_back(rate_piece);

  // Least useful first: the run time, the long bus text, the program's own name, labels, and
  // last a long port name's start (a by-id path differs at its end). Pieces by index: 0 name,
  // 1 bus, 2 badge, 3 gait, 4 direction, 5 phase, 6 speed, 7 heading, 8 on side, 9 blending,
  // 10 run time, 11 rate.
  static constexpr std::array<Shrink, 10> kShrinks{
      {{10, 1}, {1, 1}, {9, 1}, {0, 1}, {5, 1}, {5, 2}, {6, 1}, {7, 1}, {11, 1}, {1, 2}}};
  view::draw_pieces(area, 0, pieces, kShrinks, 2);
}

// The second line's pieces, by index (the shrink steps name them).
enum Line2 : std::size_t {
  kPadWarning,
  kInput,
  kPadLead,
  kPadDeadman,
  kPadLayer,
  kPadBattery,
  kFeedback,
  kStop,
  kClamp,
  kDerate,
  kBus,
  kJitter,
  kOverruns,
  kRecording,
};

void draw_line2(view::Area& area, const ConsoleInfo& info, const LoopSnapshot& s,
                const GamepadStatus& pad) {
  const view::Glyphs& g = view::glyphs(info.ascii);
  std::vector<Piece> pieces;
  view::gamepad_pieces(pieces, info, s, pad);
  // The input lease goes between the warning and the lead (its index is kInput).
  std::vector<Piece> gamepad(pieces.begin() + 1, pieces.end());
  pieces.resize(1);

  // The operator-input lease: held keys keep the robot moving only while they keep coming.
  if (s.state == MotionState::Running && s.lease_required) {
    const long long ms = std::lround(s.lease_left_s * 1e3);
    pieces.push_back(piece(ms < 100 ? Role::Warn : Role::Ok, {{"input", integer(ms) + " ms"},
                                                              {"input", integer(ms) + "ms"},
                                                              {"in", integer(ms) + "ms"}}));
  } else if (s.state == MotionState::Running) {
    pieces.push_back(piece(Role::Normal, {{"input", "latched"}, {"in", "latched"}}));
  } else {
    pieces.push_back(piece(Role::Dim, {{"input", "off"}, {"in", "off"}}));
  }

  for (Piece& p : gamepad) pieces.push_back(std::move(p));

  const auto stale = static_cast<std::size_t>(std::count_if(
      s.feedback.begin(), s.feedback.end(), [](const ServoFeedback& f) { return f.stale; }));
  if (stale == 0) {
    pieces.push_back(piece(Role::Ok, {{"feedback", "ok"}, {"fb", "ok"}}));
  } else {
    const std::string v = integer(stale) + " stale";
    pieces.push_back(piece(s.torque_on ? Role::Fault : Role::Warn, {{"feedback", v}, {"fb", v}}));
  }

  const std::string why = view::truncate(view::short_reason(s.reason.data()), 28, g.ellipsis);
  if (s.state == MotionState::Fault || s.state == MotionState::EStop) {
    pieces.push_back(piece(
        Role::Fault, {{"stop", why.empty() ? "yes" : view::cat({"yes: ", why})}, {"stop", "yes"}}));
  } else if (s.state == MotionState::Stopping) {
    pieces.push_back(piece(
        Role::Warn,
        {{"stop", why.empty() ? "ramping" : view::cat({"ramping: ", why})}, {"stop", "ramping"}}));
  } else if (s.state == MotionState::Armed && !why.empty()) {
    pieces.push_back(
        piece(Role::Dim, {{"stop", view::cat({"no (last: ", why, ")"})}, {"stop", "no"}}));
  } else {
    pieces.push_back(piece(Role::Dim, {{"stop", "no"}}));
  }

  pieces.push_back(
      piece(s.clamp_count > 0 ? Role::Warn : Role::Dim, {{"clamp", integer(s.clamp_count)}}));

  if (s.derate < 0.995 || s.thermal_warning || s.current_warning) {
    std::string v = view::cat({"x", fixed(s.derate, 2)});
    const std::string short_v = v;
    if (s.thermal_warning) v += " hot";
    if (s.current_warning) v += " load";
    pieces.push_back(piece(Role::Warn, {{"derate", v}, {"derate", short_v}}));
  } else {
    pieces.push_back(piece(Role::Dim, {{"derate", "off"}}));
  }

  const BusHealth& b = s.bus;
  if (!b.connected) {
    pieces.push_back(piece(Role::Fault, {{"bus", "DOWN"}}));
  } else {
    // Rates over the last second say how the bus is now; the totals since start follow.
    auto count = [](std::uint64_t v) { return integer(static_cast<long long>(v)); };
    auto rate = [](double v) { return integer(static_cast<long long>(std::llround(v))); };
    const std::string now = view::cat({rate(s.bus_errors_per_s), " err/s"});
    std::string totals = view::cat({count(b.timeouts), " timeouts ", count(b.crc_errors), " crc"});
    if (b.faults > 0) totals += view::cat({" ", count(b.faults), " faults"});
    pieces.push_back(piece(
        s.bus_errors_per_s > 0.0 ? Role::Warn : Role::Ok,
        {{"bus", view::cat({rate(s.bus_replies_per_s), " replies/s ", now, " (", totals, ")"})},
         {"bus", view::cat({now, " (", totals, ")"})},
         {"bus", now}}));
  }

  const double period_s = info.target_rate_hz > 0.0 ? 1.0 / info.target_rate_hz : 0.01;
  const std::string p99 = fixed(s.jitter_p99_s * 1e3, 2);
  pieces.push_back(
      piece(s.jitter_p99_s > 0.2 * period_s ? Role::Warn : Role::Normal,
            {{"jitter p99", view::cat({p99, " ms"})}, {"p99", view::cat({p99, "ms"})}}));

  const std::string over = integer(static_cast<long long>(s.overruns));
  pieces.push_back(piece(s.overruns > 0 ? Role::Warn : Role::Dim,
                         {{"overruns", over},
                          {"ovr", over},
                          s.overruns > 0 ? Piece::Form{"ovr", over} : Piece::Form{"", ""}}));

  if (!info.recording.empty()) {
    const auto slash = info.recording.rfind('/');
    const std::string base =
        slash == std::string::npos ? info.recording : info.recording.substr(slash + 1);
    pieces.push_back(piece(Role::Highlight, {{"rec", info.recording}, {"rec", base}, {"", "rec"}}));
  } else {
    pieces.push_back(dropped());
  }

  // A recording keeps no bus counters, jitter, derating or lease: a replay says so rather than
  // show the zeros of a snapshot that never had them.
  if (!info.replay_file.empty()) {
    for (const std::size_t k : {kBus, kJitter, kDerate, kInput}) {
      const std::string label = k == kJitter ? "jitter" : pieces[k].forms.front().label;
      // As many forms as the shrink steps of the live piece expect.
      pieces[k] = piece(Role::Dim, {{label, "not recorded"}, {label, "?"}, {label, "?"}});
    }
  }

  // Safety lamps keep their words longest; the bus and timing details give way first.
  static constexpr std::array<Shrink, 12> kShrinks{{{kBus, 1},
                                                    {kFeedback, 1},
                                                    {kJitter, 1},
                                                    {kOverruns, 1},
                                                    {kBus, 2},
                                                    {kRecording, 1},
                                                    {kDerate, 1},
                                                    {kOverruns, 2},
                                                    {kRecording, 2},
                                                    {kInput, 1},
                                                    {kInput, 2},
                                                    {kStop, 1}}};
  bool pad_shown = false;
  for (std::size_t k = kPadWarning; k < kFeedback; ++k) {
    if (k != kInput && pieces[k].width() > 0) pad_shown = true;
  }
  if (!pad_shown) {
    view::draw_pieces(area, 0, pieces, kShrinks, 2);
    return;
  }
  // With a pad, what it says (who leads, the deadman, the layer, the battery, its warning) comes
  // before the recording's name and the timing details: those go whole first, the bus last of
  // them; then the gamepad's labels; a warning is cut last.
  for (const std::size_t k : {kRecording, kJitter, kOverruns}) pieces[k].forms.push_back({"", ""});
  if (s.bus.connected) pieces[kBus].forms.push_back({"", ""});
  // Lamps that say nothing is wrong may go too, before a warning is cut.
  if (s.clamp_count == 0) pieces[kClamp].forms.push_back({"", ""});
  if (pieces[kDerate].role == Role::Dim) {
    // Its short form is itself (the early step stays a no-op), then the drop.
    pieces[kDerate].forms.push_back(pieces[kDerate].forms.front());
    pieces[kDerate].forms.push_back({"", ""});
  }
  auto last = [&pieces](std::size_t k) { return Shrink{k, pieces[k].forms.size() - 1}; };
  const std::array<Shrink, 23> pad_shrinks{
      {{kBus, 1},       {kFeedback, 1},   {kJitter, 1},     {kOverruns, 1},   {kBus, 2},
       {kRecording, 1}, {kDerate, 1},     last(kRecording), last(kJitter),    last(kOverruns),
       last(kBus),      {kPadLead, 1},    {kPadBattery, 1}, {kPadDeadman, 1}, {kInput, 1},
       {kInput, 2},     {kPadWarning, 1}, {kPadLayer, 1},   {kPadLead, 2},    {kStop, 1},
       last(kDerate),   last(kClamp),     {kPadWarning, 2}}};
  view::draw_pieces(area, 0, pieces, pad_shrinks, 2);
}

}  // namespace

void draw_status_bar(TextCanvas& canvas, int x, int y, int w, const ConsoleInfo& info,
                     const LoopSnapshot& snapshot, const GamepadStatus& gamepad) {
  // One cell of margin each side, as in htop: the badge never touches the terminal's edge.
  view::Area line1(canvas, x + 1, y, w - 2, 1);
  view::Area line2(canvas, x + 1, y + 1, w - 2, 1);
  draw_line1(line1, info, snapshot);
  draw_line2(line2, info, snapshot, gamepad);
}

namespace view {

void draw_status_line(TextCanvas& canvas, int x, int y, int w, const ConsoleInfo& info,
                      const LoopSnapshot& snapshot, const UiState& ui) {
  const Glyphs& g = glyphs(info.ascii);
  Area area(canvas, x, y, w, 1);
  area.fill(0, 0, w, 1);
  // The state and the stop key stay in sight whatever the line asks.
  int col = 1;
  col += area.put(col, 0, badge_text(snapshot.state), Role::Inverse) + 2;
  const std::string_view stop = chord_for(info, "motion.estop");
  if (!stop.empty()) col += area.put(col, 0, cat({stop, " STOP"}), Role::Fault) + 2;
  const int room = w - 1 - col;
  if (room <= 0) return;
  if (ui.prompt_active) {
    const int label_w = area.put(col, 0, ui.prompt_label, Role::Title, room);
    // The end of a long text, where the typing is; one cell stays for the cursor.
    const int text_room = room - label_w - 1;
    std::string shown = ui.prompt_text;
    if (text_room > 0 && text_width(shown) > text_room) {
      std::size_t i = 0;
      const int skip = text_width(shown) - text_room + text_width(g.ellipsis);
      for (int n = 0; n < skip && i < shown.size(); ++n) decode_utf8(shown, i);
      shown = cat({g.ellipsis, std::string_view(shown).substr(i)});
    }
    const int text_w =
        text_room > 0 ? area.put(col + label_w, 0, shown, Role::Normal, text_room) : 0;
    area.put_char(col + label_w + text_w, 0, U' ', Role::Inverse);
    return;
  }
  // A question from a guard is what the operator must answer now: the whole rest of the row.
  area.fill(col - 1, 0, w - col + 1, 1, U' ', Role::Warn);
  area.put(col, 0, truncate(ui.notice, room, g.ellipsis), Role::Warn);
}

}  // namespace view

}  // namespace snake
