#ifndef TAGFLEET_AGENTS_ROBOT_EVENT_SOURCE_H_
#define TAGFLEET_AGENTS_ROBOT_EVENT_SOURCE_H_

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "agents/robot/agent_event.h"
#include "slam/core/tag_dictionary.h"
#include "transport/messages.h"

namespace tagfleet::agent {

// A time-ordered stream of one robot's odometry and inquiries, in the order the robot publishes
// them (release time, odometry before the inquiries it covers). Peek/Pop rather than a single
// Next, so the agent can look at the next event's release time before it takes it (pacing) and
// leave it in place while its outbox is full (backpressure).
class EventSource {
 public:
  virtual ~EventSource() = default;

  // The next event, or nullptr if none is there now (see ended()).
  virtual const AgentEvent* Peek() const = 0;
  // Drops the event Peek returned; requires one.
  virtual void Pop() = 0;

  // A live source reads what has arrived (never blocking); true if it took any input. Replays
  // hold their whole stream already.
  virtual bool Poll() { return false; }
  // No event will ever come again. A replay has ended when Peek is nullptr; a live socket
  // never ends, stdin at its end of file.
  virtual bool ended() const { return Peek() == nullptr; }
  // Live sources publish as the robot reports (no pacing) and are read before the mapper is
  // there (the spool keeps what they produce).
  virtual bool live() const { return false; }
  // An earlier run of this agent spooled the stream up to these stamps: a live source takes
  // only what comes after them (a client that resends from further back is not duplicated).
  virtual void ResumeAfter(std::optional<double> odometry_s, std::optional<double> inquiry_s) {
    (void)odometry_s;
    (void)inquiry_s;
  }
  // The source's own heartbeat counters (transport/status_counters.h).
  virtual void AddCounters(transport::StatusMsg& msg) const { (void)msg; }

  // Antenna names of the fingerprints' count lists, and the dictionary their tag indices refer
  // to. Both stay valid for the life of the source; a live source's dictionary grows as new
  // EPCs arrive (indices already handed out keep their meaning).
  virtual const std::vector<std::string>& antenna_names() const = 0;
  virtual const slam::TagDictionary& dictionary() const = 0;

  // Sizes of a finite stream (for progress and the final check), counted at the start; a live
  // source counts what it has produced so far.
  virtual size_t total_odometry() const = 0;
  virtual size_t total_inquiries() const = 0;
  // "replay:out/ds (robot r2)", for logs.
  virtual std::string description() const = 0;
};

}  // namespace tagfleet::agent

#endif  // TAGFLEET_AGENTS_ROBOT_EVENT_SOURCE_H_
