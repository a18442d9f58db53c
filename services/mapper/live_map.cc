#include "services/mapper/live_map.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <random>
#include <unordered_map>

namespace tagfleet::mapper {
namespace {

// chi-square quantile of 0.95 with two degrees of freedom: -2 ln(0.05).
constexpr double kChi2_2Dof95 = 5.991464547107979;

std::string NewEpoch() {
  std::random_device rd;
  return fmt::format("{:08x}{:08x}", rd(), rd());
}

// Rounded to the millimetre (and covariances to 1e-6 m2, a millimetre's standard deviation): the
// page cannot show more, and 10 000 tags are a quarter shorter.
double Mm(double v) { return std::round(v * 1e3) / 1e3; }
double Um2(double v) { return std::round(v * 1e6) / 1e6; }

std::string TagJson(const transport::TagMapEntryMsg& e) {
  const Ellipse95 el = Ellipse95Of(e.cov_xx_m2, e.cov_xy_m2, e.cov_yy_m2);
  const nlohmann::json j = {
      {"epc", e.epc.ToString()},
      {"x_m", Mm(e.x_m)},
      {"y_m", Mm(e.y_m)},
      {"cov_xx_m2", Um2(e.cov_xx_m2)},
      {"cov_xy_m2", Um2(e.cov_xy_m2)},
      {"cov_yy_m2", Um2(e.cov_yy_m2)},
      {"ellipse95",
       {{"major_m", Mm(el.major_m)},
        {"minor_m", Mm(el.minor_m)},
        {"angle_rad", std::round(el.angle_rad * 1e4) / 1e4}}},
      {"precision", TagStateOf(el)},
      {"state", slam::TagStateName(e.state)},
      {"n_reads", e.n_reads},
      {"last_seen_s", Mm(e.last_seen_s)},
      {"last_robot", e.last_robot},
      {"map_version", e.map_version},
  };
  return j.dump();
}

nlohmann::json StateClassesJson() {
  nlohmann::json classes = nlohmann::json::array();
  for (const TagStateClass& c : kTagStateClasses) {
    nlohmann::json j = {{"name", c.name}};
    if (&c != &kTagStateClasses.back()) j["max_major_m"] = c.max_semi_axis_m;
    classes.push_back(std::move(j));
  }
  return classes;
}

}  // namespace

Ellipse95 Ellipse95Of(double cov_xx_m2, double cov_xy_m2, double cov_yy_m2) {
  // Eigenvalues of the symmetric 2x2 matrix in closed form.
  const double mean = 0.5 * (cov_xx_m2 + cov_yy_m2);
  const double half_diff = 0.5 * (cov_xx_m2 - cov_yy_m2);
  const double r = std::hypot(half_diff, cov_xy_m2);
  const double l1 = std::max(mean + r, 0.0), l2 = std::max(mean - r, 0.0);
  Ellipse95 e;
  e.major_m = std::sqrt(kChi2_2Dof95 * l1);
  e.minor_m = std::sqrt(kChi2_2Dof95 * l2);
  e.angle_rad = 0.5 * std::atan2(2.0 * cov_xy_m2, cov_xx_m2 - cov_yy_m2);
  if (!std::isfinite(e.major_m) || !std::isfinite(e.minor_m) || !std::isfinite(e.angle_rad))
    return Ellipse95{1e9, 1e9, 0.0};
  return e;
}

std::string_view TagStateOf(const Ellipse95& ellipse) {
  for (const TagStateClass& c : kTagStateClasses)
    if (ellipse.major_m <= c.max_semi_axis_m) return c.name;
  return kTagStateClasses.back().name;
}

std::vector<LiveLoopClosure> LoopClosureSegments(
    std::span<const slam::LoopClosureRecord> records, std::span<const std::string> robots,
    std::span<const transport::TrajectoryMsg> trajectories, size_t max) {
  std::unordered_map<std::string_view, const slam::Trajectory*> by_robot;
  for (const transport::TrajectoryMsg& t : trajectories)
    if (!t.nodes.empty()) by_robot[t.robot] = &t.nodes;
  auto trajectory_of = [&](uint32_t id) -> const slam::Trajectory* {
    if (id >= robots.size()) return nullptr;
    const auto it = by_robot.find(robots[id]);
    return it == by_robot.end() ? nullptr : it->second;
  };
  std::vector<LiveLoopClosure> out;
  // Newest first, then back to detection order.
  for (auto it = records.rbegin(); it != records.rend() && out.size() < max; ++it) {
    const slam::Trajectory* q = trajectory_of(it->query.robot);
    const slam::Trajectory* m = trajectory_of(it->match.robot);
    if (q == nullptr || m == nullptr) continue;
    const slam::Pose2 a = q->At(it->query_stamp_s), b = m->At(it->match_stamp_s);
    out.push_back({robots[it->query.robot], robots[it->match.robot], a.x_m, a.y_m, b.x_m, b.y_m});
  }
  std::reverse(out.begin(), out.end());
  return out;
}

LiveMap::LiveMap(LiveMapOptions options)
    : options_(options),
      epoch_(NewEpoch()),
      layout_(std::make_shared<const std::vector<io::LayoutRect>>()),
      closures_(std::make_shared<const std::vector<LiveLoopClosure>>()) {}

void LiveMap::SetLayout(std::vector<io::LayoutRect> layout) {
  auto shared = std::make_shared<const std::vector<io::LayoutRect>>(std::move(layout));
  std::lock_guard<std::mutex> lock(mu_);
  layout_ = std::move(shared);
  layout_json_.reset();
}

void LiveMap::UpdateRobots(std::span<const transport::TrajectoryMsg> trajectories) {
  // Paths are built before the lock is taken.
  std::vector<std::shared_ptr<const std::vector<double>>> paths(trajectories.size());
  for (size_t i = 0; i < trajectories.size(); ++i) {
    const slam::Trajectory& nodes = trajectories[i].nodes;
    if (nodes.empty()) continue;
    const size_t first =
        nodes.size() > options_.max_path_points ? nodes.size() - options_.max_path_points : 0;
    auto path = std::make_shared<std::vector<double>>();
    path->reserve(2 * (nodes.size() - first));
    for (size_t k = first; k < nodes.size(); ++k) {
      path->push_back(Mm(nodes.poses[k].x_m));
      path->push_back(Mm(nodes.poses[k].y_m));
    }
    paths[i] = std::move(path);
  }
  std::lock_guard<std::mutex> lock(mu_);
  for (size_t i = 0; i < trajectories.size(); ++i) {
    const transport::TrajectoryMsg& t = trajectories[i];
    Robot& r = robots_[t.robot];
    r.stamp_s = t.latest_stamp_s;
    r.pose = t.latest_pose;
    if (paths[i]) r.path_xy_m = std::move(paths[i]);
    graph_version_ = std::max(graph_version_, t.graph_version);
  }
  if (!trajectories.empty()) ++state_version_;
}

void LiveMap::SetGraphVersion(uint64_t version) {
  std::lock_guard<std::mutex> lock(mu_);
  if (version == graph_version_) return;
  graph_version_ = version;
  ++state_version_;
}

void LiveMap::SetLoopClosures(std::vector<LiveLoopClosure> closures, size_t total) {
  auto shared = std::make_shared<const std::vector<LiveLoopClosure>>(std::move(closures));
  std::lock_guard<std::mutex> lock(mu_);
  closures_ = std::move(shared);
  closures_total_ = total;
  ++state_version_;
}

void LiveMap::UpdateTags(std::span<const transport::TagMapEntryMsg> changed) {
  if (changed.empty()) return;
  std::lock_guard<std::mutex> lock(mu_);
  ++tags_version_;
  for (const transport::TagMapEntryMsg& e : changed) {
    Tag& t = tags_[e.epc.ToString()];
    t.entry = e;
    t.version = tags_version_;
    map_version_ = std::max(map_version_, e.map_version);
  }
}

uint64_t LiveMap::tags_version() const {
  std::lock_guard<std::mutex> lock(mu_);
  return tags_version_;
}

size_t LiveMap::num_tags() const {
  std::lock_guard<std::mutex> lock(mu_);
  return tags_.size();
}

std::shared_ptr<const std::string> LiveMap::StateJson() const {
  uint64_t version = 0, graph_version = 0;
  size_t closures_total = 0;
  std::map<std::string, Robot> robots;
  std::shared_ptr<const std::vector<LiveLoopClosure>> closures;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (state_json_ && state_json_version_ == state_version_) return state_json_;
    version = state_version_;
    graph_version = graph_version_;
    robots = robots_;  // Small: the paths are shared.
    closures = closures_;
    closures_total = closures_total_;
  }
  nlohmann::json j;
  j["epoch"] = epoch_;
  j["state_version"] = version;
  j["graph_version"] = graph_version;
  j["max_path_points"] = options_.max_path_points;
  nlohmann::json& rs = j["robots"] = nlohmann::json::array();
  for (const auto& [name, r] : robots) {
    rs.push_back({{"robot", name},
                  {"stamp_s", r.stamp_s},
                  {"x_m", Mm(r.pose.x_m)},
                  {"y_m", Mm(r.pose.y_m)},
                  {"theta_rad", std::round(slam::WrapAngle(r.pose.theta_rad) * 1e4) / 1e4},
                  {"path_xy_m", r.path_xy_m ? *r.path_xy_m : std::vector<double>{}}});
  }
  nlohmann::json& cs = j["loop_closures"] = nlohmann::json::array();
  for (const LiveLoopClosure& c : *closures) {
    cs.push_back({{"robots", {c.query_robot, c.match_robot}},
                  {"xy_m", {Mm(c.x0_m), Mm(c.y0_m), Mm(c.x1_m), Mm(c.y1_m)}},
                  {"cross_robot", c.cross_robot()}});
  }
  j["loop_closures_total"] = closures_total;
  j["max_loop_closures"] = options_.max_loop_closures;
  auto body = std::make_shared<const std::string>(j.dump());
  std::lock_guard<std::mutex> lock(mu_);
  // A newer version may have been cached meanwhile; keep the newest.
  if (state_json_version_ == UINT64_MAX || state_json_version_ < version) {
    state_json_ = body;
    state_json_version_ = version;
  }
  return body;
}

