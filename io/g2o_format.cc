#include "io/g2o_format.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <span>
#include <unordered_map>
#include <vector>

#include "io/parse_error.h"
#include "io/text_file.h"
#include "io/value_ranges.h"
#include "slam/graph/edge_error.h"
#include "slam/graph/initialization.h"

namespace tagfleet::io {
namespace {

using slam::EdgeKind;
using slam::NodeKey;
using slam::Pose2;

struct VertexRecord {
  uint32_t id;
  Pose2 pose;
  size_t line;
};

struct EdgeRecord {
  uint32_t from, to;  // to == from for priors.
  bool prior;
  Pose2 measurement;
  Eigen::Matrix3d information;
  size_t line;
};

// The most fields a record has (EDGE_SE2: tag and 11); splitting stops after one more, so that a
// line of millions of fields costs neither memory nor time.
constexpr size_t kMaxRecordFields = 12;

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  size_t i = 0;
  while (i < line.size() && fields.size() <= kMaxRecordFields) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
  return fields;
}

// One record's fields after the tag, with names for error messages.
class FieldReader {
 public:
  FieldReader(std::string_view where, std::string_view tag,
              const std::vector<std::string_view>& fields, std::span<const char* const> names)
      : where_(where), tag_(tag), fields_(fields), names_(names) {}

  std::string_view where() const { return where_; }

  Status CheckCount() const {
    if (fields_.size() > kMaxRecordFields) {
      return InvalidArgumentError(fmt::format("{}: {} needs {} fields after the tag, found more",
                                              where_, tag_, names_.size()));
    }
    if (fields_.size() - 1 != names_.size()) {
      return InvalidArgumentError(fmt::format("{}: {} needs {} fields after the tag, found {}",
                                              where_, tag_, names_.size(), fields_.size() - 1));
    }
    return Status::Ok();
  }

  Status Id(size_t k, uint32_t& out) const {
    const std::string_view f = fields_[k + 1];
    uint64_t v = 0;
    const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
    if (ec != std::errc() || end != f.data() + f.size() ||
        v > std::numeric_limits<uint32_t>::max()) {
      return InvalidArgumentError(fmt::format("{}: field {} ({}) of {}: {} is not a vertex id",
                                              where_, k + 1, names_[k], tag_, QuoteForMessage(f)));
    }
    out = static_cast<uint32_t>(v);
    return Status::Ok();
  }

  // A finite number within the range of `kind` (value_ranges.h).
  Status Number(size_t k, ValueKind kind, double& out) const {
    const std::string_view f = fields_[k + 1];
    const char* first = f.data();
    if (!f.empty() && f.front() == '+') ++first;
    const auto [end, ec] = std::from_chars(first, f.data() + f.size(), out);
    if (ec != std::errc() || end != f.data() + f.size() || !std::isfinite(out)) {
      return InvalidArgumentError(fmt::format("{}: field {} ({}) of {}: {} is not a finite number",
                                              where_, k + 1, names_[k], tag_, QuoteForMessage(f)));
    }
    const std::string range_error = CheckValueRange(out, kind);
    if (!range_error.empty()) {
      return InvalidArgumentError(
          fmt::format("{}: field {} ({}) of {}: {}", where_, k + 1, names_[k], tag_, range_error));
    }
    return Status::Ok();
  }

