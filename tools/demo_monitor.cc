#include "tools/demo_monitor.h"

#ifdef TAGFLEET_HAVE_AGENT

namespace tagfleet::tools {

StatusOr<std::unique_ptr<StatusMonitor>> StatusMonitor::Create(transport::Domain domain) {
  TAGFLEET_ASSIGN_OR_RETURN(transport::Participant p, transport::Participant::Create(domain));
  TAGFLEET_ASSIGN_OR_RETURN(transport::Subscriber<transport::StatusMsg> s,
                            transport::Subscriber<transport::StatusMsg>::Create(p));
  return std::unique_ptr<StatusMonitor>(new StatusMonitor(std::move(p), std::move(s)));
}

void StatusMonitor::Poll() {
  for (int round = 0; round < 16; ++round) {
    StatusOr<std::vector<transport::StatusMsg>> batch = sub_.Take();
    if (!batch.ok() || batch->empty()) return;
    for (transport::StatusMsg& m : *batch) latest_[m.node] = std::move(m);
  }
}

const transport::StatusMsg* StatusMonitor::Latest(const std::string& node) const {
  const auto it = latest_.find(node);
  return it == latest_.end() ? nullptr : &it->second;
}

uint64_t StatusMonitor::CounterOr0(const transport::StatusMsg* msg,
                                   const transport::CounterSpec& counter) {
  if (msg == nullptr) return 0;
  return transport::CounterValue(*msg, counter).value_or(0);
}

}  // namespace tagfleet::tools

#endif  // TAGFLEET_HAVE_AGENT
