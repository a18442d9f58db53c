#ifndef TAGFLEET_SERVICES_MAPPER_TRAJECTORY_WINDOW_H_
#define TAGFLEET_SERVICES_MAPPER_TRAJECTORY_WINDOW_H_

#include <cstddef>

#include "transport/messages.h"

namespace tagfleet::mapper {

// Drops all but the newest `max_nodes` poses of `msg`, counting the dropped ones in
// `omitted_nodes` (the published window of docs/wire-protocol.md, "Trajectory").
void KeepNewestNodes(transport::TrajectoryMsg& msg, size_t max_nodes);

}  // namespace tagfleet::mapper

#endif  // TAGFLEET_SERVICES_MAPPER_TRAJECTORY_WINDOW_H_