 private:
  std::string_view where_, tag_;
  const std::vector<std::string_view>& fields_;
  std::span<const char* const> names_;
};

constexpr const char* kVertexFields[] = {"id", "x", "y", "theta"};
constexpr const char* kG2oEdgeFields[] = {"from", "to",  "dx",  "dy",  "dtheta", "I11",
                                          "I12",  "I13", "I22", "I23", "I33"};
constexpr const char* kToroEdgeFields[] = {"from", "to",  "dx",  "dy",  "dtheta", "Ixx",
                                           "Ixy",  "Iyy", "Itt", "Ixt", "Iyt"};
constexpr const char* kPriorFields[] = {"id",  "x",   "y",   "theta", "I11",
                                        "I12", "I13", "I22", "I23",   "I33"};
constexpr const char* kFixFields[] = {"id"};

Status CheckPositiveDefinite(const FieldReader& r, const Eigen::Matrix3d& information) {
  if (!slam::IsSymmetricPositiveDefinite(information)) {
    return InvalidArgumentError(std::string(r.where()) +
                                ": information matrix is not positive definite");
  }
  return Status::Ok();
}

Status ParseVertex(const FieldReader& r, size_t line, VertexRecord& out) {
  TAGFLEET_RETURN_IF_ERROR(r.CheckCount());
  out.line = line;
  TAGFLEET_RETURN_IF_ERROR(r.Id(0, out.id));
  TAGFLEET_RETURN_IF_ERROR(r.Number(1, ValueKind::kCoordinate, out.pose.x_m));
  TAGFLEET_RETURN_IF_ERROR(r.Number(2, ValueKind::kCoordinate, out.pose.y_m));
  return r.Number(3, ValueKind::kAngle, out.pose.theta_rad);
}

// `order` maps file positions of the six information entries to (row, col).
Status ParseInformation(const FieldReader& r, size_t first,
                        const std::array<std::pair<int, int>, 6>& order, Eigen::Matrix3d& out) {
  for (size_t k = 0; k < 6; ++k) {
    double v = 0.0;
    TAGFLEET_RETURN_IF_ERROR(r.Number(first + k, ValueKind::kInformation, v));
    out(order[k].first, order[k].second) = v;
    out(order[k].second, order[k].first) = v;
  }
  return Status::Ok();
}

constexpr std::array<std::pair<int, int>, 6> kG2oOrder = {
    {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}}};
constexpr std::array<std::pair<int, int>, 6> kToroOrder = {
    {{0, 0}, {0, 1}, {1, 1}, {2, 2}, {0, 2}, {1, 2}}};

Status ParseEdge(const FieldReader& r, size_t line, bool toro, EdgeRecord& out) {
  TAGFLEET_RETURN_IF_ERROR(r.CheckCount());
  out.line = line;
  out.prior = false;
  TAGFLEET_RETURN_IF_ERROR(r.Id(0, out.from));
  TAGFLEET_RETURN_IF_ERROR(r.Id(1, out.to));
  TAGFLEET_RETURN_IF_ERROR(r.Number(2, ValueKind::kCoordinate, out.measurement.x_m));
  TAGFLEET_RETURN_IF_ERROR(r.Number(3, ValueKind::kCoordinate, out.measurement.y_m));
  TAGFLEET_RETURN_IF_ERROR(r.Number(4, ValueKind::kAngle, out.measurement.theta_rad));
  TAGFLEET_RETURN_IF_ERROR(ParseInformation(r, 5, toro ? kToroOrder : kG2oOrder, out.information));
  if (out.from == out.to) {
    return InvalidArgumentError(
        fmt::format("{}: edge from vertex {} to itself", r.where(), out.from));
  }
  return CheckPositiveDefinite(r, out.information);
}

Status ParsePrior(const FieldReader& r, size_t line, EdgeRecord& out) {
  TAGFLEET_RETURN_IF_ERROR(r.CheckCount());
  out.line = line;
  out.prior = true;
  TAGFLEET_RETURN_IF_ERROR(r.Id(0, out.from));
  out.to = out.from;
  TAGFLEET_RETURN_IF_ERROR(r.Number(1, ValueKind::kCoordinate, out.measurement.x_m));
  TAGFLEET_RETURN_IF_ERROR(r.Number(2, ValueKind::kCoordinate, out.measurement.y_m));
  TAGFLEET_RETURN_IF_ERROR(r.Number(3, ValueKind::kAngle, out.measurement.theta_rad));
  TAGFLEET_RETURN_IF_ERROR(ParseInformation(r, 4, kG2oOrder, out.information));
  return CheckPositiveDefinite(r, out.information);
}

void AppendInformationG2o(std::string& out, const Eigen::Matrix3d& m) {
  fmt::format_to(std::back_inserter(out), " {} {} {} {} {} {}", m(0, 0), m(0, 1), m(0, 2), m(1, 1),
                 m(1, 2), m(2, 2));
}

}  // namespace

