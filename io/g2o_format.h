#ifndef TAGFLEET_IO_G2O_FORMAT_H_
#define TAGFLEET_IO_G2O_FORMAT_H_

#include <filesystem>
#include <string>
#include <string_view>

#include "common/status.h"
#include "slam/graph/pose_graph.h"

namespace tagfleet::io {

// 2-D pose-graph files of g2o and TORO. Records, one per line (blank lines and lines starting
// with '#' are skipped):
//   VERTEX_SE2 id x y theta           VERTEX2 id x y theta
//   EDGE_SE2 i j dx dy dtheta I11 I12 I13 I22 I23 I33   (information upper triangle, row by row)
//   EDGE2 i j dx dy dtheta Ixx Ixy Iyy Itt Ixt Iyt      (TORO's order)
//   EDGE_SE2_PRIOR i x y theta I11 I12 I13 I22 I23 I33
//   FIX id                            (at most one; the gauge is fixed per component anyway)
// The measurement of an edge i j is pose j in the frame of pose i. Vertex id v becomes node
// (robot 0, index v); edges between consecutive ids are odometry, all others loop closures.
struct PoseGraphFile {
  slam::PoseGraph graph;
  // Vertices the file defined. 0 means an edges-only file, whose nodes were created at the ids
  // the edges name and initialised by composing the odometry chain.
  size_t num_file_vertices = 0;
  std::string format;  // "g2o", "toro" or "g2o+toro", from the record types seen.
};

// Errors read "SOURCE:LINE: what" for malformed lines, unknown records, duplicate vertices,
// edges to vertices the file does not define, and information matrices that are not positive
// definite.
[[nodiscard]] StatusOr<PoseGraphFile> ParsePoseGraph(std::string_view text,
                                                     std::string_view source_name);
[[nodiscard]] StatusOr<PoseGraphFile> ReadPoseGraphFile(const std::filesystem::path& path);

// Vertex ids written for a graph: the node index when every node belongs to robot 0, otherwise
// the node's rank in key order (g2o has no notion of robots).
std::vector<uint64_t> FileVertexIds(const slam::PoseGraph& graph);

std::string FormatG2o(const slam::PoseGraph& graph);
// TORO has no prior record: fails if the graph has priors.
[[nodiscard]] StatusOr<std::string> FormatToro(const slam::PoseGraph& graph);
[[nodiscard]] Status WriteG2o(const slam::PoseGraph& graph, const std::filesystem::path& path);

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_G2O_FORMAT_H_
