// Least-squares fit of travelling sine waves per axis to sampled joint trajectories.
#include "snake/kinematics/sine_fit.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "snake/core/angles.hpp"

namespace snake {
namespace {

using Complex = std::complex<double>;
constexpr double kTwoPi = 6.283185307179586476925;

/// One fitted wave: a * sin(x) + b * cos(x), x = spatial * n + (360 k r / rows) (degrees).
struct Wave {
  std::size_t k = 0;
  double spatial_deg = 0.0;
  double a = 0.0;
  double b = 0.0;
};

/// The samples of one axis: its modules' indices and their angles, [module][row].
struct AxisSamples {
  std::vector<std::size_t> modules;
  std::vector<std::vector<double>> values;
  std::size_t rows = 0;
};

double wave_arg_rad(const Wave& w, std::size_t n, std::size_t r, std::size_t rows) {
  const double time_turns = static_cast<double>((w.k * r) % rows) / static_cast<double>(rows);
  return deg_to_rad(w.spatial_deg * static_cast<double>(n)) + kTwoPi * time_turns;
}

/// The fit of one axis, grown one wave at a time.
class AxisFit {
 public:
  AxisFit(const AxisSamples& s, std::size_t max_harmonic) : s_(s) {
    max_k_ = std::min(max_harmonic, s.rows >= 1 ? (s.rows - 1) / 2 : 0);
    bool one_parity = true;
    for (std::size_t n : s.modules) one_parity = one_parity && (n % 2 == s.modules.front() % 2);
    half_span_deg_ = one_parity ? 90.0 : 180.0;
    refit();
  }

  const std::vector<Wave>& waves() const { return waves_; }
  double offset() const { return offset_; }
  std::size_t count() const { return waves_.size(); }

  /// Per module of the axis: the rms of what is left.
  std::vector<double> rms() const {
    std::vector<double> out;
    for (const std::vector<double>& row : residual_) {
      double sum = 0.0;
      for (double v : row) sum += v * v;
      out.push_back(std::sqrt(sum / static_cast<double>(s_.rows)));
    }
    return out;
  }
  double worst_rms() const {
    const std::vector<double> r = rms();
    return r.empty() ? 0.0 : *std::max_element(r.begin(), r.end());
  }

  /// Adds the wave that takes out the most of the residual and refits; false if nothing is left.
  bool grow() {
    double total = 0.0;
    for (const std::vector<double>& row : residual_) {
      for (double v : row) total += v * v;
    }
    const double cells = static_cast<double>(s_.rows * s_.modules.size());
    if (cells == 0.0 || total / cells < 1e-20) return false;
    Wave best;
    double best_power = 0.0;
    for (std::size_t k = 0; k <= max_k_; ++k) {
      const std::vector<Complex> z = coefficients(k);
      const double step = 0.25;
      const double lo = k == 0 ? 0.0 : -half_span_deg_;  // still: s and -s span the same shapes
      double s_best = lo;
      double p_best = -1.0;
      for (double sd = lo; sd < half_span_deg_; sd += step) {
        const double p = power(k, z, sd);
        if (p > p_best) p_best = p, s_best = sd;
      }
      const double s_fine = golden_max(k, z, s_best - step, s_best + step);
      const double p_fine = power(k, z, s_fine);
      if (p_fine > best_power) {
        best_power = p_fine;
        best.k = k;
        best.spatial_deg = s_fine;
      }
    }
    if (!(best_power > 1e-12 * total)) return false;
    waves_.push_back(best);
    refit();
    if (!plausible()) {
      // A wave nearly in the span of the others (with a few modules per axis, still waves of
      // close spatial frequencies are): least squares then balances huge amplitudes against
      // each other, a gait no servo should be asked to evaluate. Stop at the waves before it.
      waves_.pop_back();
      refit();
      return false;
    }
    return true;
  }

 private:
  /// z_j = sum over rows of residual * e^{i omega_k t}: module j's Fourier coefficient.
  std::vector<Complex> coefficients(std::size_t k) const {
    std::vector<Complex> z(s_.modules.size());
    for (std::size_t j = 0; j < s_.modules.size(); ++j) {
      Complex acc = 0.0;
      for (std::size_t r = 0; r < s_.rows; ++r) {
        const double turns = static_cast<double>((k * r) % s_.rows) / static_cast<double>(s_.rows);
        acc += residual_[j][r] * std::polar(1.0, kTwoPi * turns);
      }
      z[j] = acc;
    }
    return z;
  }