StatusOr<PoseGraphFile> ParsePoseGraph(std::string_view text, std::string_view source_name) {
  std::vector<VertexRecord> vertices;
  std::vector<EdgeRecord> edges;
  std::unordered_map<uint32_t, size_t> vertex_line;
  bool saw_g2o = false, saw_toro = false;
  size_t fix_count = 0;
  uint32_t fix_id = 0;
  size_t fix_line = 0;

  size_t line_no = 0;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) eol = text.size();
    const std::string_view line = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    TAGFLEET_RETURN_IF_ERROR(CheckLineLength(source_name, static_cast<int>(line_no), line));
    const std::vector<std::string_view> fields = SplitFields(line);
    if (fields.empty() || fields[0].front() == '#') continue;
    const std::string where = fmt::format("{}:{}", source_name, line_no);
    const std::string_view tag = fields[0];
    if (tag == "VERTEX_SE2" || tag == "VERTEX2") {
      (tag == "VERTEX2" ? saw_toro : saw_g2o) = true;
      VertexRecord v;
      TAGFLEET_RETURN_IF_ERROR(
          ParseVertex(FieldReader(where, tag, fields, kVertexFields), line_no, v));
      const auto [it, inserted] = vertex_line.emplace(v.id, line_no);
      if (!inserted) {
        return InvalidArgumentError(fmt::format(
            "{}: duplicate vertex {} (first defined on line {})", where, v.id, it->second));
      }
      vertices.push_back(v);
    } else if (tag == "EDGE_SE2" || tag == "EDGE2") {
      const bool toro = tag == "EDGE2";
      (toro ? saw_toro : saw_g2o) = true;
      EdgeRecord e;
      const FieldReader r(where, tag, fields,
                          toro ? std::span(kToroEdgeFields) : std::span(kG2oEdgeFields));
      TAGFLEET_RETURN_IF_ERROR(ParseEdge(r, line_no, toro, e));
      edges.push_back(e);
    } else if (tag == "EDGE_SE2_PRIOR") {
      saw_g2o = true;
      EdgeRecord e;
      TAGFLEET_RETURN_IF_ERROR(
          ParsePrior(FieldReader(where, tag, fields, kPriorFields), line_no, e));
      edges.push_back(e);
    } else if (tag == "FIX") {
      uint32_t id = 0;
      const FieldReader r(where, tag, fields, kFixFields);
      TAGFLEET_RETURN_IF_ERROR(r.CheckCount());
      TAGFLEET_RETURN_IF_ERROR(r.Id(0, id));
      fix_id = id;
      fix_line = line_no;
      if (++fix_count > 1) {
        return InvalidArgumentError(
            where +
            ": FIX of more than one vertex is not supported (the gauge is one anchor per "
            "connected component)");
      }
    } else {
      return InvalidArgumentError(
          fmt::format("{}: unsupported record type {}", where, QuoteForMessage(tag)));
    }
  }
  if (vertices.empty() && edges.empty()) {
    return InvalidArgumentError(std::string(source_name) + ": no vertices or edges");
  }

  PoseGraphFile file;
  file.graph = slam::PoseGraph(slam::PoseGraph::Options{.align_components_on_merge = false});
  file.num_file_vertices = vertices.size();
  file.format = saw_g2o && saw_toro ? "g2o+toro" : (saw_toro ? "toro" : "g2o");
  if (vertices.empty()) {
    std::vector<uint32_t> ids;
    for (const EdgeRecord& e : edges) {
      ids.push_back(e.from);
      ids.push_back(e.to);
    }
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    for (const uint32_t id : ids) vertices.push_back({id, Pose2(), 0});
  }
  for (const VertexRecord& v : vertices) {
    const StatusOr<size_t> added = file.graph.AddNode(NodeKey{0, v.id}, v.pose);
    if (!added.ok()) {
      return added.status().WithContext(fmt::format("{}:{}", source_name, v.line));
    }
  }
  for (const EdgeRecord& e : edges) {
    const std::string where = fmt::format("{}:{}", source_name, e.line);
    for (const uint32_t id : {e.from, e.to}) {
      if (!file.graph.FindNode(NodeKey{0, id})) {
        return InvalidArgumentError(
            fmt::format("{}: edge refers to vertex {}, which the file does not define", where, id));
      }
    }
    const Status status =
        e.prior ? file.graph.AddPrior(NodeKey{0, e.from}, e.measurement, e.information)
                : file.graph.AddEdge(
                      (e.to == e.from + 1 || e.from == e.to + 1) ? EdgeKind::kOdometry
                                                                 : EdgeKind::kLoopClosure,
                      NodeKey{0, e.from}, NodeKey{0, e.to}, e.measurement, e.information);
    if (!status.ok()) return status.WithContext(where);
  }
  if (fix_count > 0 && !file.graph.FindNode(NodeKey{0, fix_id})) {
    return InvalidArgumentError(
        fmt::format("{}:{}: FIX names vertex {}, which the file does not define", source_name,
                    fix_line, fix_id));
  }
  if (file.num_file_vertices == 0) slam::InitializeByOdometry(file.graph);
  return file;
}

