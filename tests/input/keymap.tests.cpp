// Key chords have one canonical name each, so that a keymap, the terminal adapter and the footer
// agree on what a key is called.

#include "snake/input/keymap.hpp"

#include <catch2/catch.hpp>

using namespace snake;

namespace {

Binding bind(std::string chord, ActionId action, BindingMode mode = BindingMode::Toggle) {
  Binding b;
  b.chord = std::move(chord);
  b.command.action = action;
  b.command.held = mode == BindingMode::Hold;
  b.mode = mode;
  return b;
}

Keymap sample() {
  Keymap k;
  k.name = "test";
  k.bindings = {bind("space", ActionId::MotionEstop),
                bind("s", ActionId::MotionStart),
                bind("w", ActionId::MotionStart, BindingMode::Hold),
                bind("S", ActionId::MotionStop),
                bind("ctrl+x", ActionId::AppQuit),
                bind("up", ActionId::UiParamPrev),
                bind("+", ActionId::UiParamIncrease)};
  return k;
}

}  // namespace

TEST_CASE("Single printable characters are chords as they are, case and all", "[input]") {
  for (const char* c : {"a", "A", "z", "0", "9", "?", "+", "=", "-", "<", ">", "~", "!", "/"}) {
    INFO(c);
    CHECK(normalise_chord(c) == std::string(c));
  }
}

TEST_CASE("A literal space is the space key", "[input]") {
  CHECK(normalise_chord(" ") == "space");
}

TEST_CASE("Named keys are case-insensitive and come out lower case", "[input]") {
  CHECK(normalise_chord("space") == "space");
  CHECK(normalise_chord("Space") == "space");
  CHECK(normalise_chord("SPACE") == "space");
  CHECK(normalise_chord("Enter") == "enter");
  CHECK(normalise_chord("PgUp") == "pgup");
  CHECK(normalise_chord("PGDN") == "pgdn");
  CHECK(normalise_chord("F1") == "f1");
  CHECK(normalise_chord("f12") == "f12");
  for (const char* k :
       {"tab", "esc", "backspace", "delete", "insert", "home", "end", "up", "down", "left", "right",
        "f2",  "f3",  "f4",        "f5",     "f6",     "f7",   "f8",  "f9", "f10",  "f11"}) {
    INFO(k);
    CHECK(normalise_chord(k) == std::string(k));
  }
}

TEST_CASE("Ctrl and a letter is a chord in lower case", "[input]") {
  CHECK(normalise_chord("ctrl+x") == "ctrl+x");
  CHECK(normalise_chord("CTRL+X") == "ctrl+x");
  CHECK(normalise_chord("Ctrl+a") == "ctrl+a");
  CHECK(normalise_chord("ctrl+Z") == "ctrl+z");
}

TEST_CASE("Ctrl chords a terminal sends as tab or enter are those keys", "[input]") {
  CHECK(normalise_chord("ctrl+i") == "tab");
  CHECK(normalise_chord("ctrl+m") == "enter");
  CHECK(normalise_chord("ctrl+j") == "enter");
}

TEST_CASE("Anything else is not a chord", "[input]") {
  for (const char* bad : {"",       "spacebar", "ab",       "f0",      "f13",     "ctrl+", "ctrl+1",
                          "ctrl++", "ctrl-x",   "ctrl+ab",  "alt+x",   "shift+a", "\t",    "\x7f",
                          " a",     "a ",       "\xc3\xa9", "page up", "return",  "escape"}) {
    INFO('"' << bad << '"');
    CHECK_FALSE(normalise_chord(bad).has_value());
  }
}

TEST_CASE("find returns the binding of a chord, however it is spelt", "[input]") {
  const Keymap k = sample();
  REQUIRE(k.find("space") != nullptr);
  CHECK(k.find("space")->command.action == ActionId::MotionEstop);
  CHECK(k.find("Space") == k.find("space"));
  CHECK(k.find(" ") == k.find("space"));
  CHECK(k.find("CTRL+X")->command.action == ActionId::AppQuit);
  CHECK(k.find("UP")->command.action == ActionId::UiParamPrev);
  CHECK(k.find("+")->command.action == ActionId::UiParamIncrease);
}

TEST_CASE("find tells upper from lower case letters", "[input]") {
  const Keymap k = sample();
  CHECK(k.find("s")->command.action == ActionId::MotionStart);
  CHECK(k.find("S")->command.action == ActionId::MotionStop);
}

TEST_CASE("find returns nothing for an unbound key or a non-chord", "[input]") {
  const Keymap k = sample();
  CHECK(k.find("q") == nullptr);
  CHECK(k.find("down") == nullptr);
  CHECK(k.find("spacebar") == nullptr);
  CHECK(k.find("") == nullptr);
  CHECK(Keymap{}.find("space") == nullptr);
}

TEST_CASE("find keeps a hold binding's mode and held command", "[input]") {
  const Keymap k = sample();
  const Binding* w = k.find("w");
  REQUIRE(w != nullptr);
  CHECK(w->mode == BindingMode::Hold);
  CHECK(w->command.held);
  CHECK_FALSE(k.find("s")->command.held);
}

TEST_CASE("chord_for gives the first chord bound to an action, in file order", "[input]") {
  const Keymap k = sample();
  CHECK(k.chord_for(ActionId::MotionEstop) == "space");
  CHECK(k.chord_for(ActionId::MotionStart) == "s");
  CHECK(k.chord_for(ActionId::AppQuit) == "ctrl+x");
}

TEST_CASE("chord_for gives an empty string for an unbound action", "[input]") {
  const Keymap k = sample();
  CHECK(k.chord_for(ActionId::MotionArm).empty());
  CHECK(Keymap{}.chord_for(ActionId::MotionEstop).empty());
}
