#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "snake/control/actions.hpp"

namespace snake {

/// Game-controller buttons by SDL's names, in SDL_GameControllerButton's order.
enum class PadButton : std::uint8_t {
  A,
  B,
  X,
  Y,
  Back,
  Guide,
  Start,
  LeftStick,
  RightStick,
  LeftShoulder,
  RightShoulder,
  DpUp,
  DpDown,
  DpLeft,
  DpRight,
  Misc1,
  Paddle1,
  Paddle2,
  Paddle3,
  Paddle4,
  Touchpad,
  Count
};

/// Game-controller axes by SDL's names, in SDL_GameControllerAxis's order.
enum class PadAxis : std::uint8_t {
  LeftX,
  LeftY,
  RightX,
  RightY,
  TriggerLeft,
  TriggerRight,
  Count
};

inline constexpr std::size_t kPadButtons = static_cast<std::size_t>(PadButton::Count);
inline constexpr std::size_t kPadAxes = static_cast<std::size_t>(PadAxis::Count);

/// SDL's power levels (SDL_JoystickPowerLevel), Unknown where the device does not say.
enum class PadPower : std::int8_t { Unknown = -1, Empty, Low, Medium, Full, Wired, Max };

/// One pad as the gamepad thread last polled it. Sticks are -1..1 (SDL's sign: y down is
/// positive), triggers 0..1, every value checked finite and in range by the gamepad module.
struct PadState {
  int instance_id = -1;  ///< SDL's joystick instance id: stable while the pad stays plugged in
  std::string name;
  std::string guid;
  bool mapped = false;  ///< SDL knows its layout (a game controller): the named inputs are valid
  std::array<bool, kPadButtons> buttons{};
  std::array<double, kPadAxes> axes{};
  /// The joystick's own inputs by index, for devices SDL has no mapping for.
  std::vector<std::uint8_t> raw_buttons;
  std::vector<double> raw_axes;
  PadPower power = PadPower::Unknown;
};

/// An input of a pad as a mapping names it: by SDL name, or by the joystick's raw index.
struct PadInput {
  enum class Kind : std::uint8_t { Button, Axis, RawButton, RawAxis };
  Kind kind = Kind::Button;
  int index = 0;  ///< PadButton / PadAxis value, or the raw index

  friend bool operator==(const PadInput&, const PadInput&) = default;
};

/// Which layer a binding belongs to: the base one, the one the modifier button selects, or both.
enum class PadLayer : std::uint8_t { Base, Modifier, Both };

/// A button (or a raw button) -> an action, with its arguments.
struct PadButtonBinding {
  PadInput input;
  PadLayer layer = PadLayer::Base;
  Command command;
  std::string action_text;  ///< as written: "gait.set lateral.amplitude_deg 35"
  int line = 0;             ///< where the binding is in its file
};

/// What an axis drives continuously.
enum class AxisControl : std::uint8_t {
  Speed,  ///< the gait's speed factor
  Steer,  ///< the lateral offset (steering)
  Param,  ///< the parameter under the console's cursor
};

/// An axis -> a continuous control, shaped: |v| <= deadzone is 0; outside it the rest of the
/// travel is rescaled to 0..1, curved by expo (0 linear .. 1 cubic), inverted if asked, times
/// scale.
struct PadAxisBinding {
  PadInput input;
  PadLayer layer = PadLayer::Base;
  AxisControl control = AxisControl::Steer;
  double deadzone = 0.1;  ///< 0..0.9
  double scale = 1.0;     ///< finite, 0 < scale <= 10
  double expo = 0.0;      ///< 0..1
  bool invert = false;
  int line = 0;
};

/// The `[gamepad]` part of a keymap file.
struct GamepadMapping {
  bool present = false;              ///< the keymap has a [gamepad] part
  std::optional<PadInput> deadman;   ///< must be held for motion while the pad leads
  std::optional<PadInput> modifier;  ///< held: the Modifier layer's meanings
  std::vector<PadButtonBinding> buttons;
  std::vector<PadAxisBinding> axes;
};

/// "a", "leftshoulder", "dpup" ... (SDL's names); nothing for an unknown name.
std::optional<PadButton> pad_button_named(std::string_view name);
std::optional<PadAxis> pad_axis_named(std::string_view name);
std::string_view pad_button_name(PadButton button);
std::string_view pad_axis_name(PadAxis axis);
/// "empty", "low", "medium", "full", "wired", "unknown".
std::string_view pad_power_name(PadPower power);

/// What the console shows of the gamepads: published by the gamepad thread, read by the UI.
struct GamepadStatus {
  bool enabled = false;        ///< SDL's joystick subsystem is running (not --no-joystick)
  std::vector<PadState> pads;  ///< connected pads, in the order they were connected
  int active_instance = -1;    ///< the pad that leads; -1: the keyboard leads
  PadLayer layer = PadLayer::Base;
  bool deadman_held = false;
  std::string warning;  ///< "pad battery low", "pad disconnected: gait stopping", ...
  /// Motion started from the leading pad runs while its deadman is held (the mapper renews the
  /// control loop's input lease).
  bool motion_held = false;
  /// Axis samples that were not finite numbers (each read as 0), since the start.
  std::uint64_t nan_axis_values = 0;
};

}  // namespace snake
