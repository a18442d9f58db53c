#include "slam/similarity/combined_fingerprint.h"

#include <algorithm>
#include <limits>

#include "slam/similarity/sparse_dot.h"
#include "slam/similarity/term_similarity.h"

namespace tagfleet::slam {
namespace {

// Eq. 7 for one antenna: concatenates the window's counts, sorts by tag and adds equal tags in
// 64 bits before clamping to the stored width.
SparseCounts SumAntenna(std::span<const Fingerprint* const> window, size_t antenna,
                        std::vector<TagCount>& scratch) {
  scratch.clear();
  for (const Fingerprint* f : window) {
    if (antenna < f->antennas.size()) {
      const SparseCounts& counts = f->antennas[antenna];
      scratch.insert(scratch.end(), counts.begin(), counts.end());
    }
  }
  std::sort(scratch.begin(), scratch.end(),
            [](const TagCount& a, const TagCount& b) { return a.tag < b.tag; });
  SparseCounts sums;
  constexpr uint64_t kMax = std::numeric_limits<uint32_t>::max();
  for (size_t i = 0; i < scratch.size();) {
    const TagIndex tag = scratch[i].tag;
    uint64_t sum = 0;
    for (; i < scratch.size() && scratch[i].tag == tag; ++i) sum += scratch[i].count;
    if (sum > 0) sums.push_back({tag, static_cast<uint32_t>(std::min(sum, kMax))});
  }
  return sums;
}

}  // namespace

void UpdateSumScalars(CombinedAntenna& antenna) {
  antenna.total = Total(antenna.sums);
  antenna.squared_norm = SquaredNorm(antenna.sums);
}

CombinedFingerprint CombineWindow(std::span<const Fingerprint* const> window, uint64_t oldest_seq,
                                  uint64_t newest_seq) {
  CombinedFingerprint combined;
  combined.oldest_seq = oldest_seq;
  combined.newest_seq = newest_seq;
  combined.n = static_cast<uint32_t>(window.size());
  if (window.empty()) return combined;
  const size_t num_antennas = window.front()->num_antennas();
  combined.antennas.resize(num_antennas);
  std::vector<TagCount> scratch;
  for (size_t a = 0; a < num_antennas; ++a) {
    CombinedAntenna& antenna = combined.antennas[a];
    antenna.sums = SumAntenna(window, a, scratch);
    UpdateSumScalars(antenna);
  }
  // The query side of S_term is computed by the same code that scores candidates, so that
  // S_term(F, F) is 1 to the last bit.
  combined.term_self_score = TermWeights(combined).MeanScore(window);
  return combined;
}

std::vector<const Fingerprint*> WindowOf(const std::vector<Fingerprint>& inquiries) {
  std::vector<const Fingerprint*> window;
  window.reserve(inquiries.size());
  for (const Fingerprint& f : inquiries) window.push_back(&f);
  return window;
}

}  // namespace tagfleet::slam
