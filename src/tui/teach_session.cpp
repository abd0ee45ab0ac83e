// Teach-in's keyframe list: capture, order, time, and the sequence it makes.
#include "snake/tui/teach_session.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <utility>

namespace snake {
namespace {

std::string number(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace

std::string TeachSession::capture(std::span<const double> pose_deg, std::string name) {
  if (keyframes_.size() >= kMaxKeyframes) {
    return "the sequence has " + std::to_string(kMaxKeyframes) + " keyframes, the most it can have";
  }
  if (pose_deg.empty()) return "no pose to capture";
  if (!keyframes_.empty() && pose_deg.size() != keyframes_.front().angles_deg.size()) {
    return "the pose has " + std::to_string(pose_deg.size()) + " modules, the keyframes " +
           std::to_string(keyframes_.front().angles_deg.size());
  }
  for (std::size_t m = 0; m < pose_deg.size(); ++m) {
    if (!std::isfinite(pose_deg[m])) return "module " + std::to_string(m) + " has no finite angle";
  }
  TeachKeyframe k;
  k.name = std::move(name);
  k.angles_deg.assign(pose_deg.begin(), pose_deg.end());
  k.move_s = kDefaultMoveS;
  const std::size_t at = keyframes_.empty() ? 0 : selected_ + 1;
  keyframes_.insert(keyframes_.begin() + static_cast<std::ptrdiff_t>(at), std::move(k));
  selected_ = at;
  return "";
}

bool TeachSession::remove() {
  if (keyframes_.empty()) return false;
  keyframes_.erase(keyframes_.begin() + static_cast<std::ptrdiff_t>(selected_));
  if (selected_ >= keyframes_.size() && selected_ > 0) --selected_;
  return true;
}

bool TeachSession::move_up() {
  if (keyframes_.empty() || selected_ == 0) return false;
  std::swap(keyframes_[selected_], keyframes_[selected_ - 1]);
  --selected_;
  return true;
}

bool TeachSession::move_down() {
  if (selected_ + 1 >= keyframes_.size()) return false;
  std::swap(keyframes_[selected_], keyframes_[selected_ + 1]);
  ++selected_;
  return true;
}

void TeachSession::select(std::size_t index) {
  selected_ = keyframes_.empty() ? 0 : std::min(index, keyframes_.size() - 1);
}

std::string TeachSession::set_move_s(double seconds) {
  if (keyframes_.empty()) return "no keyframe selected";
  if (!std::isfinite(seconds) || seconds < kMinMoveS || seconds > kMaxMoveS) {
    return "move time must be from " + number(kMinMoveS) + " to " + number(kMaxMoveS) + " s";
  }
  keyframes_[selected_].move_s = seconds;
  return "";
}

std::string TeachSession::set_hold_s(double seconds) {
  if (keyframes_.empty()) return "no keyframe selected";
  if (!std::isfinite(seconds) || seconds < 0.0 || seconds > kMaxHoldS) {
    return "hold time must be from 0 to " + number(kMaxHoldS) + " s";
  }
  keyframes_[selected_].hold_s = seconds;
  return "";
}

SequenceSpec TeachSession::to_spec(const RobotModel& robot, const std::string& name) const {
  SequenceSpec spec;
  spec.name = name;
  spec.description = "taught in the console: " + std::to_string(keyframes_.size()) +
                     (keyframes_.size() == 1 ? " keyframe" : " keyframes");
  spec.transition_s = kTransitionS;
  spec.loop = false;
  spec.module_count = robot.module_count();
  SequencePhase phase;
  phase.name = "taught";
  phase.interpolation = Interpolation::Smooth;
  for (const TeachKeyframe& k : keyframes_) {
    Keyframe f;
    f.name = k.name;
    f.move_s = k.move_s;
    f.hold_s = k.hold_s;
    for (std::size_t m = 0; m < spec.module_count; ++m) {
      // A keyframe always has the robot's modules (captured from it); a missing one stays
      // straight rather than inventing an angle.
      f.angles_deg.push_back(Expression::constant(m < k.angles_deg.size() ? k.angles_deg[m] : 0.0));
    }
    phase.keyframes.push_back(std::move(f));
  }
  spec.phases.push_back(std::move(phase));
  return spec;
}

std::optional<double> parse_seconds(std::string_view text) {
  while (!text.empty() && text.front() == ' ') text.remove_prefix(1);
  while (!text.empty() && text.back() == ' ') text.remove_suffix(1);
  if (text.empty()) return std::nullopt;
  double v = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  // from_chars reads "nan" and "inf" too: no time is either.
  if (ec != std::errc{} || ptr != end || !std::isfinite(v)) return std::nullopt;
  return v;
}

bool valid_sequence_name(std::string_view name) {
  if (name.empty() || name.size() > 40) return false;
  const auto letter = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); };
  if (!letter(name.front())) return false;
  return std::all_of(name.begin(), name.end(), [&](char c) {
    return letter(c) || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
}

}  // namespace snake
