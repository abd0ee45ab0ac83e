// Keymaps: key chords to actions, looked up by the console.
#include "snake/input/keymap.hpp"

#include <algorithm>
#include <array>
#include <cctype>

namespace snake {
namespace {

constexpr std::array<std::string_view, 27> kNamedKeys = {
    "space", "enter", "tab", "esc",  "backspace", "delete", "insert", "home", "end",
    "pgup",  "pgdn",  "up",  "down", "left",      "right",  "f1",     "f2",   "f3",
    "f4",    "f5",    "f6",  "f7",   "f8",        "f9",     "f10",    "f11",  "f12",
};

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](char c) {
    return static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  });
  return out;
}

}  // namespace

std::optional<std::string> normalise_chord(std::string_view chord) {
  if (chord.size() == 1) {
    const auto c = static_cast<unsigned char>(chord[0]);
    if (c == ' ') return std::string("space");
    // Control characters and anything beyond ASCII are no single key a keymap can name.
    if (c < 0x21 || c > 0x7e) return std::nullopt;
    return std::string(chord);
  }
  std::string name = lower(chord);
  if (std::find(kNamedKeys.begin(), kNamedKeys.end(), name) != kNamedKeys.end()) return name;
  constexpr std::string_view kCtrl = "ctrl+";
  if (name.size() == kCtrl.size() + 1 && name.starts_with(kCtrl)) {
    const char letter = name.back();
    if (letter < 'a' || letter > 'z') return std::nullopt;
    // A terminal sends these as the very bytes of tab and enter, so they are those keys: two
    // names for one key must not bind two actions.
    if (letter == 'i') return std::string("tab");
    if (letter == 'j' || letter == 'm') return std::string("enter");
    return name;
  }
  return std::nullopt;
}

const Binding* Keymap::find(std::string_view chord) const {
  const std::optional<std::string> normal = normalise_chord(chord);
  if (!normal) return nullptr;
  for (const Binding& b : bindings) {
    if (b.chord == *normal) return &b;
  }
  return nullptr;
}

std::string Keymap::chord_for(ActionId action) const {
  for (const Binding& b : bindings) {
    if (b.command.action == action) return b.chord;
  }
  return {};
}

}  // namespace snake
