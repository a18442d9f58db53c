#include "services/inventory/inventory_client.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <optional>
#include <random>
#include <vector>

#include "common/identifier.h"
#include "services/inventory/query_engine.h"

namespace tagfleet::inventory {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
using transport::InventoryReplyMsg;
using transport::InventoryRequestMsg;
using transport::ReplyStatus;

milliseconds Remaining(Clock::time_point deadline) {
  return std::max(milliseconds(0),
                  std::chrono::duration_cast<milliseconds>(deadline - Clock::now()));
}

std::string Seconds(milliseconds ms) { return fmt::format("{:g} s", ms.count() / 1000.0); }

}  // namespace

std::string MakeClientId() {
  char host[256] = {};
  if (gethostname(host, sizeof(host) - 1) != 0) host[0] = '\0';
  std::string name;
  for (const char* c = host; *c != '\0' && name.size() < 40; ++c) {
    const unsigned char u = static_cast<unsigned char>(*c);
    name += std::isalnum(u) || u == '_' || u == '.' || u == '-' ? *c : '_';
  }
  if (name.empty()) name = "host";
  std::random_device random;
  return fmt::format("{}-{}-{:08x}", name, static_cast<long>(getpid()),
                     static_cast<uint32_t>(random()));
}

StatusOr<InventoryClient> InventoryClient::Create(const transport::Participant& participant,
                                                  InventoryClientOptions options) {
  if (options.client_id.empty()) options.client_id = MakeClientId();
  if (!IsValidId(options.client_id, IdKind::kClient)) {
    return InvalidArgumentError(
        fmt::format("client id '{}' must be 1-64 of A-Z a-z 0-9 _ . -", options.client_id));
  }
  transport::PublisherOptions pub;
  pub.partition = options.partition;
  auto requests = transport::Publisher<InventoryRequestMsg>::Create(participant, pub);
  if (!requests.ok()) return requests.status().WithContext("request publisher");
  transport::SubscriberOptions sub;
  sub.partition = options.partition;
  sub.only_client_id = options.client_id;
  auto replies = transport::Subscriber<InventoryReplyMsg>::Create(participant, sub);
  if (!replies.ok()) return replies.status().WithContext("reply subscriber");
  return InventoryClient(std::move(options), std::move(*requests), std::move(*replies));
}

StatusOr<InventoryReplyMsg> InventoryClient::Query(InventoryRequestMsg request,
                                                   milliseconds timeout) {
  const Clock::time_point deadline = Clock::now() + timeout;
  // A reply is only delivered if the service's reply writer knows this reader, and a request
  // only if this writer knows a service's request reader: wait for both directions.
  if (!requests_.WaitForSubscribers(1, Remaining(deadline)).ok() ||
      !replies_.WaitForPublishers(1, Remaining(deadline)).ok()) {
    return UnavailableError(fmt::format("no inventory service found on partition '{}' within {}",
                                        options_.partition, Seconds(timeout)));
  }
  request.client_id = options_.client_id;
  std::optional<InventoryReplyMsg> last_unavailable;
  while (Clock::now() < deadline) {
    request.request_id = next_request_id_++;
    TAGFLEET_RETURN_IF_ERROR(requests_.Write(request));
    Clock::time_point resend_at = Clock::now() + options_.resend_interval;
    // After a kUnavailable reply, other replicas get retry_pause to give a better answer to the
    // same request (one that joined late may have no map yet while the others have); the wait
    // is also the pause before the retry.
    std::optional<InventoryReplyMsg> unavailable;
    Clock::time_point give_up_at = deadline;
    while (Clock::now() < give_up_at) {
      if (!unavailable && Clock::now() >= resend_at) {
        TAGFLEET_RETURN_IF_ERROR(requests_.Write(request));
        resend_at = Clock::now() + options_.resend_interval;
      }
      const milliseconds wait =
          unavailable ? Remaining(give_up_at)
                      : std::min(Remaining(give_up_at), Remaining(resend_at)) + milliseconds(1);
      // Whether data came or the wait timed out, the take below tells.
      TAGFLEET_RETURN_IF_ERROR(replies_.WaitForData(wait).status());
      TAGFLEET_ASSIGN_OR_RETURN(std::vector<InventoryReplyMsg> batch, replies_.Take());
      for (InventoryReplyMsg& r : batch) {
        // Replies to earlier requests (late duplicates from other replicas) are skipped.
        if (r.request_id != request.request_id) continue;
        if (r.status != ReplyStatus::kUnavailable || !options_.retry_unavailable) {
          // A service older than the state filter ignores it (the field is appended), so its
          // answer may hold tags of every state; what does not pass is dropped here.
          std::erase_if(r.results, [&](const transport::TagMapEntryMsg& e) {
            return !PassesStateFilter(request.state_mask, e.state);
          });
          return r;
        }
        if (!unavailable) {
          unavailable = std::move(r);
          give_up_at = std::min(deadline, Clock::now() + options_.retry_pause);
        }
      }
    }
    if (!unavailable) break;  // No reply at all before the deadline.
    last_unavailable = std::move(unavailable);
  }
  if (last_unavailable) return *last_unavailable;
  // An older service's Cyclone drops a request with an enumerator it does not know, unread.
  return UnavailableError(
      fmt::format("no inventory service answered on partition '{}' within {}{}", options_.partition,
                  Seconds(timeout),
                  request.kind == transport::QueryKind::kChanges
                      ? " (a service older than the changes query does not answer it)"
                      : ""));
}

}  // namespace tagfleet::inventory