LiveTagsReply LiveMap::Tags(std::optional<uint64_t> since_version, std::string_view epoch,
                            std::string_view if_none_match) const {
  LiveTagsReply reply;
  std::vector<transport::TagMapEntryMsg> entries;
  uint64_t version = 0, map_version = 0;
  size_t count = 0;
  const bool delta = since_version.has_value() && epoch == epoch_;
  {
    std::lock_guard<std::mutex> lock(mu_);
    version = tags_version_;
    reply.etag = fmt::format("\"{}-{}\"", epoch_, version);
    if (if_none_match == reply.etag || (delta && *since_version == version)) {
      reply.unchanged = true;
      return reply;
    }
    if (!delta && tags_json_ && tags_json_version_ == version) {
      reply.body = tags_json_;
      return reply;
    }
    map_version = map_version_;
    count = tags_.size();
    const bool full = !delta || *since_version > version;
    entries.reserve(full ? tags_.size() : 64);
    for (const auto& [epc, t] : tags_)
      if (full || t.version > *since_version) entries.push_back(t.entry);
  }
  const bool full = !delta || *since_version > version;
  std::string body = fmt::format(
      R"({{"epoch":"{}","version":{},"map_version":{},"count":{},"full":{},"precisions":{},"tags":[)",
      epoch_, version, map_version, count, full ? "true" : "false", StateClassesJson().dump());
  body.reserve(body.size() + entries.size() * 260);
  for (size_t i = 0; i < entries.size(); ++i) {
    if (i > 0) body += ',';
    body += TagJson(entries[i]);
  }
  body += "]}";
  reply.body = std::make_shared<const std::string>(std::move(body));
  if (full) {
    std::lock_guard<std::mutex> lock(mu_);
    if (tags_json_version_ == UINT64_MAX || tags_json_version_ < version) {
      tags_json_ = reply.body;
      tags_json_version_ = version;
    }
  }
  return reply;
}

std::shared_ptr<const std::string> LiveMap::LayoutJson() const {
  std::shared_ptr<const std::vector<io::LayoutRect>> layout;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (layout_json_) return layout_json_;
    layout = layout_;
  }
  nlohmann::json rects = nlohmann::json::array();
  for (const io::LayoutRect& r : *layout) {
    rects.push_back({{"kind", r.kind},
                     {"x0_m", std::min(r.x0_m, r.x1_m)},
                     {"y0_m", std::min(r.y0_m, r.y1_m)},
                     {"x1_m", std::max(r.x0_m, r.x1_m)},
                     {"y1_m", std::max(r.y0_m, r.y1_m)}});
  }
  auto body = std::make_shared<const std::string>(
      nlohmann::json{{"epoch", epoch_}, {"rects", std::move(rects)}}.dump());
  std::lock_guard<std::mutex> lock(mu_);
  if (layout_ == layout) layout_json_ = body;
  return body;
}

}  // namespace tagfleet::mapper
