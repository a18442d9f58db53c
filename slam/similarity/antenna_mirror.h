#ifndef TAGFLEET_SLAM_SIMILARITY_ANTENNA_MIRROR_H_
#define TAGFLEET_SLAM_SIMILARITY_ANTENNA_MIRROR_H_

#include <cstdint>
#include <string>
#include <vector>

#include "common/status.h"
#include "slam/core/fingerprint.h"
#include "slam/similarity/combined_fingerprint.h"

namespace tagfleet::slam {

// Which antenna sees, on a pass in the opposite direction, what antenna a saw: the reader's
// left-right symmetry (left <-> right for the two-pair reader; an antenna on the axis mirrors
// itself). partner[a] is a's mirror; the map is an involution over all antennas.
class AntennaMirror {
 public:
  AntennaMirror() = default;  // No mirror: opposite-direction passes are not matched.
  // Fails unless `partner` has one entry per antenna, each in range, and partner[partner[a]] == a.
  static StatusOr<AntennaMirror> Create(std::vector<uint32_t> partner);
  // The identity map cannot tell the two directions apart and is refused as well.
  [[nodiscard]] static Status Validate(const std::vector<uint32_t>& partner);

  bool empty() const { return partner_.empty(); }
  size_t size() const { return partner_.size(); }
  const std::vector<uint32_t>& partner() const { return partner_; }

  // The fingerprint as the mirrored reader would have recorded it: antenna a gets the counts of
  // partner[a]. Sizes must match.
  Fingerprint Apply(const Fingerprint& f) const;
  CombinedFingerprint Apply(const CombinedFingerprint& f) const;
  std::vector<double> Apply(const std::vector<double>& per_antenna) const;

 private:
  explicit AntennaMirror(std::vector<uint32_t> partner) : partner_(std::move(partner)) {}
  std::vector<uint32_t> partner_;
};

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_SIMILARITY_ANTENNA_MIRROR_H_
