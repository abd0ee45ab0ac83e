#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "snake/gait/sequence_spec.hpp"
#include "snake/model/robot_model.hpp"
#include "snake/view/console_view.hpp"

namespace snake {

/// Teach-in's keyframe list: poses captured from the robot, put in order, timed, and turned into a
/// SequenceSpec (one keyframe phase) to play or save. Pure: no terminal, no files, no clock; the
/// console's key handler drives it and copies it to the screen (TeachScreen).
class TeachSession {
 public:
  static constexpr double kDefaultMoveS = 2.0;  ///< a new keyframe's time to reach it
  static constexpr double kMinMoveS = 0.2;
  static constexpr double kMaxMoveS = 60.0;
  static constexpr double kMaxHoldS = 60.0;
  static constexpr std::size_t kMaxKeyframes = 99;
  /// The loop's blend into a taught sequence: the robot may be anywhere when it starts.
  static constexpr double kTransitionS = 2.0;
  /// Playback runs at this clock speed: slowly, so a wrong pose is seen before it is reached.
  static constexpr double kPlaySpeed = 0.5;

  /// Adds `pose_deg` (one joint angle per module, every one finite; the same module count as the
  /// keyframes before) after the selected keyframe, selects it and returns "", or returns why not.
  std::string capture(std::span<const double> pose_deg, std::string name = {});
  /// Deletes the selected keyframe (the one after it is selected, or the new last); false when
  /// there is none.
  bool remove();
  /// Swaps the selected keyframe with the one before / after it (it stays selected).
  bool move_up();
  bool move_down();
  void select(std::size_t index);
  /// Sets the selected keyframe's times: "" when set, else why (not finite, out of range, none
  /// selected); nothing changes then.
  std::string set_move_s(double seconds);
  std::string set_hold_s(double seconds);

  std::size_t size() const { return keyframes_.size(); }
  bool empty() const { return keyframes_.empty(); }
  std::size_t selected() const { return selected_; }
  const std::vector<TeachKeyframe>& keyframes() const { return keyframes_; }

  /// The keyframes as a one-shot sequence called `name` for `robot`: one smooth keyframe phase,
  /// constant angles, each keyframe's times, a kTransitionS blend in.
  SequenceSpec to_spec(const RobotModel& robot, const std::string& name) const;

 private:
  std::vector<TeachKeyframe> keyframes_;
  std::size_t selected_ = 0;
};

/// A typed number of seconds ("1.5", "2", "0.25"): a finite decimal and nothing else.
std::optional<double> parse_seconds(std::string_view text);

/// Whether `name` can name a sequence (and its file NAME.toml): 1 to 40 letters, digits, '_' or
/// '-', starting with a letter.
bool valid_sequence_name(std::string_view name);

}  // namespace snake
