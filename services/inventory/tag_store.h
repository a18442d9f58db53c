#ifndef TAGFLEET_SERVICES_INVENTORY_TAG_STORE_H_
#define TAGFLEET_SERVICES_INVENTORY_TAG_STORE_H_

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "common/status.h"
#include "services/inventory/spatial_index.h"
#include "slam/core/epc.h"
#include "transport/messages.h"

namespace tagfleet::inventory {

// The inventory's copy of the tag map: the latest entry per EPC, indexed by position.
//
// Entries are never removed. A tag map entry goes not-alive on DDS when its writer (the mapper)
// goes away, but the tag is still where it was last estimated; a restarted mapper republishes
// its map and the entries are replaced. Not thread-safe.
class TagStore {
 public:
  // Anything farther from the map origin is refused (the transport's bound on coordinates).
  static constexpr double kMaxAbsCoordinateM = 1.0e6;

  explicit TagStore(double cell_size_m = 2.0) : index_(cell_size_m) {}

  // Inserts or replaces the entry of entry.epc; the latest entry received wins, whatever its
  // map_version, because a restarted mapper may count versions from the start again.
  //   kInvalidArgument  non-finite or out-of-range position or covariance; the store is unchanged
  [[nodiscard]] Status Upsert(const transport::TagMapEntryMsg& entry);

  // nullptr if the tag was never seen. Valid until the next Upsert.
  const transport::TagMapEntryMsg* Find(const slam::Epc& epc) const;

  // f(const TagMapEntryMsg&) for every entry in the closed box / disc, in no particular order.
  template <typename F>
  void ForEachInBox(double x0_m, double y0_m, double x1_m, double y1_m, F&& f) const {
    index_.ForEachInBox(x0_m, y0_m, x1_m, y1_m,
                        [&](uint32_t id, double, double) { f(entries_[id]); });
  }
  template <typename F>
  void ForEachInDisc(double cx_m, double cy_m, double radius_m, F&& f) const {
    index_.ForEachInDisc(cx_m, cy_m, radius_m,
                         [&](uint32_t id, double, double) { f(entries_[id]); });
  }

  size_t size() const { return entries_.size(); }
  bool empty() const { return entries_.empty(); }
  // The map_version of the latest entry that changed the store: the mapper's current graph
  // version, also after a restarted mapper began counting again.
  uint64_t map_version() const { return map_version_; }
  // Upserts that changed something (new tag or a different entry).
  uint64_t updates() const { return updates_; }

 private:
  std::vector<transport::TagMapEntryMsg> entries_;  // By slot; the index holds slot numbers.
  std::unordered_map<slam::Epc, uint32_t, slam::EpcHash> slots_;
  SpatialIndex index_;
  uint64_t map_version_ = 0;
  uint64_t updates_ = 0;
};

}  // namespace tagfleet::inventory

#endif  // TAGFLEET_SERVICES_INVENTORY_TAG_STORE_H_
