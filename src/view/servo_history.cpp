// Recent tracking errors per servo (the servo table's sparklines) and the dry run's trail on the
// ground (the world view).
#include <algorithm>
#include <cmath>

#include "snake/view/console_view.hpp"

namespace snake {

ServoHistory::ServoHistory(std::size_t modules) : samples_(modules), counts_(modules, 0) {}

void ServoHistory::clear() {
  std::fill(counts_.begin(), counts_.end(), 0);
  trail_count_ = 0;
}

void ServoHistory::add(const LoopSnapshot& snapshot) {
  const std::size_t n = std::min(snapshot.feedback.size(), snapshot.goal_deg.size());
  if (samples_.size() != n) {
    samples_.resize(n);
    counts_.resize(n, 0);
  }
  for (std::size_t m = 0; m < n; ++m) {
    const ServoFeedback& f = snapshot.feedback[m];
    // An old reading is not a new sample: the sparkline would show a flat line that never was.
    if (f.stale) continue;
    samples_[m][counts_[m] % kSamples] = std::abs(snapshot.goal_deg[m] - f.position_deg);
    ++counts_[m];
  }

  const WorldSample& w = snapshot.world;
  if (!w.valid || !std::isfinite(w.x_m) || !std::isfinite(w.y_m) || !std::isfinite(w.t_s)) return;
  if (trail_count_ > 0) {
    const TrailPoint& last = trail_[(trail_count_ - 1) % kTrailCapacity];
    // A clock that went back is another run: its trail does not join this one.
    if (w.t_s < last.t_s) trail_count_ = 0;
    // Snapshots come far more often than the trail needs (and repeat a sample the model has not
    // stepped past): thinned, the ring spans its whole 30 s.
    else if (w.t_s - last.t_s < kTrailSpacingS)
      return;
  }
  trail_[trail_count_ % kTrailCapacity] = TrailPoint{w.t_s, w.x_m, w.y_m};
  ++trail_count_;
}

std::vector<TrailPoint> ServoHistory::trail() const {
  std::vector<TrailPoint> out;
  if (trail_count_ == 0) return out;
  const std::size_t take = std::min(trail_count_, kTrailCapacity);
  const double newest = trail_[(trail_count_ - 1) % kTrailCapacity].t_s;
  out.reserve(take);
  for (std::size_t k = trail_count_ - take; k < trail_count_; ++k) {
    const TrailPoint& p = trail_[k % kTrailCapacity];
    if (newest - p.t_s <= kTrailSpanS) out.push_back(p);
  }
  return out;
}

std::vector<double> ServoHistory::recent(std::size_t module, std::size_t count) const {
  std::vector<double> out;
  if (module >= samples_.size()) return out;
  const std::size_t total = counts_[module];
  const std::size_t take = std::min({count, total, kSamples});
  out.reserve(take);
  for (std::size_t k = total - take; k < total; ++k) out.push_back(samples_[module][k % kSamples]);
  return out;
}

}  // namespace snake
