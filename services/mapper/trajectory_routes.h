#ifndef TAGFLEET_SERVICES_MAPPER_TRAJECTORY_ROUTES_H_
#define TAGFLEET_SERVICES_MAPPER_TRAJECTORY_ROUTES_H_

#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "transport/messages.h"

// Not included here: see live_map_routes.h.
namespace httplib {
class Server;
}  // namespace httplib

namespace tagfleet::mapper {

// The whole trajectories, on request (docs/mapper.md, "Trajectories over HTTP"): the topic only
// carries the newest --trajectory-nodes poses of each robot.
inline constexpr char kTrajectoriesPath[] = "/v1/trajectories";

// The robots' trajectories in the map frame (`only`: these robots, all if empty; `with_poses`:
// every pose, otherwise the latest only), or nullopt while the mapper is still starting.
using TrajectorySource = std::function<std::optional<std::vector<transport::TrajectoryMsg>>(
    std::span<const std::string> only, bool with_poses)>;

// GET /v1/trajectories: every robot's latest pose and pose count; GET /v1/trajectories/{robot}
// [?since_s=T]: that robot's poses (those after T). `source` must outlive the server.
void MountTrajectoryRoutes(httplib::Server& server, TrajectorySource source);

}  // namespace tagfleet::mapper

#endif  // TAGFLEET_SERVICES_MAPPER_TRAJECTORY_ROUTES_H_
