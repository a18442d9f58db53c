#ifndef TAGFLEET_SLAM_SIMILARITY_COMBINED_FINGERPRINT_H_
#define TAGFLEET_SLAM_SIMILARITY_COMBINED_FINGERPRINT_H_

#include <cstdint>
#include <span>
#include <vector>

#include "slam/core/fingerprint.h"

namespace tagfleet::slam {

// One antenna of a combined fingerprint: the detection sums over the window and the scalars the
// measures need, so that a stored combined fingerprint can be scored without its raw inquiries
// (except by S_term, which needs the candidate's inquiries; see term_similarity.h).
struct CombinedAntenna {
  // d_{t,a}^{(k)} of eq. 7: Σ_{i=0}^{n_t-1} f_{t-i,a}^{(k)}, canonical. The mean of eq. 5 is
  // sums / n; it is never stored because the cosine of eq. 6 is scale-invariant. A sum that would
  // exceed 2^32 - 1 is clamped to it (it would take more than 4·10^9 detections of one tag).
  SparseCounts sums;
  // Σ_k d_{t,a}^{(k)}: the denominator of eq. 8.
  uint64_t total = 0;
  // Σ_k (d_{t,a}^{(k)})²: the norm of eq. 6 (squared).
  double squared_norm = 0.0;

  bool operator==(const CombinedAntenna&) const = default;
};

// A combined fingerprint (Sect. IV-C.2) of one robot at inquiry t: the n_t most recent moving
// inquiries t, t-1, ..., whose odometry positions lie within ϑ_D of x_t. The window's members are
// the robot's moving inquiries with seq in [oldest_seq, newest_seq] (see
// CombinedFingerprintBuilder::Step::moving); there are exactly n of them.
struct CombinedFingerprint {
  uint64_t oldest_seq = 0;  // Robot-local seq of inquiry t - n_t + 1.
  uint64_t newest_seq = 0;  // Robot-local seq of inquiry t.
  uint32_t n = 0;           // n_t.
  // Odometry path travelled from the oldest to the newest inquiry of the window.
  double path_length_m = 0.0;
  std::vector<CombinedAntenna> antennas;
  // s̄_t of eq. 11: the window's inquiries scored with the window's own weights (eqs. 8–10). This
  // is the query side of S_term under either reading of eq. 9 (docs/method.md).
  double term_self_score = 0.0;

  size_t num_antennas() const { return antennas.size(); }
  bool operator==(const CombinedFingerprint&) const = default;
};

// Builds the combined fingerprint of `window`, the window's inquiries oldest first (that order is
// what makes S_term(F, F) exactly 1; the sums do not depend on it). All inquiries must have the
// same number of antennas as window.front() and canonical counts. path_length_m is left 0; the
// builder sets it. An empty window gives n = 0 and no antennas, which every measure scores 0.
CombinedFingerprint CombineWindow(std::span<const Fingerprint* const> window, uint64_t oldest_seq,
                                  uint64_t newest_seq);

// Recomputes `total` and `squared_norm` from `sums`, e.g. after loading only the sums.
void UpdateSumScalars(CombinedAntenna& antenna);

// Pointers to `inquiries` in order, the form the window functions take.
std::vector<const Fingerprint*> WindowOf(const std::vector<Fingerprint>& inquiries);

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_SIMILARITY_COMBINED_FINGERPRINT_H_
