#include "io/value_ranges.h"

#include <cmath>

#include "io/number_format.h"

namespace tagfleet::io {
namespace {

struct Range {
  double max_abs;
  const char* bound_text;
  const char* unit;
};

Range RangeOf(ValueKind kind) {
  switch (kind) {
    case ValueKind::kCoordinate:
      return {kMaxAbsCoordinateM, "1e6", " m"};
    case ValueKind::kAngle:
      return {kMaxAbsAngleRad, "1e6", " rad"};
    case ValueKind::kStamp:
      return {kMaxAbsStampS, "1e12", " s"};
    case ValueKind::kInformation:
      return {kMaxAbsInformation, "1e12", ""};
  }
  return {0.0, "0", ""};
}

}  // namespace

std::string CheckValueRange(double value, ValueKind kind) {
  const Range range = RangeOf(kind);
  if (!std::isfinite(value)) return FormatDouble(value) + " is not finite";
  if (std::abs(value) <= range.max_abs) return {};
  return FormatDouble(value) + " is outside [-" + range.bound_text + ", " + range.bound_text + "]" +
         range.unit;
}

}  // namespace tagfleet::io
