#include "slam/pipeline/tag_mapping_pass.h"

namespace tagfleet::slam {

std::vector<TagIndex> UpdateTagMap(const MappingPipeline& pipeline, TagMap& map) {
  const FingerprintHistory& history = pipeline.history();
  for (uint32_t r = 0; r < history.robots().size(); ++r) {
    const auto estimates = pipeline.Estimates(history.robots()[r]);
    const auto& nodes = history.nodes(r);
    for (uint32_t i = 0; i < nodes.size() && i < estimates.size(); ++i)
      map.AddInquiry(NodeKey{r, i}, nodes[i].stamp_s, nodes[i].fingerprint, estimates[i].pose);
  }
  return map.Recompute();
}

}  // namespace tagfleet::slam
