#ifndef TAGFLEET_METHOD_THRESHOLD_GRAPH_H_
#define TAGFLEET_METHOD_THRESHOLD_GRAPH_H_

#include <vector>

#include "common/status.h"
#include "slam/graph/pose_graph.h"
#include "slam/pipeline/mapping_pipeline.h"

namespace tagfleet::method {

struct ThresholdGraph {
  slam::PoseGraph graph;
  // Indices into pipeline.loop_closures() of the closures the graph keeps, in order.
  std::vector<size_t> closures;
};

// The pose graph `pipeline` would have built had it run with loop-closure threshold `theta_s` and
// motion relaxation `relaxation`, from a run with a threshold ≤ theta_s (the sweep runs detection
// once at a low threshold and derives every higher one from it).
//
// Exact, because detection never reads the graph: the best match of every query, and so every
// LoopClosureRecord, is the same under any threshold; a higher threshold only drops the records
// below it. The relaxation multiplies every odometry covariance (MotionNoiseModel), so the
// information is rescaled by old / new. Nodes and edges are replayed in the pipeline's order with
// its initial estimates (each node continues from its predecessor's estimate by the odometry
// increment; components move rigidly when an edge joins them), so the result equals the
// pipeline's graph edge for edge and estimate for estimate.
[[nodiscard]] StatusOr<ThresholdGraph> GraphAtThreshold(const slam::MappingPipeline& pipeline,
                                                        double theta_s, double relaxation);

}  // namespace tagfleet::method

#endif  // TAGFLEET_METHOD_THRESHOLD_GRAPH_H_
