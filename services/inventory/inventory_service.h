#ifndef TAGFLEET_SERVICES_INVENTORY_INVENTORY_SERVICE_H_
#define TAGFLEET_SERVICES_INVENTORY_INVENTORY_SERVICE_H_

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "common/status.h"
#include "services/inventory/fair_queue.h"
#include "services/inventory/map_readiness.h"
#include "services/inventory/query_engine.h"
#include "services/inventory/shared_change_log.h"
#include "services/inventory/shared_tag_store.h"
#include "services/inventory/tag_store.h"
#include "telemetry/node_telemetry.h"
#include "transport/domain.h"
#include "transport/messages.h"
#include "transport/participant.h"
#include "transport/publisher.h"
#include "transport/rate_limited_log.h"
#include "transport/subscriber.h"
#include "transport/waitset.h"

namespace tagfleet::inventory {

struct InventoryServiceOptions {
  // Node id in heartbeats on tagfleet/status ([A-Za-z0-9_.-]{1,64}).
  std::string name = "inventory";
  // DDS partition of the tag map and the heartbeat: the mapper's.
  std::string partition;
  // DDS partition of requests and replies; nullopt: `partition`. Replicas that share it all
  // answer every request (the client takes the first reply), which keeps queries answered while
  // any replica lives; replicas with partitions of their own split the clients between them.
  std::optional<std::string> query_partition;
  transport::Domain domain;
  // Grid cell of the spatial index, m: about the radius of a typical near query.
  double cell_size_m = 2.0;
  QueryLimits limits;
  // Requests of one client waiting to be answered; more are answered "busy, retry".
  size_t per_client_queue = 16;
  // Clients with waiting requests; a request of one more is answered "busy, retry".
  size_t max_clients = 1024;
  // Request instances one participant may hold open in this service's reader. A client's
  // publisher unregisters each request right after writing it, so an honest one holds a few
  // at most; one that never does makes DDS keep every request it sent. Its requests beyond
  // this are dropped unanswered (counted as unclosed).
  size_t max_open_requests = 256;
  // Requests taken off DDS, requests answered, and refusals sent, per round of the service
  // loop, in that order. Taking is cheap and answering and refusing cost a write each, so the
  // loop takes far more than it writes: it reaches a quiet client's request behind a flooder's
  // backlog within a round or two, and answers it before the round's refusals go out. Refused
  // requests beyond busy_replies_per_round in a round are dropped without a reply (counted as
  // shed): otherwise a client that writes requests as fast as the service writes refusals
  // would make every round longer than the one before.
  size_t intake_per_round = 4096;
  size_t answers_per_round = 64;
  size_t busy_replies_per_round = 256;
  // Tag map samples taken per round at most, before requests get their turn; as many tag
  // changes again.
  size_t tag_map_per_round = 8192;
  // Tag changes kept (the newest by seq); about 120 bytes each in memory. 100000: the mapper's
  // history depth (transport/topics.h, kTagChangeHistoryDepth) many times over.
  size_t max_changes = 100000;
  // A starting replica answers "receiving the tag map, retry" until the tag map stream has been
  // quiet this long after its first sample, or for at most map_max_wait (see MapReadiness).
  // Zero settle: answer from the first sample on.
  std::chrono::milliseconds map_settle{500};
  std::chrono::milliseconds map_max_wait{10000};
  // Heartbeat period; zero: no heartbeat.
  std::chrono::milliseconds status_period{1000};

  [[nodiscard]] Status Validate() const;
};

// Counters since start; any thread may read them.
struct InventoryStats {
  bool ready = false;  // Holds the whole map (MapReadiness) and answers queries.
  uint64_t tags = 0;
  uint64_t map_version = 0;
  uint64_t tag_updates = 0;       // Tag map samples that changed the store.
  uint64_t tag_map_refused = 0;   // Samples the store refused (see TagStore::Upsert).
  uint64_t tag_map_dropped = 0;   // Samples the transport dropped as invalid.
  uint64_t requests = 0;          // Valid requests received.
  uint64_t requests_dropped = 0;  // Request samples the transport dropped as invalid.
  uint64_t queries_where = 0;     // Valid requests by kind.
  uint64_t queries_near = 0;
  uint64_t queries_box = 0;
  uint64_t queries_changes = 0;
  uint64_t tag_changes = 0;            // Changes held.
  uint64_t tag_changes_received = 0;   // Change samples that added a change.
  uint64_t tag_change_duplicates = 0;  // Change samples of a seq already held (or replacing it).
  uint64_t tag_changes_dropped = 0;    // Change samples the transport dropped as invalid.
  uint64_t answered_ok = 0;
  uint64_t not_found = 0;
  uint64_t invalid = 0;
  uint64_t unavailable = 0;  // No tag map yet, or still receiving it.
  uint64_t busy = 0;         // Refused by the fair queue and told so.
  uint64_t shed = 0;         // Refused by the fair queue, beyond the round's refusals: no reply.
  uint64_t unclosed = 0;     // From a participant over max_open_requests: no reply.
  uint64_t reply_failures = 0;
  uint64_t max_queued = 0;  // Most requests waiting at once.
};

// The inventory service: keeps the tag map of tagfleet/tag_map in a TagStore and the changes of
// tagfleet/tag_change in a ChangeLog, and answers tagfleet/inventory/request with
// tagfleet/inventory/reply.
//
// One thread runs the loop: take tag map samples (they come first, and a starting replica
// answers only once MapReadiness says it holds the whole map), take requests into a FairQueue
// (per client, round-robin, capped; the excess is answered kUnavailable "busy"), answer a batch
// of queued requests, publish a heartbeat when due, and wait on the DDS read conditions when
// there is nothing to do.
class InventoryService {
 public:
  // Creates the participant and every endpoint; the loop starts with Start().
  [[nodiscard]] static StatusOr<std::unique_ptr<InventoryService>> Create(
      InventoryServiceOptions options);
  ~InventoryService();
  InventoryService(const InventoryService&) = delete;
  InventoryService& operator=(const InventoryService&) = delete;

