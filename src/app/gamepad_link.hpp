// The gamepad in the console: SDL's pads, through the keymap's [gamepad] mapping, into the loop.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "snake/control/control_loop.hpp"
#include "snake/gamepad/gamepad_service.hpp"
#include "snake/input/gamepad_mapper.hpp"
#include "snake/tui/console_app.hpp"

namespace snake::app {

/// Runs the mapper on the gamepad's poll thread: the stop goes to the loop's stop flag, motion
/// and gait commands to the loop's Gamepad queue, ui.* and servo actions without an id to the
/// console (ExternalInput), the status to the screen; a stop or fault latching rumbles the pad
/// and its LED shows the state. Destroy it before the loop: it stops the poll thread.
class GamepadLink {
 public:
  /// The link, or null with `error` set when SDL cannot start (the console then runs with the
  /// keyboard only). Problems in a controller database are appended to `warnings`.
  static std::unique_ptr<GamepadLink> start(ControlLoop& loop, const GamepadMapping& mapping,
                                            const GamepadOptions& options,
                                            std::vector<std::string>& warnings, std::string& error);
  ~GamepadLink();
  GamepadLink(const GamepadLink&) = delete;
  GamepadLink& operator=(const GamepadLink&) = delete;

  ExternalInput& external() { return external_; }

  /// One poll's worth: what the poll thread does with a sample (public for tests).
  void on_sample(std::span<const PadState> pads, double now_s);

  GamepadLink(ControlLoop& loop, const GamepadMapping& mapping);

 private:
  ControlLoop& loop_;
  GamepadMapper mapper_;
  ExternalInput external_;
  std::unique_ptr<GamepadService> service_;
  std::vector<Command> commands_;
  MotionState last_state_ = MotionState::Disarmed;
};

}  // namespace snake::app
