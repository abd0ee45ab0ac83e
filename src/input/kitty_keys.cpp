// Terminal key input as key events: the kitty keyboard protocol (press, repeat, release), its
// legacy forms, and plain bytes; and the reading of the protocol's detection replies.
#include "snake/input/kitty_keys.hpp"

#include <array>
#include <optional>
#include <utility>

namespace snake {
namespace {

constexpr char kEsc = '\x1b';
// Longer than any key sequence a terminal sends: past it, the bytes are not a key.
constexpr std::size_t kMaxSequence = 64;

// Modifier bits (the escape code carries 1 + these).
constexpr int kShift = 1, kAlt = 2, kCtrl = 4, kSuper = 8, kHyper = 16, kMeta = 32, kCaps = 64,
              kNum = 128;
// No keymap chord names a key pressed with these.
constexpr int kUnnameable = kAlt | kSuper | kHyper | kMeta;
constexpr int kLocks = kCaps | kNum;

// Distinct key identities for keys without a Unicode code (pairing a release with its press).
constexpr std::uint32_t kTildeKeyBase = 0x110000;
constexpr std::uint32_t kLetterKeyBase = 0x120000;

constexpr std::uint32_t kNone = 0xffffffffu;

/// A CSI sequence's parameters: fields split by ';', subfields by ':', kNone where empty.
struct Params {
  char marker = 0;  ///< a private marker: '<', '=', '>' or '?'
  std::vector<std::vector<std::uint32_t>> fields;

