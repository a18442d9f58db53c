#include "io/axis_ticks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace tagfleet::io {

double NiceStep(double span, int target_intervals) {
  const double raw = span / std::max(target_intervals, 1);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double fraction = raw / magnitude;
  double nice = 10.0;
  if (fraction < 1.5) {
    nice = 1.0;
  } else if (fraction < 3.5) {
    nice = 2.0;
  } else if (fraction < 7.5) {
    nice = 5.0;
  }
  return nice * magnitude;
}

std::vector<double> NiceTicks(double lo, double hi, int target_intervals) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  const double step = NiceStep(hi - lo, target_intervals);
  // Ticks as integer multiples of step, so rounding does not accumulate.
  const double first = std::ceil(lo / step - 1e-9);
  const double last = std::floor(hi / step + 1e-9);
  for (double k = first; k <= last && ticks.size() < 1000; k += 1.0) {
    const double v = k * step;
    ticks.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  }
  return ticks;
}

std::string FormatTick(double value, double step) {
  int decimals = 0;
  if (step > 0.0 && step < 1.0) {
    decimals = static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
    // A step of 0.25 or 0.05 after rounding needs one more digit than its magnitude.
    const double scaled = step * std::pow(10.0, decimals);
    if (std::abs(scaled - std::round(scaled)) > 1e-6) ++decimals;
  }
  decimals = std::min(decimals, 12);
  if (std::abs(value) < step * 1e-9) value = 0.0;
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  std::string text = buffer;
  if (text.front() == '-' && text.find_first_not_of("-0.") == std::string::npos) text.erase(0, 1);
  return text;
}

}  // namespace tagfleet::io
