#ifndef TAGFLEET_SIM_INVENTORY_TIMELINE_H_
#define TAGFLEET_SIM_INVENTORY_TIMELINE_H_

#include <cstdint>
#include <limits>
#include <vector>

#include "io/dataset.h"
#include "sim/inventory_change_options.h"
#include "sim/layout.h"
#include "sim/random_streams.h"
#include "sim/tag_placement.h"
#include "slam/core/tag_dictionary.h"

namespace tagfleet::sim {

// A tag where it is during [from_s, until_s): a tag that moves has one version per place.
struct TagVersion {
  SimTag tag;
  slam::TagIndex index = 0;  // the tag's index in the dataset's dictionary
  double from_s = -std::numeric_limits<double>::infinity();
  double until_s = std::numeric_limits<double>::infinity();
  bool ValidAt(double t_s) const { return t_s >= from_s && t_s < until_s; }
};

// Every version of every tag and the changes between them.
struct InventoryTimeline {
  // Version i of the first initial.size() is initial tag i (index i, valid from the start); the
  // versions of moved and added tags follow in the order of their changes. Added tags get the
  // indices initial.size(), initial.size() + 1, ... in the order they appear.
  std::vector<TagVersion> versions;
  std::vector<io::TagChangeTruth> changes;  // in time order
  size_t moves = 0;
  size_t removals = 0;
  size_t additions = 0;
};

// Builds the changes of `options` over `initial` (placed by PlaceTags with `spec`), drawing from
// `rng` only. In each hour k < horizon_h, round(rate x n) changes of each kind (n: tags present
// at the start of the hour, or the initial count for additions; the fraction rounded up with
// its probability) at times uniform in the hour, applied in time order to tags drawn uniformly
// from those present then. A moved tag goes to a free place (PlaceTagOnFace, at least
// kMinTagSpacingM from every tag present) on a face of another obstacle and keeps its product
// loss; an added tag gets MakeEpc(epc_code, serial) with the serials after the initial tags'.
InventoryTimeline BuildInventoryTimeline(const Layout& layout, const TagPlacementSpec& spec,
                                         uint8_t epc_code, const std::vector<SimTag>& initial,
                                         const InventoryChangeOptions& options, Rng& rng);

// A new place closer than this to a present tag is redrawn (a few times; then it is kept).
inline constexpr double kMinTagSpacingM = 0.05;

}  // namespace tagfleet::sim

#endif  // TAGFLEET_SIM_INVENTORY_TIMELINE_H_