  std::uint32_t get(std::size_t field, std::size_t sub) const {
    if (field >= fields.size() || sub >= fields[field].size()) return kNone;
    return fields[field][sub];
  }
};

Params parse_params(std::string_view text) {
  Params p;
  if (!text.empty() && (text[0] == '<' || text[0] == '=' || text[0] == '>' || text[0] == '?')) {
    p.marker = text[0];
    text.remove_prefix(1);
  }
  p.fields.emplace_back();
  std::uint32_t value = kNone;
  for (const char c : text) {
    if (c >= '0' && c <= '9') {
      const std::uint32_t digit = static_cast<std::uint32_t>(c - '0');
      // Capped: an absurd number is no key, and must not wrap into one.
      value = value == kNone ? digit : (value > 0x7fffffu ? 0x7fffffffu : value * 10 + digit);
    } else if (c == ':') {
      p.fields.back().push_back(value);
      value = kNone;
    } else if (c == ';') {
      p.fields.back().push_back(value);
      p.fields.emplace_back();
      value = kNone;
    }
  }
  p.fields.back().push_back(value);
  return p;
}

struct Mods {
  int bits = 0;
  KeyEventType type = KeyEventType::Press;
};

Mods read_mods(const Params& p) {
  Mods m;
  const std::uint32_t value = p.get(1, 0);
  if (value != kNone && value >= 1 && value <= 256) m.bits = static_cast<int>(value - 1);
  switch (p.get(1, 1)) {
    case 2:
      m.type = KeyEventType::Repeat;
      break;
    case 3:
      m.type = KeyEventType::Release;
      break;
    default:
      break;
  }
  return m;
}

std::string char_chord(std::uint32_t c) {
  if (c == ' ') return "space";
  if (c >= 0x21 && c <= 0x7e) return std::string(1, static_cast<char>(c));
  return {};
}

bool printable(std::uint32_t c) {
  return c >= 0x20 && c <= 0x7e;
}
bool lower_letter(std::uint32_t c) {
  return c >= 'a' && c <= 'z';
}

/// The protocol's codes for keys that produce no text (and the keypad, which the console treats
/// as the main keys it copies); empty for keys no keymap names.
std::string_view functional_name(std::uint32_t code) {
  switch (code) {
    case 27:
      return "esc";
    case 13:
    case 57414:  // KP_ENTER
      return "enter";
    case 9:
      return "tab";
    case 127:
    case 8:
      return "backspace";
    case 57417:
      return "left";
    case 57418:
      return "right";
    case 57419:
      return "up";
    case 57420:
      return "down";
    case 57421:
      return "pgup";
    case 57422:
      return "pgdn";
    case 57423:
      return "home";
    case 57424:
      return "end";
    case 57425:
      return "insert";
    case 57426:
      return "delete";
    default:
      return {};
  }
}

/// The keypad keys that type a character.
std::uint32_t keypad_char(std::uint32_t code) {
  if (code >= 57399 && code <= 57408) return '0' + (code - 57399);
  constexpr std::array<std::pair<std::uint32_t, char>, 6> kKeypad = {
      {{57409, '.'}, {57410, '/'}, {57411, '*'}, {57412, '-'}, {57413, '+'}, {57415, '='}}};
  for (const auto& [k, c] : kKeypad) {
    if (k == code) return static_cast<std::uint32_t>(c);
  }
  return kNone;
}

/// Modifier keys and lock keys on their own: the protocol reports them with "all keys", the
/// console has no use for them.
bool modifier_key(std::uint32_t code) {
  return (code >= 57441 && code <= 57454) || (code >= 57358 && code <= 57360);
}

/// `CSI code[:shifted[:base]] ; mods[:event] ; text u`.
std::optional<KeyEvent> csi_u_key(const Params& p) {
  const std::uint32_t code = p.get(0, 0);
  if (code == kNone || modifier_key(code)) return std::nullopt;
  const Mods mods = read_mods(p);
  KeyEvent e;
  e.type = mods.type;
  e.key = code;
  if ((mods.bits & kUnnameable) != 0) return e;
  const int plain = mods.bits & ~kLocks;
  if (const std::string_view name = functional_name(code); !name.empty()) {
    if (plain == 0) e.chord = name;
    return e;
  }
  std::uint32_t c = code;
  if (const std::uint32_t k = keypad_char(code); k != kNone) c = k;
  if (!printable(c)) return e;  // beyond ASCII, or a function key past f12
  if ((mods.bits & kCtrl) != 0) {
    if ((mods.bits & kShift) == 0 && lower_letter(c)) e.chord.append("ctrl+").append(1, char(c));
    return e;
  }
  const bool shift = (mods.bits & kShift) != 0;
  const bool caps = (mods.bits & kCaps) != 0;
  const std::uint32_t text = p.get(2, 0);
  const std::uint32_t shifted = p.get(0, 1);
  if (printable(text) && p.get(2, 1) == kNone) {
    c = text;  // what the key types, on the operator's layout
  } else if (shift && printable(shifted)) {
    c = shifted;
  } else if (lower_letter(c) && shift != caps) {
    c = c - 'a' + 'A';
  }
  e.chord = char_chord(c);
  return e;
}

/// The name of a legacy `CSI 1 ; mods X` / `SS3 X` key.
std::string_view letter_key(char final_byte) {
  switch (final_byte) {
    case 'A':
      return "up";
    case 'B':
      return "down";
    case 'C':
      return "right";
    case 'D':
      return "left";
    case 'H':
      return "home";
    case 'F':
      return "end";
    case 'P':
      return "f1";
    case 'Q':
      return "f2";
    case 'R':
      return "f3";
    case 'S':
      return "f4";
    default:
      return {};
  }
}

/// The name of a `CSI n ; mods ~` key.
std::string_view tilde_key(std::uint32_t n) {
  switch (n) {
    case 2:
      return "insert";
    case 3:
      return "delete";
    case 5:
      return "pgup";
    case 6:
      return "pgdn";
    case 7:
      return "home";
    case 8:
      return "end";
    case 11:
      return "f1";
    case 12:
      return "f2";
    case 13:
      return "f3";
    case 14:
      return "f4";
    case 15:
      return "f5";
    case 17:
      return "f6";
    case 18:
      return "f7";
    case 19:
      return "f8";
    case 20:
      return "f9";
    case 21:
      return "f10";
    case 23:
      return "f11";
    case 24:
      return "f12";
    default:
      return {};
  }
}

std::optional<KeyEvent> csi_key(std::string_view params, char final_byte) {
  const Params p = parse_params(params);
  // Private-marker sequences are replies (the flags, the device attributes), not keys.
  if (p.marker != 0) return std::nullopt;
  if (final_byte == 'u') return csi_u_key(p);
  std::string_view name;
  KeyEvent e;
  if (final_byte == '~') {
    name = tilde_key(p.get(0, 0));
    e.key = kTildeKeyBase + (p.get(0, 0) == kNone ? 0 : p.get(0, 0));
  } else {
    name = letter_key(final_byte);
    e.key = kLetterKeyBase + static_cast<std::uint32_t>(final_byte);
  }
  if (name.empty() && final_byte != 'Z' && final_byte != 'E') return std::nullopt;
  const Mods mods = read_mods(p);
  e.type = mods.type;
  // shift+up and the like are not keymap chords (nor are shift+tab, CSI Z, and the keypad's 5).
  if ((mods.bits & ~kLocks) == 0) e.chord = name;
  return e;
}

/// One plain byte: text, or a C0 control a key sends.
KeyEvent byte_key(unsigned char b) {
  KeyEvent e;
  e.key = b;
  switch (b) {
    case '\r':
    case '\n':
      e.chord = "enter";
      return e;
    case '\t':
      e.chord = "tab";
      return e;
    case 0x7f:
    case 0x08:
      e.chord = "backspace";
      return e;
    default:
      break;
  }
  if (b >= 1 && b <= 26) {
    e.chord.append("ctrl+").append(1, static_cast<char>('a' + b - 1));
  } else {
    e.chord = char_chord(b);
  }
  return e;
}

/// Bytes of the UTF-8 sequence `lead` starts (1 for a stray continuation byte).
std::size_t utf8_length(unsigned char lead) {
  if (lead >= 0xf0) return 4;
  if (lead >= 0xe0) return 3;
  if (lead >= 0xc0) return 2;
  return 1;
}

}  // namespace

namespace kitty {
std::string push(int flags) {
  return "\x1b[>" + std::to_string(flags) + "u";
}
}  // namespace kitty

KittyDetection parse_kitty_detection(std::string_view replies) {
  KittyDetection d;
  for (std::size_t i = 0; i + 1 < replies.size(); ++i) {
    if (replies[i] != kEsc || replies[i + 1] != '[') continue;
    std::size_t end = i + 2;
    while (end < replies.size() && replies[end] >= 0x20 && replies[end] <= 0x3f) ++end;
    if (end >= replies.size()) break;  // unfinished: wait for the rest
    const char final_byte = replies[end];
    const Params p = parse_params(replies.substr(i + 2, end - i - 2));
    if (p.marker == '?' && final_byte == 'u') {
      d.flags_reply = true;
      const std::uint32_t flags = p.get(0, 0);
      d.flags = flags == kNone ? 0 : static_cast<int>(flags);
    } else if (p.marker == '?' && final_byte == 'c') {
      d.state =
          d.flags_reply ? KittyDetection::State::Supported : KittyDetection::State::Unsupported;
      return d;
    }
    i = end;
  }
  return d;
}

void KittyKeyParser::feed(std::string_view bytes, std::vector<KeyEvent>& out) {
  buffer_.append(bytes);
  std::size_t i = 0;
  const std::size_t n = buffer_.size();
  while (i < n) {
    const auto b = static_cast<unsigned char>(buffer_[i]);
    if (b != static_cast<unsigned char>(kEsc)) {
      if (b >= 0x80) {
        const std::size_t len = utf8_length(b);
        if (i + len > n) break;     // the rest of the character is still on its way
        out.push_back(KeyEvent{});  // a non-ASCII character: no keymap names it
        i += len;
        continue;
      }
      if (b != 0) out.push_back(byte_key(b));
      ++i;
      continue;
    }
    if (i + 1 >= n) break;  // a lone ESC: the esc key, or the start of a sequence (flush decides)
    const char next = buffer_[i + 1];
    if (next == '[') {
      std::size_t end = i + 2;
      while (end < n && buffer_[end] >= 0x20 && buffer_[end] <= 0x3f) ++end;
      if (end >= n) {
        if (n - i > kMaxSequence) i = n;  // no key is this long: drop it
        break;
      }
      const char final_byte = buffer_[end];
      if (final_byte >= 0x40 && final_byte <= 0x7e) {
        const std::string_view params = std::string_view(buffer_).substr(i + 2, end - i - 2);
        if (std::optional<KeyEvent> e = csi_key(params, final_byte)) out.push_back(std::move(*e));
        i = end + 1;
      } else {
        i = end;  // a broken sequence: drop what came before the stray byte
      }
    } else if (next == 'O') {
      if (i + 2 >= n) break;
      KeyEvent e;
      e.chord = letter_key(buffer_[i + 2]);
      e.key = kLetterKeyBase + static_cast<unsigned char>(buffer_[i + 2]);
      if (!e.chord.empty()) out.push_back(std::move(e));
      i += 3;
    } else if (next == kEsc) {
      out.push_back(KeyEvent{"esc", KeyEventType::Press, 27});
      i += 1;
    } else {
      out.push_back(KeyEvent{});  // alt+key in the legacy encoding: no keymap chord
      i += 2;
    }
  }
  buffer_.erase(0, i);
}

void KittyKeyParser::flush(std::vector<KeyEvent>& out) {
  if (buffer_.size() == 1 && buffer_[0] == kEsc) {
    out.push_back(KeyEvent{"esc", KeyEventType::Press, 27});
  }
  buffer_.clear();
}

}  // namespace snake
