// The kitty keyboard protocol reader: tmux does not speak the protocol, so these tests are what
// shows that press, repeat and release of every key the keymaps use are read right.

#include "snake/input/kitty_keys.hpp"

#include <catch2/catch.hpp>

using namespace snake;

namespace {

std::vector<KeyEvent> parse(std::string_view bytes) {
  KittyKeyParser parser;
  std::vector<KeyEvent> out;
  parser.feed(bytes, out);
  return out;
}

/// The one event `bytes` make.
KeyEvent one(std::string_view bytes) {
  const std::vector<KeyEvent> events = parse(bytes);
  INFO("bytes: " << std::string(bytes));
  REQUIRE(events.size() == 1);
  return events[0];
}

std::string chord(std::string_view bytes) {
  return one(bytes).chord;
}

}  // namespace

TEST_CASE("kitty: text keys reported as escape codes give their chords", "[input]") {
  CHECK(chord("\x1b[119u") == "w");
  CHECK(chord("\x1b[97;1u") == "a");
  CHECK(chord("\x1b[32u") == "space");
  CHECK(chord("\x1b[43u") == "+");
  // Shift: the shifted key when reported, else the text, else an upper-case letter.
  CHECK(chord("\x1b[97:65;2u") == "A");
  CHECK(chord("\x1b[97;2u") == "A");
  CHECK(chord("\x1b[47:63;2u") == "?");
  CHECK(chord("\x1b[47;2;63u") == "?");
  CHECK(chord("\x1b[115:83;2;83u") == "S");
  CHECK(chord("\x1b[44:60;2u") == "<");
  // The text wins over the key code: it is what the key types on the operator's layout.
  CHECK(chord("\x1b[113;;97u") == "a");
  // Caps lock makes letters upper case (as the legacy encoding would send them), shift undoes it.
  CHECK(chord("\x1b[97;65u") == "A");
  CHECK(chord("\x1b[97;66u") == "a");
  // Num lock changes nothing.
  CHECK(chord("\x1b[97;129u") == "a");
}

TEST_CASE("kitty: event types are press, repeat and release", "[input]") {
  CHECK(one("\x1b[119u").type == KeyEventType::Press);
  CHECK(one("\x1b[119;1:1u").type == KeyEventType::Press);
  CHECK(one("\x1b[119;1:2u").type == KeyEventType::Repeat);
  const KeyEvent release = one("\x1b[119;1:3u");
  CHECK(release.type == KeyEventType::Release);
  CHECK(release.chord == "w");
  CHECK(release.key == 119);
  // Shift let go before the key: the release names `a`, but the key is the one `A` pressed.
  const KeyEvent shifted = one("\x1b[97:65;2:1u");
  const KeyEvent let_go = one("\x1b[97;1:3u");
  CHECK(shifted.chord == "A");
  CHECK(let_go.key == shifted.key);
  // Arrows and the ~ keys carry the event type in the same place.
  CHECK(one("\x1b[1;1:3A").type == KeyEventType::Release);
  CHECK(one("\x1b[1;1:3A").chord == "up");
  CHECK(one("\x1b[5;1:2~").type == KeyEventType::Repeat);
  CHECK(one("\x1b[5;1:2~").chord == "pgup");
  CHECK(one("\x1b[1;1:3A").key == one("\x1b[A").key);
  CHECK(one("\x1b[1;1:3A").key != one("\x1b[B").key);
}

