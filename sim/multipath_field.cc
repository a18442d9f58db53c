#include "sim/multipath_field.h"

#include <cmath>

namespace tagfleet::sim {

MultipathField MultipathField::Random(const MultipathSpec& spec, Rng& rng) {
  MultipathField f;
  // sum of K cosines with random phase has variance K/2 per unit amplitude.
  f.amplitude_db_ = spec.stddev_db * std::sqrt(2.0 / kWaves);
  const double log_min = std::log(spec.min_period_m), log_max = std::log(spec.max_period_m);
  for (int i = 0; i < kWaves; ++i) {
    const double period = std::exp(Uniform(rng, log_min, log_max));
    const double azimuth = Uniform(rng, -M_PI, M_PI);
    // Mostly horizontal propagation: reflectors are shelves and walls, not floor and ceiling.
    const double elevation = Uniform(rng, -0.5, 0.5);
    const double k = 2.0 * M_PI / period;
    f.wave_vectors_rad_per_m_[static_cast<size_t>(i)] =
        k * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                            std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
    f.phases_rad_[static_cast<size_t>(i)] = Uniform(rng, -M_PI, M_PI);
  }
  return f;
}

double MultipathField::GainDb(const Eigen::Vector3d& p) const {
  double sum = 0.0;
  for (int i = 0; i < kWaves; ++i) {
    sum += std::cos(wave_vectors_rad_per_m_[static_cast<size_t>(i)].dot(p) +
                    phases_rad_[static_cast<size_t>(i)]);
  }
  return amplitude_db_ * sum;
}

}  // namespace tagfleet::sim
