#ifndef TAGFLEET_SLAM_SIMILARITY_SPARSE_DOT_H_
#define TAGFLEET_SLAM_SIMILARITY_SPARSE_DOT_H_

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "slam/core/fingerprint.h"

namespace tagfleet::slam {

// Merge-join primitives over canonical SparseCounts (sorted by tag, no duplicates, no zeros).
// Sums are accumulated in double: a product of two uint32 counts cannot overflow there, and sums of
// integer-valued products stay exact below 2^53, far beyond what a reader reports, so the result
// does not depend on the order in which terms are added.

// Σ_k a^{(k)} b^{(k)}: the numerator of eq. 3.
double Dot(const SparseCounts& a, const SparseCounts& b);

// Σ_k (a^{(k)})².
double SquaredNorm(const SparseCounts& a);

// Σ_k a^{(k)}, in 64 bits.
uint64_t Total(const SparseCounts& a);

// Eq. 3 from its parts. Cosine of a zero vector is undefined; it is 0 here, because an antenna that
// detected nothing gives no evidence that two places are the same (docs/method.md). Taking the
// square root of the product rather than the product of square roots makes cos(f, f) exactly 1.
// The clamp removes rounding above 1; the value cannot be negative since counts are.
inline double CosineFromParts(double dot, double squared_norm_a, double squared_norm_b) {
  if (squared_norm_a <= 0.0 || squared_norm_b <= 0.0) return 0.0;
  return std::min(1.0, dot / std::sqrt(squared_norm_a * squared_norm_b));
}

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_SIMILARITY_SPARSE_DOT_H_
