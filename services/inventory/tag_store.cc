#include "services/inventory/tag_store.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace tagfleet::inventory {

Status TagStore::Upsert(const transport::TagMapEntryMsg& entry) {
  const std::string epc = entry.epc.ToString();
  if (!std::isfinite(entry.x_m) || !std::isfinite(entry.y_m) ||
      std::abs(entry.x_m) > kMaxAbsCoordinateM || std::abs(entry.y_m) > kMaxAbsCoordinateM) {
    return InvalidArgumentError(
        fmt::format("tag {}: position ({}, {}) is not a finite point within ±{} m", epc, entry.x_m,
                    entry.y_m, kMaxAbsCoordinateM));
  }
  if (!std::isfinite(entry.cov_xx_m2) || !std::isfinite(entry.cov_xy_m2) ||
      !std::isfinite(entry.cov_yy_m2) || entry.cov_xx_m2 < 0.0 || entry.cov_yy_m2 < 0.0) {
    return InvalidArgumentError(
        fmt::format("tag {}: covariance is not finite and non-negative", epc));
  }
  const auto [it, inserted] = slots_.try_emplace(entry.epc, static_cast<uint32_t>(entries_.size()));
  const uint32_t slot = it->second;
  if (inserted) {
    entries_.push_back(entry);
  } else if (entries_[slot] == entry) {
    return Status::Ok();
  } else {
    entries_[slot] = entry;
  }
  index_.Upsert(slot, entry.x_m, entry.y_m);
  map_version_ = entry.map_version;
  ++updates_;
  return Status::Ok();
}

const transport::TagMapEntryMsg* TagStore::Find(const slam::Epc& epc) const {
  const auto it = slots_.find(epc);
  return it == slots_.end() ? nullptr : &entries_[it->second];
}

}  // namespace tagfleet::inventory