StatusOr<PoseGraphFile> ReadPoseGraphFile(const std::filesystem::path& path) {
  TAGFLEET_ASSIGN_OR_RETURN(std::string text, ReadTextFile(path));
  return ParsePoseGraph(text, path.string());
}

std::vector<uint64_t> FileVertexIds(const slam::PoseGraph& graph) {
  const auto& nodes = graph.nodes();
  std::vector<uint64_t> ids(nodes.size());
  const bool single_robot = std::all_of(nodes.begin(), nodes.end(),
                                        [](const slam::GraphNode& n) { return n.key.robot == 0; });
  if (single_robot) {
    for (size_t i = 0; i < nodes.size(); ++i) ids[i] = nodes[i].key.index;
    return ids;
  }
  std::vector<size_t> by_key(nodes.size());
  for (size_t i = 0; i < by_key.size(); ++i) by_key[i] = i;
  std::sort(by_key.begin(), by_key.end(),
            [&](size_t a, size_t b) { return nodes[a].key < nodes[b].key; });
  for (size_t rank = 0; rank < by_key.size(); ++rank) ids[by_key[rank]] = rank;
  return ids;
}

std::string FormatG2o(const slam::PoseGraph& graph) {
  const std::vector<uint64_t> ids = FileVertexIds(graph);
  std::string out;
  for (size_t i = 0; i < graph.num_nodes(); ++i) {
    const Pose2& p = graph.node(i).estimate;
    fmt::format_to(std::back_inserter(out), "VERTEX_SE2 {} {} {} {}\n", ids[i], p.x_m, p.y_m,
                   p.theta_rad);
  }
  for (const slam::GraphEdge& e : graph.edges()) {
    const Pose2& z = e.measurement;
    if (e.kind == EdgeKind::kPrior) {
      fmt::format_to(std::back_inserter(out), "EDGE_SE2_PRIOR {} {} {} {}", ids[e.from], z.x_m,
                     z.y_m, z.theta_rad);
    } else {
      fmt::format_to(std::back_inserter(out), "EDGE_SE2 {} {} {} {} {}", ids[e.from], ids[e.to],
                     z.x_m, z.y_m, z.theta_rad);
    }
    AppendInformationG2o(out, e.information);
    out += '\n';
  }
  return out;
}

StatusOr<std::string> FormatToro(const slam::PoseGraph& graph) {
  if (graph.NumEdgesOfKind(EdgeKind::kPrior) > 0) {
    return InvalidArgumentError("TORO files cannot hold priors");
  }
  const std::vector<uint64_t> ids = FileVertexIds(graph);
  std::string out;
  for (size_t i = 0; i < graph.num_nodes(); ++i) {
    const Pose2& p = graph.node(i).estimate;
    fmt::format_to(std::back_inserter(out), "VERTEX2 {} {} {} {}\n", ids[i], p.x_m, p.y_m,
                   p.theta_rad);
  }
  for (const slam::GraphEdge& e : graph.edges()) {
    const Pose2& z = e.measurement;
    const Eigen::Matrix3d& m = e.information;
    fmt::format_to(std::back_inserter(out), "EDGE2 {} {} {} {} {} {} {} {} {} {} {}\n", ids[e.from],
                   ids[e.to], z.x_m, z.y_m, z.theta_rad, m(0, 0), m(0, 1), m(1, 1), m(2, 2),
                   m(0, 2), m(1, 2));
  }
  return out;
}

Status WriteG2o(const slam::PoseGraph& graph, const std::filesystem::path& path) {
  return WriteTextFileAtomically(path, FormatG2o(graph));
}

}  // namespace tagfleet::io
