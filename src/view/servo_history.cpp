// Recent tracking errors per servo (the servo table's sparklines), the last minute of every
// signal the strip charts plot, and the dry run's trail on the ground (the world view).
#include <algorithm>
#include <cmath>
#include <limits>

#include "snake/view/console_view.hpp"

namespace snake {

ServoHistory::ServoHistory(std::size_t modules) : samples_(modules), counts_(modules, 0) {}

namespace {

constexpr std::size_t kPerModule = 5;  ///< desired, goal, present, current, temperature
constexpr float kGap = std::numeric_limits<float>::quiet_NaN();

/// A value as the rings keep it: a float, NaN for anything not finite (or beyond a float).
float stored(double v) {
  if (!std::isfinite(v) || std::abs(v) > static_cast<double>(std::numeric_limits<float>::max())) {
    return kGap;
  }
  return static_cast<float>(v);
}

}  // namespace

void ServoHistory::clear() {
  std::fill(counts_.begin(), counts_.end(), 0);
  trail_count_ = 0;
  plot_count_ = 0;
  plot_source_since_ = 0;
  plot_late_max_s_ = 0.0;
  plot_late_pending_ = false;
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
  add_plot(snapshot);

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

std::size_t ServoHistory::plot_row(PlotSeries series, std::size_t index) const {
  switch (series) {
    case PlotSeries::Parameter:
      return (plot_modules_ * kPerModule + index) * kPlotCapacity;
    case PlotSeries::Lateness:
      return (plot_modules_ * kPerModule + plot_params_) * kPlotCapacity;
    default:
      return (index * kPerModule + static_cast<std::size_t>(series)) * kPlotCapacity;
  }
}

void ServoHistory::add_plot(const LoopSnapshot& snapshot) {
  const double t = snapshot.t_s;
  if (!std::isfinite(t)) return;
  const std::size_t modules = std::min(snapshot.feedback.size(), snapshot.desired_deg.size());
  const std::size_t params = snapshot.param_value.size();
  if (plot_t_.empty() || modules != plot_modules_ || params != plot_params_) {
    // Sized once for the loop's snapshots (their sizes never change while it runs).
    plot_modules_ = modules;
    plot_params_ = params;
    plot_t_.assign(kPlotCapacity, 0.0);
    plot_values_.assign((modules * kPerModule + params + 1) * kPlotCapacity, kGap);
    plot_count_ = 0;
    plot_source_since_ = 0;
    plot_late_pending_ = false;
  }
  if (plot_count_ > 0) {
    const double last = plot_t_[(plot_count_ - 1) % kPlotCapacity];
    // A clock that went back is another run (or a replay that went back): start again.
    if (t < last) {
      plot_count_ = 0;
      plot_source_since_ = 0;
      plot_late_pending_ = false;
    }
  }
  // The worst lateness also of the snapshots thinned away: a late tick is what a lateness plot
  // is for.
  const double late = std::isfinite(snapshot.late_s) ? snapshot.late_s : 0.0;
  plot_late_max_s_ = plot_late_pending_ ? std::max(plot_late_max_s_, late) : late;
  plot_late_pending_ = true;
  if (plot_count_ > 0 && t - plot_t_[(plot_count_ - 1) % kPlotCapacity] < kPlotSpacingS) return;

  const std::size_t slot = plot_count_ % kPlotCapacity;
  plot_t_[slot] = t;
  for (std::size_t m = 0; m < modules; ++m) {
    const ServoFeedback& f = snapshot.feedback[m];
    const double goal = m < snapshot.goal_deg.size() ? snapshot.goal_deg[m] : std::nan("");
    plot_values_[plot_row(PlotSeries::Desired, m) + slot] = stored(snapshot.desired_deg[m]);
    plot_values_[plot_row(PlotSeries::Goal, m) + slot] = stored(goal);
    // An old reading is no sample of now: a gap, not a flat line that never was.
    plot_values_[plot_row(PlotSeries::Present, m) + slot] = f.stale ? kGap : stored(f.position_deg);
    plot_values_[plot_row(PlotSeries::Current, m) + slot] =
        f.stale || !f.current_sensed ? kGap : stored(f.current_ma);
    plot_values_[plot_row(PlotSeries::Temperature, m) + slot] =
        f.stale ? kGap : stored(f.temperature_c);
  }
  if (plot_count_ > plot_source_since_ && snapshot.gait != plot_source_) {
    plot_source_since_ = plot_count_;
  }
  plot_source_ = snapshot.gait;
  const std::size_t in_effect = std::min(snapshot.param_count, params);
  for (std::size_t p = 0; p < params; ++p) {
    plot_values_[plot_row(PlotSeries::Parameter, p) + slot] =
        p < in_effect ? stored(snapshot.param_value[p]) : kGap;
  }
  plot_values_[plot_row(PlotSeries::Lateness, 0) + slot] = stored(plot_late_max_s_);
  plot_late_pending_ = false;
  ++plot_count_;
}

void ServoHistory::plot_samples(PlotSeries series, std::size_t index, double from_s, double to_s,
                                std::vector<PlotSample>& out) const {
  out.clear();
  if (plot_count_ == 0) return;
  if (series == PlotSeries::Parameter ? index >= plot_params_
                                      : series != PlotSeries::Lateness && index >= plot_modules_) {
    return;
  }
  const std::size_t first = series == PlotSeries::Parameter ? plot_source_since_ : 0;
  const std::size_t oldest = std::max(first, plot_count_ - std::min(plot_count_, kPlotCapacity));
  const std::size_t row = plot_row(series, index);
  // Oldest first: skip to the window by halving (the times rise along the ring).
  std::size_t lo = oldest, hi = plot_count_;
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (plot_t_[mid % kPlotCapacity] < from_s) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  for (std::size_t k = lo; k < plot_count_; ++k) {
    const std::size_t slot = k % kPlotCapacity;
    if (plot_t_[slot] > to_s) break;
    out.push_back(PlotSample{plot_t_[slot], static_cast<double>(plot_values_[row + slot])});
  }
}

std::vector<PlotSample> ServoHistory::plot_samples(PlotSeries series, std::size_t index,
                                                   double from_s, double to_s) const {
  std::vector<PlotSample> out;
  plot_samples(series, index, from_s, to_s, out);
  return out;
}

double ServoHistory::plot_newest_s() const {
  return plot_count_ > 0 ? plot_t_[(plot_count_ - 1) % kPlotCapacity] : std::nan("");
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
