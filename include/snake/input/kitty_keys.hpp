#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace snake {

/// What happened to a key. Legacy terminals report presses only (an auto-repeat is one more
/// press); the kitty keyboard protocol tells the three apart.
enum class KeyEventType : std::uint8_t { Press, Repeat, Release };

/// One key event as the console's key handling sees it, whatever the terminal sent.
struct KeyEvent {
  /// The chord as keymaps name it ("a", "A", "?", "space", "ctrl+x", "up", "f5"); empty for a
  /// key no keymap can name (alt+x, a modifier key alone, a non-ASCII character).
  std::string chord;
  KeyEventType type = KeyEventType::Press;
  /// The physical key (its unshifted code), to pair a release with its press: shift may be let go
  /// first, so the release of `A` can arrive as the release of `a`. 0 when unknown (legacy).
  std::uint32_t key = 0;
};

/// The protocol's progressive-enhancement flags.
namespace kitty {
inline constexpr int kDisambiguate = 1;
inline constexpr int kReportEventTypes = 2;
inline constexpr int kReportAlternateKeys = 4;
inline constexpr int kReportAllKeys = 8;  ///< text keys as escape codes: needed for their release
inline constexpr int kReportText = 16;
/// What the console asks for: press/repeat/release of every key, with the shifted key and the
/// text so that `A` and `?` are told from `a` and `/` on any layout.
inline constexpr int kConsoleFlags =
    kDisambiguate | kReportEventTypes | kReportAlternateKeys | kReportAllKeys | kReportText;

/// Asks for the current flags, then for the primary device attributes: a terminal that knows
/// the protocol answers the first before the second; one that does not answers only the second.
inline constexpr std::string_view kQuery = "\x1b[?u\x1b[c";
/// Pops the flags pushed at start (the terminal's previous keyboard mode comes back).
inline constexpr std::string_view kPop = "\x1b[<u";
/// Pushes `flags` onto the terminal's keyboard-mode stack: "\x1b[>31u".
std::string push(int flags);
}  // namespace kitty

/// What the terminal answered to kitty::kQuery so far.
struct KittyDetection {
  enum class State : std::uint8_t {
    Waiting,      ///< no device-attributes reply yet: read more (or give up on a timeout)
    Supported,    ///< a flags reply came before the device attributes
    Unsupported,  ///< the device attributes came without a flags reply
  };
  State state = State::Waiting;
  /// A flags reply has come (Supported, or Waiting for the device attributes still: a reader
  /// that gives up waiting may count it as supported).
  bool flags_reply = false;
  int flags = 0;  ///< the flags the terminal reported
};

/// Reads the replies to kitty::kQuery from the bytes received so far. Other bytes (a key typed
/// meanwhile, other replies) are skipped.
KittyDetection parse_kitty_detection(std::string_view replies);

/// Turns the bytes a terminal sends into key events: the kitty protocol's `CSI code ; mods:event
/// ; text u`, the legacy forms it keeps for arrows, home/end, F1-F4 (`CSI 1 ; mods:event A`,
/// `SS3 A`) and the `CSI n ~` keys, plain bytes (text, enter, tab, backspace, ctrl+letter).
/// A sequence split across reads is kept until its end arrives. Pure: no terminal needed.
class KittyKeyParser {
 public:
  /// Parses `bytes` (after whatever is still pending) and appends the complete events to `out`.
  void feed(std::string_view bytes, std::vector<KeyEvent>& out);
  /// No further bytes came for a while: a pending lone ESC is the esc key; any other unfinished
  /// sequence is dropped.
  void flush(std::vector<KeyEvent>& out);
  /// Bytes of an unfinished sequence are waiting.
  bool pending() const { return !buffer_.empty(); }

 private:
  std::string buffer_;
};

}  // namespace snake
