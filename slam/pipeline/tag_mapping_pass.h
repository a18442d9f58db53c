#ifndef TAGFLEET_SLAM_PIPELINE_TAG_MAPPING_PASS_H_
#define TAGFLEET_SLAM_PIPELINE_TAG_MAPPING_PASS_H_

#include <vector>

#include "slam/core/tag_dictionary.h"
#include "slam/pipeline/mapping_pipeline.h"
#include "slam/tagmap/tag_map.h"

namespace tagfleet::slam {

// Brings a tag map up to date with the pipeline: new inquiries are added at their current
// estimates, known ones get their (possibly re-optimised) estimates, and stale tags are
// recomputed. Returns the tags recomputed. Used by the offline commands after the final solve and
// by the mapper after each optimisation round.
std::vector<TagIndex> UpdateTagMap(const MappingPipeline& pipeline, TagMap& map);

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_PIPELINE_TAG_MAPPING_PASS_H_
