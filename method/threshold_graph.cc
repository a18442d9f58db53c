#include "method/threshold_graph.h"

#include <cmath>
#include <string>

namespace tagfleet::method {

StatusOr<ThresholdGraph> GraphAtThreshold(const slam::MappingPipeline& pipeline, double theta_s,
                                          double relaxation) {
  if (!(theta_s >= pipeline.options().theta_s) || theta_s > 1.0)
    return InvalidArgumentError("threshold " + std::to_string(theta_s) +
                                " must lie in [the pipeline's threshold " +
                                std::to_string(pipeline.options().theta_s) + ", 1]");
  if (!(relaxation > 0.0) || !std::isfinite(relaxation))
    return InvalidArgumentError("relaxation must be finite and > 0");
  if (pipeline.place_reduction())
    return FailedPreconditionError(
        "graphs at other thresholds are built from the full graph (--graph full)");
  const slam::PoseGraph& source = pipeline.graph();
  const std::vector<slam::LoopClosureRecord>& records = pipeline.loop_closures();
  const double info_scale = pipeline.options().motion.relaxation / relaxation;

  ThresholdGraph out;
  size_t e = 0, loop = 0;
  for (size_t n = 0; n < source.num_nodes(); ++n) {
    const slam::NodeKey key = source.node(n).key;
    const auto& nodes = pipeline.history().nodes(key.robot);
    if (key.index >= nodes.size()) return InternalError("graph node without history node");
    slam::Pose2 initial = nodes[key.index].odom;
    if (key.index > 0) {
      const auto prev = out.graph.FindNode({key.robot, key.index - 1});
      if (!prev) return InternalError("graph nodes are not in the pipeline's order");
      initial = out.graph.node(*prev).estimate * nodes[key.index - 1].odom.Between(initial);
    }
    TAGFLEET_RETURN_IF_ERROR(out.graph.AddNode(key, initial).status());
    // The pipeline adds a node's prior, odometry edge and loop closure right after the node.
    for (; e < source.num_edges() && source.edges()[e].to == n; ++e) {
      const slam::GraphEdge& edge = source.edges()[e];
      const slam::NodeKey from = source.node(edge.from).key;
      switch (edge.kind) {
        case slam::EdgeKind::kOdometry:
          TAGFLEET_RETURN_IF_ERROR(out.graph.AddEdge(edge.kind, from, key, edge.measurement,
                                                     edge.information * info_scale));
          break;
        case slam::EdgeKind::kLoopClosure:
          if (loop >= records.size() || records[loop].query != key || records[loop].match != from)
            return InternalError("loop-closure edges and records disagree");
          if (records[loop].similarity >= theta_s) {
            TAGFLEET_RETURN_IF_ERROR(
                out.graph.AddEdge(edge.kind, from, key, edge.measurement, edge.information));
            out.closures.push_back(loop);
          }
          ++loop;
          break;
        case slam::EdgeKind::kPrior:
          TAGFLEET_RETURN_IF_ERROR(out.graph.AddPrior(key, edge.measurement, edge.information));
          break;
      }
    }
  }
  if (e != source.num_edges() || loop != records.size())
    return InternalError("the pipeline's edges are not in the order it adds them");
  return out;
}

}  // namespace tagfleet::method
