#ifndef TAGFLEET_IO_AXIS_TICKS_H_
#define TAGFLEET_IO_AXIS_TICKS_H_

#include <string>
#include <vector>

namespace tagfleet::io {

// A "nice" step, 1, 2 or 5 times a power of ten, that cuts `span` into about
// `target_intervals` intervals (at most 2.5 times as many, at least 0.4 times). span > 0.
double NiceStep(double span, int target_intervals);

// The multiples of NiceStep(hi - lo, target_intervals) within [lo, hi] (lo < hi).
std::vector<double> NiceTicks(double lo, double hi, int target_intervals);

// A tick label with just enough decimals for `step` ("0.25", "10", "-1.5"); never "-0".
std::string FormatTick(double value, double step);

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_AXIS_TICKS_H_
