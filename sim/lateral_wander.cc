#include "sim/lateral_wander.h"

#include <algorithm>
#include <cmath>

namespace tagfleet::sim {
namespace {

// Smoothstep x^2 (3 - 2x) on [0, 1] and its derivative.
double SmoothStep(double x, double* derivative) {
  if (x <= 0.0 || x >= 1.0) {
    *derivative = 0.0;
    return x <= 0.0 ? 0.0 : 1.0;
  }
  *derivative = 6.0 * x * (1.0 - x);
  return x * x * (3.0 - 2.0 * x);
}

}  // namespace

LateralWander LateralWander::Random(const LateralWanderSpec& spec, double run_length_m, Rng& rng) {
  LateralWander w;
  w.amplitude_m_ = spec.amplitude_m;
  w.taper_m_ = std::max(1e-3, std::min(spec.taper_m, 0.5 * run_length_m));
  w.length_m_ = run_length_m;
  double total = 0.0;
  for (int i = 0; i < kComponents; ++i) {
    const size_t k = static_cast<size_t>(i);
    w.weight_[k] = Uniform(rng, 0.5, 1.0);
    total += w.weight_[k];
    w.wavenumber_rad_per_m_[k] =
        2.0 * M_PI / Uniform(rng, spec.min_wavelength_m, spec.max_wavelength_m);
    w.phase_rad_[k] = Uniform(rng, -M_PI, M_PI);
  }
  for (auto& weight : w.weight_) weight /= total;  // |sum| <= 1
  return w;
}

double LateralWander::Taper(double s, double* derivative) const {
  double d0, d1;
  const double a = SmoothStep(s / taper_m_, &d0);
  const double b = SmoothStep((length_m_ - s) / taper_m_, &d1);
  *derivative = (d0 * b - a * d1) / taper_m_;
  return a * b;
}

double LateralWander::OffsetM(double s) const {
  double dt;
  const double taper = Taper(s, &dt);
  double sum = 0.0;
  for (size_t k = 0; k < static_cast<size_t>(kComponents); ++k) {
    sum += weight_[k] * std::sin(wavenumber_rad_per_m_[k] * s + phase_rad_[k]);
  }
  return amplitude_m_ * taper * sum;
}

double LateralWander::Slope(double s) const {
  double dt;
  const double taper = Taper(s, &dt);
  double sum = 0.0, dsum = 0.0;
  for (size_t k = 0; k < static_cast<size_t>(kComponents); ++k) {
    const double arg = wavenumber_rad_per_m_[k] * s + phase_rad_[k];
    sum += weight_[k] * std::sin(arg);
    dsum += weight_[k] * wavenumber_rad_per_m_[k] * std::cos(arg);
  }
  return amplitude_m_ * (dt * sum + taper * dsum);
}

}  // namespace tagfleet::sim
