// SDL's names of game-controller buttons and axes, for mappings and the input tester.
#include "snake/input/gamepad.hpp"

namespace snake {
namespace {

// In enum order (SDL_GameControllerGetStringForButton / ...ForAxis spell them the same).
constexpr std::array<std::string_view, kPadButtons> kButtonNames = {"a",
                                                                    "b",
                                                                    "x",
                                                                    "y",
                                                                    "back",
                                                                    "guide",
                                                                    "start",
                                                                    "leftstick",
                                                                    "rightstick",
                                                                    "leftshoulder",
                                                                    "rightshoulder",
                                                                    "dpup",
                                                                    "dpdown",
                                                                    "dpleft",
                                                                    "dpright",
                                                                    "misc1",
                                                                    "paddle1",
                                                                    "paddle2",
                                                                    "paddle3",
                                                                    "paddle4",
                                                                    "touchpad"};
constexpr std::array<std::string_view, kPadAxes> kAxisNames = {
    "leftx", "lefty", "rightx", "righty", "lefttrigger", "righttrigger"};

}  // namespace

std::optional<PadButton> pad_button_named(std::string_view name) {
  for (std::size_t i = 0; i < kButtonNames.size(); ++i) {
    if (kButtonNames[i] == name) return static_cast<PadButton>(i);
  }
  return std::nullopt;
}

std::optional<PadAxis> pad_axis_named(std::string_view name) {
  for (std::size_t i = 0; i < kAxisNames.size(); ++i) {
    if (kAxisNames[i] == name) return static_cast<PadAxis>(i);
  }
  // The issue and many guides write the triggers as "triggerleft" / "triggerright".
  if (name == "triggerleft") return PadAxis::TriggerLeft;
  if (name == "triggerright") return PadAxis::TriggerRight;
  return std::nullopt;
}

std::string_view pad_button_name(PadButton button) {
  const auto i = static_cast<std::size_t>(button);
  return i < kButtonNames.size() ? kButtonNames[i] : std::string_view("?");
}

std::string_view pad_axis_name(PadAxis axis) {
  const auto i = static_cast<std::size_t>(axis);
  return i < kAxisNames.size() ? kAxisNames[i] : std::string_view("?");
}

std::string_view pad_power_name(PadPower power) {
  switch (power) {
    case PadPower::Empty:
      return "empty";
    case PadPower::Low:
      return "low";
    case PadPower::Medium:
      return "medium";
    case PadPower::Full:
      return "full";
    case PadPower::Wired:
      return "wired";
    default:
      return "unknown";
  }
}

}  // namespace snake
