#include "slam/similarity/single_similarity.h"

#include "slam/similarity/sparse_dot.h"

namespace tagfleet::slam {

double Cosine(const SparseCounts& a, const SparseCounts& b) {
  if (a.empty() || b.empty()) return 0.0;
  // One merge pass collects the dot product and both squared norms.
  double ab = 0.0, aa = 0.0, bb = 0.0;
  auto i = a.begin();
  auto j = b.begin();
  while (i != a.end() && j != b.end()) {
    const double x = static_cast<double>(i->count);
    const double y = static_cast<double>(j->count);
    if (i->tag < j->tag) {
      aa += x * x;
      ++i;
    } else if (j->tag < i->tag) {
      bb += y * y;
      ++j;
    } else {
      ab += x * y;
      aa += x * x;
      bb += y * y;
      ++i;
      ++j;
    }
  }
  for (; i != a.end(); ++i) aa += static_cast<double>(i->count) * static_cast<double>(i->count);
  for (; j != b.end(); ++j) bb += static_cast<double>(j->count) * static_cast<double>(j->count);
  return CosineFromParts(ab, aa, bb);
}

std::vector<double> AntennaSquaredNorms(const Fingerprint& f) {
  std::vector<double> norms;
  norms.reserve(f.num_antennas());
  for (const SparseCounts& counts : f.antennas) norms.push_back(SquaredNorm(counts));
  return norms;
}

double SingleSimilarity(const Fingerprint& a, std::span<const double> a_norms, const Fingerprint& b,
                        std::span<const double> b_norms) {
  const size_t num_antennas = a.num_antennas();
  if (num_antennas == 0 || num_antennas != b.num_antennas()) return 0.0;
  double product = 1.0;
  for (size_t k = 0; k < num_antennas; ++k) {
    if (a_norms[k] <= 0.0 || b_norms[k] <= 0.0) return 0.0;
    product *= CosineFromParts(Dot(a.antennas[k], b.antennas[k]), a_norms[k], b_norms[k]);
    if (product == 0.0) return 0.0;
  }
  return product;
}

double SingleSimilarity(const Fingerprint& a, const Fingerprint& b) {
  const size_t num_antennas = a.num_antennas();
  if (num_antennas == 0 || num_antennas != b.num_antennas()) return 0.0;
  double product = 1.0;
  for (size_t k = 0; k < num_antennas; ++k) {
    product *= Cosine(a.antennas[k], b.antennas[k]);
    if (product == 0.0) return 0.0;
  }
  return product;
}

}  // namespace tagfleet::slam
