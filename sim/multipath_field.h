#ifndef TAGFLEET_SIM_MULTIPATH_FIELD_H_
#define TAGFLEET_SIM_MULTIPATH_FIELD_H_

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "sim/random_streams.h"

namespace tagfleet::sim {

// Parameters of the static multipath fading seen by one tag.
struct MultipathSpec {
  // Standard deviation of the fading in dB. Indoor UHF links with a dominant direct path are
  // Rician; a few dB of log-normal spread is the usual engineering value.
  double stddev_db = 4.0;
  // Spatial periods of the interference pattern: lambda/2 for waves from opposite directions up
  // to metres for reflectors near the direct path.
  double min_period_m = 0.35;
  double max_period_m = 3.0;
};

// Interference of the direct wave with reflections, as a function of where the reader antenna
// is: a sum of random plane waves (a Gaussian random field in dB). Static in time, so a robot that
// returns to a place sees the same fading, which is what makes RFID fingerprints location-specific.
class MultipathField {
 public:
  static constexpr int kWaves = 6;

  // No fading (Eigen leaves a default-constructed vector uninitialised, so zero it explicitly).
  MultipathField() { wave_vectors_rad_per_m_.fill(Eigen::Vector3d::Zero()); }
  static MultipathField Random(const MultipathSpec& spec, Rng& rng);

  // Fading gain in dB at antenna position p (map frame, metres); zero-mean, stddev_db.
  double GainDb(const Eigen::Vector3d& p) const;
  double stddev_db() const { return amplitude_db_ * std::sqrt(0.5 * kWaves); }

 private:
  std::array<Eigen::Vector3d, kWaves> wave_vectors_rad_per_m_{};
  std::array<double, kWaves> phases_rad_{};
  double amplitude_db_ = 0.0;
};

}  // namespace tagfleet::sim

#endif  // TAGFLEET_SIM_MULTIPATH_FIELD_H_