  /// How much of the residual's sum of squares the wave (k, s) takes out: g' G^+ g, g the
  /// residual's projections on its sine and cosine columns, G their Gram matrix. A moving wave's
  /// columns are orthogonal over whole periods (G = rows * modules / 2); a still one's are
  /// centred, as the offset is fitted with it.
  double power(std::size_t k, const std::vector<Complex>& z, double spatial_deg) const {
    Eigen::Vector2d g = Eigen::Vector2d::Zero();
    Eigen::Matrix2d gram = Eigen::Matrix2d::Zero();
    double sin_sum = 0.0;
    double cos_sum = 0.0;
    for (std::size_t j = 0; j < s_.modules.size(); ++j) {
      const double x = deg_to_rad(spatial_deg * static_cast<double>(s_.modules[j]));
      const Complex turned = std::polar(1.0, x) * z[j];
      g += Eigen::Vector2d(turned.imag(), turned.real());
      if (k == 0) {
        const double sn = std::sin(x);
        const double cs = std::cos(x);
        gram += Eigen::Matrix2d{{sn * sn, sn * cs}, {sn * cs, cs * cs}};
        sin_sum += sn;
        cos_sum += cs;
      }
    }
    const double rows = static_cast<double>(s_.rows);
    const double count = static_cast<double>(s_.modules.size());
    if (k == 0) {
      gram -=
          Eigen::Vector2d(sin_sum, cos_sum) * Eigen::Vector2d(sin_sum, cos_sum).transpose() / count;
      gram *= rows;
    } else {
      gram = Eigen::Matrix2d::Identity() * rows * count / 2.0;
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(gram);
    const double top = eig.eigenvalues()(1);
    double p = 0.0;
    for (int i = 0; i < 2; ++i) {
      const double lambda = eig.eigenvalues()(i);
      if (lambda > 1e-9 * top && lambda > 0.0) {
        const double c = eig.eigenvectors().col(i).dot(g);
        p += c * c / lambda;
      }
    }
    return p;
  }

  double golden_max(std::size_t k, const std::vector<Complex>& z, double a, double b) const {
    const double ratio = 0.6180339887498949;
    double c = b - ratio * (b - a);
    double d = a + ratio * (b - a);
    double pc = power(k, z, c);
    double pd = power(k, z, d);
    for (int i = 0; i < 200 && b - a > 1e-11; ++i) {
      if (pc > pd) {
        b = d, d = c, pd = pc;
        c = b - ratio * (b - a);
        pc = power(k, z, c);
      } else {
        a = c, c = d, pc = pd;
        d = a + ratio * (b - a);
        pd = power(k, z, d);
      }
    }
    return 0.5 * (a + b);
  }

  /// Whether no wave and not the offset is larger than twice the largest angle fitted (plus a
  /// degree): amplitudes beyond the data only cancel each other.
  bool plausible() const {
    double peak = 0.0;
    for (const std::vector<double>& row : s_.values) {
      for (double v : row) peak = std::max(peak, std::abs(v));
    }
    const double bound = 2.0 * peak + 1.0;
    if (!(std::abs(offset_) <= bound)) return false;
    for (const Wave& w : waves_) {
      if (!(std::hypot(w.a, w.b) <= bound)) return false;
    }
    return true;
  }

  /// The offset and every wave's a, b by linear least squares; the residual from them.
  void refit() {
    const std::size_t m = s_.modules.size();
    const std::size_t rows = s_.rows;
    const auto cols = static_cast<Eigen::Index>(1 + 2 * waves_.size());
    Eigen::MatrixXd x(static_cast<Eigen::Index>(m * rows), cols);
    Eigen::VectorXd y(static_cast<Eigen::Index>(m * rows));
    Eigen::Index i = 0;
    for (std::size_t j = 0; j < m; ++j) {
      for (std::size_t r = 0; r < rows; ++r, ++i) {
        y(i) = s_.values[j][r];
        x(i, 0) = 1.0;
        for (std::size_t w = 0; w < waves_.size(); ++w) {
          const double arg = wave_arg_rad(waves_[w], s_.modules[j], r, rows);
          x(i, static_cast<Eigen::Index>(1 + 2 * w)) = std::sin(arg);
          x(i, static_cast<Eigen::Index>(2 + 2 * w)) = std::cos(arg);
        }
      }
    }
    const Eigen::VectorXd c = x.colPivHouseholderQr().solve(y);
    offset_ = c(0);
    for (std::size_t w = 0; w < waves_.size(); ++w) {
      waves_[w].a = c(static_cast<Eigen::Index>(1 + 2 * w));
      waves_[w].b = c(static_cast<Eigen::Index>(2 + 2 * w));
    }
    const Eigen::VectorXd left = y - x * c;
    residual_.assign(m, std::vector<double>(rows));
    i = 0;
    for (std::size_t j = 0; j < m; ++j) {
      for (std::size_t r = 0; r < rows; ++r, ++i) residual_[j][r] = left(i);
    }
  }

  const AxisSamples& s_;
  std::size_t max_k_ = 0;
  double half_span_deg_ = 90.0;
  std::vector<Wave> waves_;
  double offset_ = 0.0;
  std::vector<std::vector<double>> residual_;
};

double wrap_deg(double deg) {
  double w = std::fmod(deg, 360.0);
  if (w > 180.0) w -= 360.0;
  if (w <= -180.0) w += 360.0;
  return w;
}

void check_samples(const RobotModel& robot, std::span<const std::vector<double>> samples,
                   double dt_s) {
  if (samples.empty()) throw std::invalid_argument("fit_sines: no samples");
  if (!std::isfinite(dt_s) || !(dt_s > 0.0)) {
    throw std::invalid_argument("fit_sines: the sample interval must be a positive number");
  }
  for (std::size_t r = 0; r < samples.size(); ++r) {
    if (samples[r].size() != robot.module_count()) {
      throw std::invalid_argument("fit_sines: row " + std::to_string(r) + " has " +
                                  std::to_string(samples[r].size()) + " angles for " +
                                  std::to_string(robot.module_count()) + " modules");
    }
    for (double v : samples[r]) {
      if (!std::isfinite(v)) {
        throw std::invalid_argument("fit_sines: row " + std::to_string(r) +
                                    " has an angle that is not a number");
      }
    }
  }
}

}  // namespace

SineFit fit_sines(const RobotModel& robot, std::span<const std::vector<double>> samples,
                  double dt_s, const SineFitOptions& options) {
  check_samples(robot, samples, dt_s);
  const std::size_t rows = samples.size();
  const double period_s = static_cast<double>(rows) * dt_s;

  SineFit fit;
  fit.gait.name = "fitted";
  fit.gait.description = "Sines fitted to " + std::to_string(rows) + " samples";
  fit.rms_error_deg.assign(robot.module_count(), 0.0);
  for (Axis axis : {Axis::Vertical, Axis::Lateral}) {
    AxisSamples s;
    s.rows = rows;
    for (std::size_t n = 0; n < robot.module_count(); ++n) {
      if (robot.axis_of(n, Orientation::Upright) != axis) continue;
      s.modules.push_back(n);
      std::vector<double> column(rows);
      for (std::size_t r = 0; r < rows; ++r) column[r] = samples[r][n];
      s.values.push_back(std::move(column));
    }
    AxisWave& wave = fit.gait.axis(axis);
    if (s.modules.empty()) continue;

    AxisFit axis_fit(s, options.max_harmonic);
    const std::size_t cap = options.components > 0
                                ? options.components
                                : std::max<std::size_t>(1, options.max_components);
    while (axis_fit.count() < cap) {
      if (options.components == 0 && axis_fit.worst_rms() <= options.target_rms_deg) break;
      if (!axis_fit.grow()) break;
    }

    std::vector<Wave> waves = axis_fit.waves();
    std::stable_sort(waves.begin(), waves.end(), [](const Wave& x, const Wave& y) {
      return std::hypot(x.a, x.b) > std::hypot(y.a, y.b);
    });
    std::vector<SineComponent> components;
    for (const Wave& w : waves) {
      SineComponent c;
      c.amplitude_deg = std::hypot(w.a, w.b);
      c.spatial_freq_deg = w.spatial_deg;
      c.temporal_freq_deg_s = static_cast<double>(w.k) * 360.0 / period_s;
      c.phase_deg = wrap_deg(rad_to_deg(std::atan2(w.b, w.a)));
      components.push_back(c);
    }
    wave.offset_deg = axis_fit.offset();
    if (!components.empty()) {
      wave.base = components.front();
      wave.extra.assign(components.begin() + 1, components.end());
    }
    fit.axis_components[static_cast<std::size_t>(axis)] = components.size();
    fit.components = std::max(fit.components, components.size());
    const std::vector<double> rms = axis_fit.rms();
    for (std::size_t j = 0; j < s.modules.size(); ++j) fit.rms_error_deg[s.modules[j]] = rms[j];
  }
  for (double e : fit.rms_error_deg) fit.max_rms_error_deg = std::max(fit.max_rms_error_deg, e);
  return fit;
}

}  // namespace snake
