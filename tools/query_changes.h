#ifndef TAGFLEET_TOOLS_QUERY_CHANGES_H_
#define TAGFLEET_TOOLS_QUERY_CHANGES_H_

#include <cstdint>
#include <functional>
#include <string>

#include "transport/messages.h"

// `tagfleet query changes`: its text output and --follow (tools/query_command.cc runs the
// query itself, as for the other kinds).
namespace tagfleet::tools {

struct FollowOptions {
  std::string partition;  // The mapper's partition: tagfleet/tag_change's.
  int domain = -1;
  double for_s = 0.0;  // 0: until SIGINT or SIGTERM.
  bool json = false;   // One ChangeJson document per line.
};

// The reply's header line and one line per change.
void PrintChanges(const transport::InventoryReplyMsg& reply,
                  const transport::InventoryRequestMsg& request);

// Subscribes to tagfleet/tag_change before `query` runs and, once it has (status 0), prints each
// change that arrives with seq beyond the last one `query` printed and passing request's since
// and kind filter, until the time is up or a signal. `query` returns an exit status and the seq
// of the last change it printed. Returns the exit status.
int FollowChanges(const FollowOptions& options, const transport::InventoryRequestMsg& request,
                  const std::function<int(uint64_t* last_seq)>& query);

}  // namespace tagfleet::tools

#endif  // TAGFLEET_TOOLS_QUERY_CHANGES_H_