TEST_CASE("kitty: functional keys in the protocol's and the legacy forms", "[input]") {
  CHECK(chord("\x1b[27u") == "esc");
  CHECK(chord("\x1b[13u") == "enter");
  CHECK(chord("\x1b[9u") == "tab");
  CHECK(chord("\x1b[127u") == "backspace");
  CHECK(chord("\x1b[A") == "up");
  CHECK(chord("\x1b[B") == "down");
  CHECK(chord("\x1b[C") == "right");
  CHECK(chord("\x1b[D") == "left");
  CHECK(chord("\x1b[H") == "home");
  CHECK(chord("\x1b[F") == "end");
  CHECK(chord("\x1bOA") == "up");  // cursor key mode
  CHECK(chord("\x1bOP") == "f1");
  CHECK(chord("\x1b[P") == "f1");
  CHECK(chord("\x1b[1P") == "f1");
  CHECK(chord("\x1b[13~") == "f3");
  CHECK(chord("\x1b[2~") == "insert");
  CHECK(chord("\x1b[3~") == "delete");
  CHECK(chord("\x1b[5~") == "pgup");
  CHECK(chord("\x1b[6~") == "pgdn");
  CHECK(chord("\x1b[7~") == "home");
  CHECK(chord("\x1b[8~") == "end");
  CHECK(chord("\x1b[15~") == "f5");
  CHECK(chord("\x1b[24~") == "f12");
  // The keypad counts as the keys it copies.
  CHECK(chord("\x1b[57414u") == "enter");
  CHECK(chord("\x1b[57413u") == "+");
  CHECK(chord("\x1b[57399u") == "0");
  CHECK(chord("\x1b[57419u") == "up");
}

TEST_CASE("kitty: ctrl+letter is a chord, other modifiers are none", "[input]") {
  CHECK(chord("\x1b[120;5u") == "ctrl+x");
  CHECK(chord("\x1b[99;5u") == "ctrl+c");
  CHECK(chord("\x1b[120;6u").empty());  // ctrl+shift+x
  CHECK(chord("\x1b[97;3u").empty());   // alt+a
  CHECK(chord("\x1b[97;9u").empty());   // super+a
  CHECK(chord("\x1b[1;2A").empty());    // shift+up
  CHECK(chord("\x1b[1;5C").empty());    // ctrl+right
  CHECK(chord("\x1b[13;2u").empty());   // shift+enter
  CHECK(chord("\x1b[Z").empty());       // shift+tab
  CHECK(chord("\x1b[233u").empty());    // é: beyond ASCII
  CHECK(chord("\x1b[57376u").empty());  // f13
}

TEST_CASE("kitty: modifier keys alone and replies are not key events", "[input]") {
  CHECK(parse("\x1b[57441u").empty());      // left shift pressed
  CHECK(parse("\x1b[57441;2:3u").empty());  // and let go
  CHECK(parse("\x1b[57358;65u").empty());   // caps lock
  CHECK(parse("\x1b[?31u").empty());        // the flags reply
  CHECK(parse("\x1b[?62;22c").empty());     // the device attributes
  CHECK(parse("\x1b[12;40R").size() == 1);  // F3 with modifiers: a key, unnamed
  CHECK(parse("\x1b[12;40R")[0].chord.empty());
}

TEST_CASE("kitty: plain bytes still work (flags not granted, legacy terminals)", "[input]") {
  const std::vector<KeyEvent> e = parse("ab A?\r\t\x7f\x08\x18");
  REQUIRE(e.size() == 10);
  const std::vector<std::string> want = {"a",     "b",   "space",     "A",         "?",
                                         "enter", "tab", "backspace", "backspace", "ctrl+x"};
  for (std::size_t i = 0; i < want.size(); ++i) CHECK(e[i].chord == want[i]);
  for (const KeyEvent& k : e) CHECK(k.type == KeyEventType::Press);
  // A UTF-8 character is one event no keymap names, in however many pieces it arrives.
  KittyKeyParser parser;
  std::vector<KeyEvent> out;
  parser.feed("\xc3", out);
  CHECK(out.empty());
  parser.feed("\xa9q", out);
  REQUIRE(out.size() == 2);
  CHECK(out[0].chord.empty());
  CHECK(out[1].chord == "q");
  // Legacy alt+x (ESC x) is no chord; it does not leak an `x`.
  const std::vector<KeyEvent> alt = parse("\x1bx");
  REQUIRE(alt.size() == 1);
  CHECK(alt[0].chord.empty());
}

