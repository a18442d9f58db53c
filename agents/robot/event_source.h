#ifndef TAGFLEET_AGENTS_ROBOT_EVENT_SOURCE_H_
#define TAGFLEET_AGENTS_ROBOT_EVENT_SOURCE_H_

#include <cstddef>
#include <string>
#include <vector>

#include "agents/robot/agent_event.h"
#include "slam/core/tag_dictionary.h"

namespace tagfleet::agent {

// A time-ordered stream of one robot's odometry and inquiries, in the order the robot publishes
// them (release time, odometry before the inquiries it covers). Peek/Pop rather than a single
// Next, so the agent can look at the next event's release time before it takes it (pacing) and
// leave it in place while its outbox is full (backpressure).
class EventSource {
 public:
  virtual ~EventSource() = default;

  // The next event, or nullptr once the stream has ended.
  virtual const AgentEvent* Peek() const = 0;
  // Drops the event Peek returned; requires one.
  virtual void Pop() = 0;

  // Antenna names of the fingerprints' count lists, and the dictionary their tag indices refer
  // to. Both stay valid and unchanged for the life of the source.
  virtual const std::vector<std::string>& antenna_names() const = 0;
  virtual const slam::TagDictionary& dictionary() const = 0;

  // Sizes of a finite stream (for progress and the final check), counted at the start.
  virtual size_t total_odometry() const = 0;
  virtual size_t total_inquiries() const = 0;
  // "replay:out/ds (robot r2)", for logs.
  virtual std::string description() const = 0;
};

}  // namespace tagfleet::agent

#endif  // TAGFLEET_AGENTS_ROBOT_EVENT_SOURCE_H_
