#include "slam/similarity/antenna_mirror.h"

#include <cassert>

namespace tagfleet::slam {

Status AntennaMirror::Validate(const std::vector<uint32_t>& partner) {
  const size_t n = partner.size();
  if (n == 0) return InvalidArgumentError("an antenna mirror needs at least one antenna");
  bool identity = true;
  for (size_t a = 0; a < n; ++a) {
    if (partner[a] >= n)
      return InvalidArgumentError("antenna " + std::to_string(a) + " mirrors antenna " +
                                  std::to_string(partner[a]) + " of only " + std::to_string(n));
    if (partner[partner[a]] != a)
      return InvalidArgumentError("antenna " + std::to_string(a) + " mirrors antenna " +
                                  std::to_string(partner[a]) + ", which mirrors antenna " +
                                  std::to_string(partner[partner[a]]) +
                                  ": mirroring must be mutual");
    if (partner[a] != a) identity = false;
  }
  if (identity)
    return InvalidArgumentError(
        "every antenna mirrors itself: the reader cannot tell the two directions apart");
  return Status::Ok();
}

StatusOr<AntennaMirror> AntennaMirror::Create(std::vector<uint32_t> partner) {
  TAGFLEET_RETURN_IF_ERROR(Validate(partner));
  return AntennaMirror(std::move(partner));
}

Fingerprint AntennaMirror::Apply(const Fingerprint& f) const {
  assert(f.antennas.size() == partner_.size());
  Fingerprint out;
  out.antennas.resize(partner_.size());
  for (size_t a = 0; a < partner_.size(); ++a) out.antennas[a] = f.antennas[partner_[a]];
  return out;
}

CombinedFingerprint AntennaMirror::Apply(const CombinedFingerprint& f) const {
  assert(f.antennas.size() == partner_.size());
  CombinedFingerprint out = f;
  for (size_t a = 0; a < partner_.size(); ++a) out.antennas[a] = f.antennas[partner_[a]];
  // term_self_score is a product over antennas of the window's own scores: a common permutation
  // of weights and inquiries leaves it unchanged.
  return out;
}

std::vector<double> AntennaMirror::Apply(const std::vector<double>& per_antenna) const {
  assert(per_antenna.size() == partner_.size());
  std::vector<double> out(partner_.size());
  for (size_t a = 0; a < partner_.size(); ++a) out[a] = per_antenna[partner_[a]];
  return out;
}

}  // namespace tagfleet::slam
