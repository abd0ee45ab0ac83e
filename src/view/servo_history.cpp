// Recent tracking errors per servo, for the servo table's sparklines.
#include <algorithm>
#include <cmath>

#include "snake/view/console_view.hpp"

namespace snake {

ServoHistory::ServoHistory(std::size_t modules) : samples_(modules), counts_(modules, 0) {}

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
