#pragma once

#include <string>
#include <vector>

#include "snake/control/motion_source.hpp"
#include "snake/gait/gait_params.hpp"
#include "snake/gait/gait_sampler.hpp"
#include "snake/gait/gait_spec.hpp"
#include "snake/gait/wave_phase.hpp"
#include "snake/model/robot_model.hpp"

namespace snake {

/// The differentiable gait (the paper's sine waves) as a motion source. Its waves' phases are
/// integrated (phase += omega * dt), so a frequency edit changes how fast the wave travels,
/// never where it is; every other edit ramps toward its target at a rate derived from its effect
/// on the joints (max_edit_rate), so no edit moves a joint faster than the edit budget.
class GaitMotion final : public MotionSource {
 public:
  GaitMotion(const RobotModel& robot, GaitSpec spec);
  GaitMotion(const GaitMotion&) = delete;  // params_ point into working_
  GaitMotion& operator=(const GaitMotion&) = delete;

  std::string_view name() const override { return file_.name; }
  std::string_view kind() const override { return "gait"; }
  void restart() override;
  void step(const MotionStep& step, std::span<double> out_deg) override;
  std::size_t param_count() const override { return params_.size(); }
  MotionParam param(std::size_t index) const override;
  void param_values(std::span<double> values, std::span<double> targets) const override;
  std::size_t find_param(std::string_view path) const override;
  void set_param_target(std::size_t index, double value) override;
  double file_value(std::size_t index) const override { return file_values_[index]; }
  double phase_deg() const override { return phase_.head_phase_deg(); }
  double time_s() const override { return time_s_; }
  double transition_s() const override { return file_.transition_s; }
  double peak_joint_speed_deg_s() const override;

  const GaitSpec& file_spec() const { return file_; }
  const GaitSpec& working_spec() const { return working_; }

 private:
  const RobotModel& robot_;
  GaitSpec file_;     ///< as loaded
  GaitSpec working_;  ///< the values in effect (ramping toward targets_)
  std::vector<ParamRef> params_;
  std::vector<double> targets_;
  std::vector<double> file_values_;
  GaitSampler sampler_;
  WavePhase phase_;
  GaitFrame frame_;
  double time_s_ = 0.0;
  bool ramping_ = false;  ///< some parameter has not reached its target yet
};

}  // namespace snake
