#include "slam/similarity/seq_similarity.h"

#include "slam/similarity/sparse_dot.h"

namespace tagfleet::slam {

double SeqSimilarity(const CombinedFingerprint& a, const CombinedFingerprint& b) {
  const size_t num_antennas = a.num_antennas();
  if (num_antennas == 0 || num_antennas != b.num_antennas()) return 0.0;
  double product = 1.0;
  for (size_t k = 0; k < num_antennas; ++k) {
    const CombinedAntenna& x = a.antennas[k];
    const CombinedAntenna& y = b.antennas[k];
    if (x.squared_norm <= 0.0 || y.squared_norm <= 0.0) return 0.0;
    product *= CosineFromParts(Dot(x.sums, y.sums), x.squared_norm, y.squared_norm);
    if (product == 0.0) return 0.0;
  }
  return product;
}

}  // namespace tagfleet::slam
