#pragma once

#include <string>
#include <vector>

#include "snake/control/motion_source.hpp"
#include "snake/gait/sequence_player.hpp"
#include "snake/gait/sequence_spec.hpp"
#include "snake/model/robot_model.hpp"

namespace snake {

/// A keyframe sequence (stairs, gaps, a camera scan, a teach-in) as a motion source: the loop
/// blends into it, derates, limits and supervises it like any gait; the operator's gates reach
/// its player. Its clock never runs faster than wall time (the plan already moves the joints as
/// fast as the robot allows: gait.faster cannot make it exceed that) and never backwards
/// (gait.reverse has no meaning for a sequence; sequence.back retraces a move instead).
class SequenceMotion final : public MotionSource {
 public:
  SequenceMotion(const RobotModel& robot, SequenceSpec spec);

  std::string_view name() const override { return player_.spec().name; }
  std::string_view kind() const override { return "sequence"; }
  void restart() override { player_.restart(); }
  void step(const MotionStep& step, std::span<double> out_deg) override;
  std::size_t param_count() const override { return player_.param_count(); }
  MotionParam param(std::size_t index) const override;
  void param_values(std::span<double> values, std::span<double> targets) const override;
  std::size_t find_param(std::string_view path) const override;
  void set_param_target(std::size_t index, double value) override;
  double file_value(std::size_t index) const override { return player_.spec().params[index].value; }
  double phase_deg() const override;
  double time_s() const override { return player_.time_s(); }
  double transition_s() const override { return player_.spec().transition_s; }
  double peak_joint_speed_deg_s() const override { return player_.peak_joint_speed_deg_s(); }

  GateOutcome sequence_gate(SequenceGate gate) override { return player_.gate(gate); }
  SequenceStatus sequence_status() const override { return player_.status(); }
  bool finished() const override { return player_.finished(); }

  const SequenceSpec& spec() const { return player_.spec(); }

 private:
  SequencePlayer player_;
};

}  // namespace snake
