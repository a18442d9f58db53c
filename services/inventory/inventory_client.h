#ifndef TAGFLEET_SERVICES_INVENTORY_INVENTORY_CLIENT_H_
#define TAGFLEET_SERVICES_INVENTORY_INVENTORY_CLIENT_H_

#include <chrono>
#include <cstdint>
#include <string>

#include "common/status.h"
#include "transport/messages.h"
#include "transport/participant.h"
#include "transport/publisher.h"
#include "transport/subscriber.h"

namespace tagfleet::inventory {

struct InventoryClientOptions {
  // Empty: MakeClientId(). Must be unique among the clients of a deployment, because replies
  // are matched by (client id, request id).
  std::string client_id;
  // The query partition of the services to ask (InventoryServiceOptions::query_partition).
  std::string partition;
  // A request without a reply after this long is sent again under the same request id (a
  // service may not have discovered this client's reply reader when the request arrived).
  std::chrono::milliseconds resend_interval{1000};
  // A kUnavailable reply (busy, or no tag map yet) is retried under a new request id after
  // this pause, until the query's timeout; false returns it at once.
  bool retry_unavailable = true;
  std::chrono::milliseconds retry_pause{100};
};

// "<host>-<pid>-<8 hex digits>", reduced to the id alphabet and 64 characters.
std::string MakeClientId();

// Sends inventory requests and waits for their replies. Several services may answer one
// request (replicas sharing a query partition); the first reply counts, the rest are skipped by
// request id. Not thread-safe: one request at a time.
class InventoryClient {
 public:
  [[nodiscard]] static StatusOr<InventoryClient> Create(const transport::Participant& participant,
                                                        InventoryClientOptions options = {});

  // Sends `request` (client id and a new request id filled in) and returns the reply, waiting
  // at most `timeout` in all, including for a service to be discovered. Results that do not
  // pass request.state_mask are dropped (an older service does not know the filter).
  //   reply with any status   a service answered (kUnavailable only once the retries for it
  //                           ran out of time)
  //   kUnavailable            no service found, or none answered within the timeout
  //   kInvalidArgument        the request does not fit the wire (validate it first)
  [[nodiscard]] StatusOr<transport::InventoryReplyMsg> Query(transport::InventoryRequestMsg request,
                                                             std::chrono::milliseconds timeout);

  const std::string& client_id() const { return options_.client_id; }
  uint64_t last_request_id() const { return next_request_id_ - 1; }

 private:
  InventoryClient(InventoryClientOptions options,
                  transport::Publisher<transport::InventoryRequestMsg> requests,
                  transport::Subscriber<transport::InventoryReplyMsg> replies)
      : options_(std::move(options)),
        requests_(std::move(requests)),
        replies_(std::move(replies)) {}

  InventoryClientOptions options_;
  transport::Publisher<transport::InventoryRequestMsg> requests_;
  transport::Subscriber<transport::InventoryReplyMsg> replies_;
  uint64_t next_request_id_ = 1;
};

}  // namespace tagfleet::inventory

#endif  // TAGFLEET_SERVICES_INVENTORY_INVENTORY_CLIENT_H_
