#include "services/mapper/trajectory_routes.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "common/identifier.h"
#include "http/server.h"  // After trajectory_routes.h: see live_map_routes.h.

namespace tagfleet::mapper {
namespace {

nlohmann::json LatestJson(const transport::TrajectoryMsg& t) {
  return {{"t", t.latest_stamp_s},
          {"x_m", t.latest_pose.x_m},
          {"y_m", t.latest_pose.y_m},
          {"theta_rad", t.latest_pose.theta_rad}};
}

void ReplyStarting(httplib::Response& res) {
  http::ReplyError(res, 503, "unavailable", "the mapper is starting: no trajectories yet");
}

}  // namespace

void MountTrajectoryRoutes(httplib::Server& server, TrajectorySource source) {
  server.Get(kTrajectoriesPath, [source](const httplib::Request&, httplib::Response& res) {
    const std::optional<std::vector<transport::TrajectoryMsg>> all = source({}, false);
    if (!all) return ReplyStarting(res);
    nlohmann::json robots = nlohmann::json::array();
    for (const transport::TrajectoryMsg& t : *all)
      robots.push_back(
          {{"robot", t.robot}, {"graph_version", t.graph_version}, {"latest", LatestJson(t)}});
    http::ReplyJson(res, 200, {{"robots", std::move(robots)}});
  });
  server.Get(std::string(kTrajectoriesPath) + "/([^/]+)",
             [source](const httplib::Request& req, httplib::Response& res) {
               const std::string robot = req.matches[1];
               if (!IsValidId(robot, IdKind::kRobot))
                 return http::ReplyError(res, 400, "bad_request",
                                         "'" + robot.substr(0, 64) + "' is not a robot id");
               double since_s = -INFINITY;
               if (req.has_param("since_s")) {
                 const std::string text = req.get_param_value("since_s");
                 size_t used = 0;
                 try {
                   since_s = std::stod(text, &used);
                 } catch (...) {
                   used = 0;
                 }
                 if (text.empty() || used != text.size() || !std::isfinite(since_s))
                   return http::ReplyError(res, 400, "bad_request",
                                           "since_s must be a finite number of seconds");
               }
               const std::optional<std::vector<transport::TrajectoryMsg>> found =
                   source(std::span<const std::string>(&robot, 1), true);
               if (!found) return ReplyStarting(res);
               if (found->empty())
                 return http::ReplyError(res, 404, "not_found",
                                         "no trajectory of robot '" + robot + "' in the map frame");
               const transport::TrajectoryMsg& t = found->front();
               nlohmann::json poses = nlohmann::json::array();
               for (size_t i = 0; i < t.nodes.size(); ++i) {
                 if (t.nodes.stamps_s[i] <= since_s) continue;
                 const slam::Pose2& p = t.nodes.poses[i];
                 poses.push_back({t.nodes.stamps_s[i], p.x_m, p.y_m, p.theta_rad});
               }
               http::ReplyJson(res, 200,
                               {{"robot", t.robot},
                                {"graph_version", t.graph_version},
                                {"latest", LatestJson(t)},
                                {"omitted_poses", t.omitted_nodes},
                                {"fields", {"t", "x_m", "y_m", "theta_rad"}},
                                {"poses", std::move(poses)}});
             });
}

}  // namespace tagfleet::mapper
