#ifndef TAGFLEET_IO_VALUE_RANGES_H_
#define TAGFLEET_IO_VALUE_RANGES_H_

#include <cstddef>
#include <string>

namespace tagfleet::io {

// The ranges every file format accepts (docs/dataset-format.md, docs/pose-graph.md). Within them
// every sum, difference and square the method forms stays finite: a coordinate of 1e308 passes
// as a number but turns an error statistic into inf, and sin(1e300) is noise.
inline constexpr double kMaxAbsCoordinateM = 1e6;  // Positions and displacements, m.
inline constexpr double kMaxAbsAngleRad = 1e6;     // Headings; unwrapped angles are allowed.
inline constexpr double kMaxAbsStampS = 1e12;      // Time stamps, s (Unix seconds fit).
// g2o/TORO information entries: 1e12 is a standard deviation of 1 um (public benchmarks reach
// 4e8).
inline constexpr double kMaxAbsInformation = 1e12;

// Line-oriented readers refuse a longer line before splitting or parsing it, so that one huge
// line costs neither time nor memory. An rfid.jsonl inquiry of 10 000 reads is about 300 KiB.
inline constexpr size_t kMaxLineBytes = size_t{1} << 20;
// rfid.jsonl needs a depth of 3 (inquiry, reads, antenna); deeper nesting is refused while
// parsing, before it is built.
inline constexpr int kMaxJsonDepth = 8;

// What a number stands for, for range checks and their messages.
enum class ValueKind { kCoordinate, kAngle, kStamp, kInformation };

// Empty if `value` (finite) lies in the range of `kind`, otherwise the reason, e.g.
// "1e+308 is outside [-1e6, 1e6] m".
std::string CheckValueRange(double value, ValueKind kind);

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_VALUE_RANGES_H_
