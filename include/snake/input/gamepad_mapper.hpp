#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "snake/control/actions.hpp"
#include "snake/control/tick_record.hpp"
#include "snake/input/gamepad.hpp"

namespace snake {

/// Steps per second an axis at full deflection (after shaping, scale 1) emits.
inline constexpr double kAxisStepsPerS = 10.0;
/// The most steps per second any axis emits, whatever its scale.
inline constexpr double kAxisMaxStepsPerS = 25.0;
/// How often a held deadman renews the input lease (well inside LoopConfig::input_lease_s).
inline constexpr double kDeadmanRenewS = 0.05;
/// How long a transient warning ("pad disconnected: gait stopping") stays in the status.
inline constexpr double kPadWarningS = 3.0;

/// An axis value (-1..1; anything not finite reads 0) shaped by its binding: |v| <= deadzone is
/// 0, the rest of the travel is rescaled to 0..1, curved by expo (v' = (1-e) v + e v^3),
/// inverted if asked, times scale. For the mapper and the input tester.
double shape_axis(const PadAxisBinding& binding, double value);

/// Whether `input` of `pad` is down: a named button only when SDL knows the pad's layout
/// (pad.mapped), a raw button by the joystick's index (out of range: up).
bool pad_input_down(const PadState& pad, const PadInput& input);
/// The value of an axis input (0 when unknown or out of range; not checked for finiteness).
double pad_input_value(const PadState& pad, const PadInput& input);

/// The binding `input` has in `layer` (a Both binding is in every layer), or nullptr.
const PadButtonBinding* find_pad_button(const GamepadMapping& mapping, const PadInput& input,
                                        PadLayer layer);
const PadAxisBinding* find_pad_axis(const GamepadMapping& mapping, const PadInput& input,
                                    PadLayer layer);

/// Turns polled pad samples into operator commands: pure, with the time passed in.
///
/// - The stop first: a button bound to motion.estop sends it on its press from any connected
///   pad, in every layer, without the deadman and before any other command of that update.
/// - The leading pad: none until a pad presses its deadman (a mapping without a deadman never
///   has one: only its stop buttons act) (the first in `pads` order wins when
///   two press at once); then only that pad acts until it disconnects. The keyboard works
///   alongside (the console submits both).
/// - Presses are rising edges; a button already down when a pad is first seen (a reconnect with
///   the deadman held) counts only after it is let go and pressed again.
/// - The deadman: motion.start (and motion.home, and the sequence gates that set the robot moving:
///   sequence.next, .back, .pause) from the pad act only while the deadman is held; the start is
///   sent held (Command::held), so the gait depends on the input lease. While the deadman stays
///   held, a held motion.start renews the lease every kDeadmanRenewS; letting go sends motion.start
///   with released = true in the same update (the loop ramps down at once). A deadman press alone
///   never starts motion: after a release, motion needs deadman + start again. A stop or disarm
///   from the pad ends the renewals too.
/// - A disconnect of the leading pad while its motion runs sends the release at once (the gait
///   stops well within 200 ms) and shows "pad disconnected: gait stopping".
/// - Axes act only on the leading pad while its deadman is held, each in its layer: shaped by
///   shape_axis, they emit steps at kAxisStepsPerS x |shaped| (at most kAxisMaxStepsPerS), the
///   first at once: gait.faster/slower (speed), steer.right/left (steer), ui.param_increase/
///   decrease (param), positive values the first of each pair. A NaN axis reads 0 and is counted.
///
/// Commands go out as the bindings wrote them: ui.* actions are the console's, servo.* ones
/// without an id want the selected servo filled in, as for keys. Not thread-safe: one thread
/// calls update(), observe_motion() and status().
class GamepadMapper {
 public:
  explicit GamepadMapper(const GamepadMapping& mapping);

  /// One poll of every connected pad (as the gamepad module reports them, in connection order).
  /// Appends the commands to send to `out`, the stop first.
  void update(std::span<const PadState> pads, double now_s, std::vector<Command>& out);

  /// The control loop's motion state as the console last saw it. Call it before each update:
  /// the lease is then renewed only while the loop runs, so a gait stopped by anyone (the
  /// keyboard's stop, a fault, a lapsed lease) is never restarted by a held renewal, and a start
  /// refused while disarmed does not start the gait when it is armed later. Without any call the
  /// renewals go out whenever the pad's motion is held.
  void observe_motion(MotionState state);

  /// Which pad leads, its layer and deadman, warnings; `pads` as last updated (`enabled` is the
  /// gamepad module's to set).
  const GamepadStatus& status() const { return status_; }

 private:
  struct PadMemory {
    int instance_id = -1;
    std::array<bool, kPadButtons> buttons{};
    std::vector<std::uint8_t> raw_buttons;
    bool mapped = false;
  };
  struct AxisRate {
    double accumulated = 0.0;
    int sign = 0;
  };

  bool was_down(const PadMemory& memory, const PadInput& input) const;
  bool pressed(const PadState& pad, const PadMemory& memory, const PadInput& input) const;
  void lose_active(double now_s, std::vector<Command>& out);
  void act_on_button(const PadButtonBinding& binding, bool deadman, double now_s,
                     std::vector<Command>& out);
  void drive_axes(const PadState& pad, PadLayer layer, bool deadman, double dt_s,
                  std::vector<Command>& out);
  void release_motion(std::vector<Command>& out);
  void warn(std::string text, double now_s);
  void publish(std::span<const PadState> pads, double now_s);

  GamepadMapping mapping_;
  std::vector<PadMemory> memory_;
  std::vector<AxisRate> rates_;  ///< one per mapping_.axes entry
  int active_ = -1;
  PadLayer layer_ = PadLayer::Base;
  bool deadman_ = false;
  bool motion_held_ = false;  ///< the pad started held motion and its deadman is still down
  double last_renew_s_ = -1e9;
  double last_now_s_ = 0.0;
  bool have_time_ = false;
  bool observed_ = false;  ///< observe_motion() was called
  bool loop_running_ = false;
  std::string warning_;
  double warning_until_s_ = -1e9;
  GamepadStatus status_;
};

}  // namespace snake
