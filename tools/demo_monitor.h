#ifndef TAGFLEET_TOOLS_DEMO_MONITOR_H_
#define TAGFLEET_TOOLS_DEMO_MONITOR_H_

#ifdef TAGFLEET_HAVE_AGENT

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "common/status.h"
#include "transport/participant.h"
#include "transport/status_counters.h"
#include "transport/subscriber.h"

namespace tagfleet::tools {

// Follows the fleet's heartbeats (tagfleet/status): the latest one of every node. The demo's
// window onto its children, which it otherwise only knows by pid and log file.
class StatusMonitor {
 public:
  [[nodiscard]] static StatusOr<std::unique_ptr<StatusMonitor>> Create(transport::Domain domain);

  // Takes whatever arrived; does not block.
  void Poll();
  const transport::StatusMsg* Latest(const std::string& node) const;

  // Counter or 0, for display.
  static uint64_t CounterOr0(const transport::StatusMsg* msg,
                             const transport::CounterSpec& counter);

 private:
  StatusMonitor(transport::Participant p, transport::Subscriber<transport::StatusMsg> s)
      : participant_(std::move(p)), sub_(std::move(s)) {}
  transport::Participant participant_;
  transport::Subscriber<transport::StatusMsg> sub_;
  std::map<std::string, transport::StatusMsg> latest_;
};

}  // namespace tagfleet::tools

#endif  // TAGFLEET_HAVE_AGENT
#endif  // TAGFLEET_TOOLS_DEMO_MONITOR_H_