  void Start();
  // Ends the loop and joins it; a final heartbeat says STOPPING. Idempotent.
  void Stop();

  InventoryStats stats() const;
  // Counts a query answered elsewhere (the HTTP API) like the DDS path's: by kind and status, and
  // its time in the query latency histogram. Thread-safe.
  void RecordQuery(transport::QueryKind kind, transport::ReplyStatus status, double seconds);
  // The latest heartbeat (updated at every status_period, the DDS heartbeat's) and the query
  // latency histogram: MountTelemetryRoutes(routes, telemetry()) serves them (any thread).
  const telemetry::NodeTelemetry& telemetry() const { return telemetry_; }

  // The replica's tag map, for readers on other threads (the HTTP API): SharedTagStore::Read.
  const SharedTagStore& tags() const { return tags_; }
  // The replica's tag changes, likewise: SharedChangeLog::Read.
  const SharedChangeLog& changes() const { return changes_; }
  const InventoryServiceOptions& options() const { return options_; }

 private:
  InventoryService(InventoryServiceOptions options, transport::Participant participant,
                   transport::Subscriber<transport::TagMapEntryMsg> tag_map,
                   transport::Subscriber<transport::TagChangeMsg> tag_changes,
                   transport::Subscriber<transport::InventoryRequestMsg> requests,
                   transport::Publisher<transport::InventoryReplyMsg> replies,
                   std::optional<transport::Publisher<transport::StatusMsg>> status,
                   transport::WaitSet waitset);

  void Loop();
  bool IngestTagMap();
  bool IngestChanges();
  // Whether changes queries are answered: no change received yet, or the stream settled.
  bool ChangesReady();
  bool TakeRequests();
  bool AnswerQueued();
  // Latches stats().ready and logs the moment; true if ready.
  bool UpdateReadiness();
  void SendReply(const transport::InventoryReplyMsg& reply);
  // Sends the busy replies of the round's refused requests.
  bool SendRefusals();
  void PublishStatus(transport::NodeState state);

  InventoryServiceOptions options_;
  // Declared before the endpoints: they are its children and must be deleted first.
  transport::Participant participant_;
  transport::Subscriber<transport::TagMapEntryMsg> tag_map_;
  transport::Subscriber<transport::TagChangeMsg> tag_changes_;
  transport::Subscriber<transport::InventoryRequestMsg> requests_;
  transport::Publisher<transport::InventoryReplyMsg> replies_;
  std::optional<transport::Publisher<transport::StatusMsg>> status_;
  transport::WaitSet waitset_;

  // Written by the loop thread only; read by it without a lock and by others through Read.
  SharedTagStore tags_;
  MapReadiness readiness_;
  SharedChangeLog changes_;
  // A late replica receives the change history like the map, over some time: it answers
  // changes queries "unavailable" from its first change until that stream settles.
  MapReadiness changes_readiness_;
  FairQueue<transport::InventoryRequestMsg> queue_;
  struct Refusal {
    std::string client_id;
    uint64_t request_id;
    OfferResult why;
  };
  std::vector<Refusal> refused_;  // This round's, at most busy_replies_per_round.
  transport::RateLimitedLog log_;

  // The query counters of both paths (DDS requests and RecordQuery), thread-safe.
  void CountKind(transport::QueryKind kind);
  void CountStatus(transport::ReplyStatus status);

  struct Counters {
    std::atomic<bool> ready{false};
    std::atomic<uint64_t> tags{0}, map_version{0}, tag_updates{0}, tag_map_refused{0};
    std::atomic<uint64_t> requests{0}, answered_ok{0}, not_found{0}, invalid{0};
    std::atomic<uint64_t> unavailable{0}, busy{0}, shed{0}, unclosed{0}, reply_failures{0},
        max_queued{0};
    std::atomic<uint64_t> queries_where{0}, queries_near{0}, queries_box{0}, queries_changes{0};
    std::atomic<uint64_t> tag_changes{0}, tag_changes_received{0}, tag_change_duplicates{0};
  } counters_;
  telemetry::NodeTelemetry telemetry_;
  telemetry::LatencyHistogram& query_seconds_;

  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace tagfleet::inventory

#endif  // TAGFLEET_SERVICES_INVENTORY_INVENTORY_SERVICE_H_
