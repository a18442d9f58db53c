#ifndef TAGFLEET_SLAM_SIMILARITY_TERM_SIMILARITY_H_
#define TAGFLEET_SLAM_SIMILARITY_TERM_SIMILARITY_H_

#include <cstdint>
#include <span>
#include <vector>

#include "slam/core/fingerprint.h"
#include "slam/similarity/combined_fingerprint.h"

namespace tagfleet::slam {

// The term-frequency weights w_{t,a}^{(k)} = d_{t,a}^{(k)} / Σ_j d_{t,a}^{(j)} of eq. 8 for one
// query window t, prepared once and then used to score any number of candidate windows (eqs. 9–11).
//
// Per antenna the query's sums sit in a small open-addressing table, so a candidate inquiry is
// scored in O(its detections) whatever the range of tag indices. Scoring does not allocate.
// Reset() reuses the storage, so one object can serve query after query.
class TermWeights {
 public:
  TermWeights() = default;
  explicit TermWeights(const CombinedFingerprint& query) { Reset(query); }

  void Reset(const CombinedFingerprint& query);

  size_t num_antennas() const { return antennas_.size(); }
  // s̄_t of the query window itself (CombinedFingerprint::term_self_score).
  double self_score() const { return self_score_; }

  // w_{t,a}^{(k)} of eq. 8; 0 for a tag the query did not see on that antenna, and for every tag
  // if the query saw nothing there (0/0).
  double Weight(size_t antenna, TagIndex tag) const;

  // s_{t'-i,a} of eq. 9 for one inquiry's counts on `antenna`: Σ_k f^{(k)} w_{t,a}^{(k)}, computed
  // as (Σ_k f^{(k)} d_{t,a}^{(k)}) / Σ_j d_{t,a}^{(j)} so that the sum is exact.
  double AntennaScore(size_t antenna, const SparseCounts& counts) const;

  // s̄ of eq. 11 for `window` (inquiries oldest first) under these weights:
  // (1/n) Σ_{i=0}^{n-1} Π_a s_{i,a}, the product over antennas (eq. 10) taken per inquiry before
  // averaging. 0 for an empty window, a query without antennas, or if any inquiry has a different
  // number of antennas than the query.
  double MeanScore(std::span<const Fingerprint* const> window) const;

 private:
  struct Slot {
    TagIndex tag = 0;
    bool used = false;
    double sum = 0.0;  // d_{t,a}^{(tag)}
  };
  struct AntennaTable {
    size_t offset = 0;   // First slot of this antenna in slots_.
    size_t mask = 0;     // Capacity - 1; capacity is a power of two.
    int shift = 63;      // 64 - log2(capacity), for Fibonacci hashing.
    double total = 0.0;  // Σ_j d_{t,a}^{(j)}
  };

  double Sum(const AntennaTable& table, TagIndex tag) const;

  std::vector<Slot> slots_;
  std::vector<AntennaTable> antennas_;
  double self_score_ = 0.0;
};

// S_term of eq. 12 = min(s̄_t, s̄_t') / max(s̄_t, s̄_t'), where both windows are scored with the
// query's weights w_t ("these weights are also used for the measurement sequence to be compared
// with", Sect. IV-C.3; docs/method.md argues this reading). s̄_t is query.self_score();
// s̄_t' is query.MeanScore(candidate_window), the candidate's raw inquiries oldest first.
// In [0, 1]; 0 if both scores are 0. Not symmetric. Does not allocate.
double TermSimilarity(const TermWeights& query,
                      std::span<const Fingerprint* const> candidate_window);

// The same, preparing the query's weights on the spot (allocates; for tests and one-off use).
double TermSimilarity(const CombinedFingerprint& query,
                      std::span<const Fingerprint* const> candidate_window);

// The alternative reading, each window scored with its own weights: the ratio of the two stored
// self scores. Symmetric and cheap, but it does not look at which tags either window saw.
double TermSimilarityOwnWeights(const CombinedFingerprint& a, const CombinedFingerprint& b);

// Eq. 12 for two nonnegative scores, with 0/0 defined as 0.
double ScoreRatio(double score_a, double score_b);

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_SIMILARITY_TERM_SIMILARITY_H_
