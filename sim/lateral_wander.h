#ifndef TAGFLEET_SIM_LATERAL_WANDER_H_
#define TAGFLEET_SIM_LATERAL_WANDER_H_

#include <array>

#include "sim/random_streams.h"

namespace tagfleet::sim {

struct LateralWanderSpec {
  // Largest sideways offset from the aisle centre line. A path follower or a human driver does
  // not hold the centre line exactly.
  double amplitude_m = 0.15;
  double min_wavelength_m = 4.0;
  double max_wavelength_m = 15.0;
  // The offset fades in and out over this distance at the ends of a run, so that turning on the
  // spot happens on the centre line.
  double taper_m = 1.5;
};

// A smooth random sideways offset along a run: a few sinusoids in arc length, bounded by the
// amplitude, faded to zero (with zero slope) at both ends.
class LateralWander {
 public:
  static constexpr int kComponents = 3;

  LateralWander() = default;
  static LateralWander Random(const LateralWanderSpec& spec, double run_length_m, Rng& rng);

  double OffsetM(double s_m) const;
  // d offset / d s.
  double Slope(double s_m) const;

 private:
  double Taper(double s_m, double* derivative) const;

  std::array<double, kComponents> weight_{};
  std::array<double, kComponents> wavenumber_rad_per_m_{};
  std::array<double, kComponents> phase_rad_{};
  double amplitude_m_ = 0.0;
  double taper_m_ = 1.0;
  double length_m_ = 0.0;
};

}  // namespace tagfleet::sim

#endif  // TAGFLEET_SIM_LATERAL_WANDER_H_
