#ifndef TAGFLEET_SLAM_SIMILARITY_SEQ_SIMILARITY_H_
#define TAGFLEET_SLAM_SIMILARITY_SEQ_SIMILARITY_H_

#include "slam/similarity/combined_fingerprint.h"

namespace tagfleet::slam {

// S_seq of eq. 6: Π_a cos(f̄_{t,a}, f̄_{t',a}) over the mean detection rates of eq. 5. The mean is
// d_{t,a} / n_t and the cosine is invariant to positive scaling, so the sums d (eq. 7) are used
// directly with their stored squared norms. In [0, 1], symmetric; 0 for differing or zero antenna
// counts and whenever one antenna on either side has no detections. Does not allocate.
double SeqSimilarity(const CombinedFingerprint& a, const CombinedFingerprint& b);

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_SIMILARITY_SEQ_SIMILARITY_H_