TEST_CASE("kitty: a sequence split across reads waits for its end", "[input]") {
  KittyKeyParser parser;
  std::vector<KeyEvent> out;
  const std::string whole = "\x1b[119;1:3u\x1b[97:65;2u";
  for (const char c : whole) parser.feed(std::string_view(&c, 1), out);
  REQUIRE(out.size() == 2);
  CHECK(out[0].chord == "w");
  CHECK(out[0].type == KeyEventType::Release);
  CHECK(out[1].chord == "A");
  CHECK_FALSE(parser.pending());
  // A lone ESC is pending until the reader says no more bytes came: then it is the esc key.
  parser.feed("\x1b", out);
  CHECK(parser.pending());
  CHECK(out.size() == 2);
  parser.flush(out);
  REQUIRE(out.size() == 3);
  CHECK(out[2].chord == "esc");
  CHECK_FALSE(parser.pending());
  // An unfinished sequence is dropped by a flush, and the next key reads normally.
  parser.feed("\x1b[12", out);
  parser.flush(out);
  parser.feed("q", out);
  REQUIRE(out.size() == 4);
  CHECK(out[3].chord == "q");
  // ESC ESC: the first is the esc key.
  out.clear();
  parser.feed("\x1b\x1b[A", out);
  REQUIRE(out.size() == 2);
  CHECK(out[0].chord == "esc");
  CHECK(out[1].chord == "up");
}

TEST_CASE("kitty: garbage never hangs the parser or makes up keys", "[input]") {
  KittyKeyParser parser;
  std::vector<KeyEvent> out;
  // An endless parameter string is dropped once it is longer than any key.
  parser.feed("\x1b[" + std::string(200, '1'), out);
  CHECK(out.empty());
  CHECK_FALSE(parser.pending());
  // A control byte inside a sequence ends it; the byte after it is read as itself.
  parser.feed("\x1b[12\x01q", out);
  REQUIRE(out.size() == 2);
  CHECK(out[0].chord == "ctrl+a");
  CHECK(out[1].chord == "q");
  // Huge numbers are no key and do not wrap around into one.
  out.clear();
  parser.feed("\x1b[4294967393u\x1b[99999999999999999999;1:3u", out);
  for (const KeyEvent& e : out) CHECK(e.chord.empty());
}

TEST_CASE("kitty: detection reads the flags reply before the device attributes", "[input]") {
  using State = KittyDetection::State;
  CHECK(parse_kitty_detection("").state == State::Waiting);
  const KittyDetection yes = parse_kitty_detection("\x1b[?0u\x1b[?62;22c");
  CHECK(yes.state == State::Supported);
  CHECK(yes.flags == 0);
  CHECK(parse_kitty_detection("\x1b[?31u\x1b[?1;2c").flags == 31);
  // Only the device attributes: not supported (tmux, xterm, the Linux console).
  CHECK(parse_kitty_detection("\x1b[?1;2c").state == State::Unsupported);
  CHECK(parse_kitty_detection("\x1b[?6c").state == State::Unsupported);
  // A flags reply without the attributes yet: still waiting, but the reply is noted.
  const KittyDetection half = parse_kitty_detection("\x1b[?1u");
  CHECK(half.state == State::Waiting);
  CHECK(half.flags_reply);
  // A reply split in the middle waits for the rest.
  CHECK(parse_kitty_detection("\x1b[?1;2").state == State::Waiting);
  // Keys typed meanwhile and other replies are skipped.
  CHECK(parse_kitty_detection("ab\x1b[A\x1b[?5u\x1b[?64;1c").state == State::Supported);
  CHECK(parse_kitty_detection("q\x1b[12;1R\x1b[?64c").state == State::Unsupported);
}

TEST_CASE("kitty: the push and pop sequences", "[input]") {
  CHECK(kitty::push(kitty::kConsoleFlags) == "\x1b[>31u");
  CHECK(kitty::push(0) == "\x1b[>0u");
  CHECK(kitty::kPop == "\x1b[<u");
  CHECK(kitty::kQuery == "\x1b[?u\x1b[c");
  // Release events of text keys need "report all keys"; event types need disambiguate.
  CHECK((kitty::kConsoleFlags & kitty::kReportAllKeys) != 0);
  CHECK((kitty::kConsoleFlags & kitty::kReportEventTypes) != 0);
  CHECK((kitty::kConsoleFlags & kitty::kDisambiguate) != 0);
}
