#include "services/inventory/inventory_service.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <utility>
#include <vector>

#include "common/identifier.h"
#include "services/inventory/change_query.h"
#include "transport/status_counters.h"

namespace tagfleet::inventory {
namespace {

using transport::InventoryReplyMsg;
using transport::InventoryRequestMsg;
using transport::NodeState;
using transport::ReplyStatus;
using transport::TagChangeMsg;
using transport::TagMapEntryMsg;

// Keys of the service's rate-limited log lines.
enum LogKey : uint64_t {
  kLogRefusedEntry = 1,
  kLogReplyFailed,
  kLogTakeFailed,
  kLogStatusFailed,
  kLogChangeTooOld,
  kLogUnclosed
};

// DDS takes at most this many samples per call.
constexpr size_t kTakeChunk = 256;
// Longest wait on the read conditions, so that a heartbeat is never late by more than this.
constexpr std::chrono::milliseconds kMaxWait{500};
using std::chrono::milliseconds;

void RaiseMax(std::atomic<uint64_t>& max, uint64_t value) {
  uint64_t seen = max.load(std::memory_order_relaxed);
  while (value > seen && !max.compare_exchange_weak(seen, value, std::memory_order_relaxed)) {
  }
}

double NowS() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// A client's share of the service is its DDS participant's, not its client id's: a client id is
// the caller's to choose (and rotate), a participant is what DDS Security authenticates. A
// request whose writer is no longer known falls back to its client id.
std::string FairnessKey(uint64_t participant, const std::string& client_id) {
  return participant != 0 ? fmt::format("participant {:x}", participant) : "client " + client_id;
}

}  // namespace

Status InventoryServiceOptions::Validate() const {
  if (!IsValidId(name, IdKind::kNode)) {
    return InvalidArgumentError(
        fmt::format("service name '{}' must be 1-64 of A-Z a-z 0-9 _ . -", name));
  }
  if (!(cell_size_m >= SpatialIndex::kMinCellSizeM && cell_size_m <= SpatialIndex::kMaxCellSizeM)) {
    return InvalidArgumentError(fmt::format("cell size {} m is not in [{}, {}] m", cell_size_m,
                                            SpatialIndex::kMinCellSizeM,
                                            SpatialIndex::kMaxCellSizeM));
  }
  if (limits.max_limit < 1 || limits.max_limit > 10000 || limits.default_limit < 1 ||
      limits.default_limit > limits.max_limit) {
    return InvalidArgumentError("result limits must satisfy 1 <= default <= max <= 10000");
  }
  if (!(limits.max_radius_m > 0.0) || !(limits.max_box_area_m2 > 0.0)) {
    return InvalidArgumentError("query limits on radius and box area must be positive");
  }
  if (per_client_queue < 1 || max_clients < 1 || max_open_requests < 1 || intake_per_round < 1 ||
      answers_per_round < 1 || busy_replies_per_round < 1 || tag_map_per_round < 1 ||
      max_changes < 1) {
    return InvalidArgumentError("queue sizes and per-round batches must be at least 1");
  }
  if (status_period.count() < 0 || map_settle.count() < 0 || map_max_wait.count() < 0) {
    return InvalidArgumentError("status period, map settle time and map wait must be >= 0");
  }
  return Status::Ok();
}

StatusOr<std::unique_ptr<InventoryService>> InventoryService::Create(
    InventoryServiceOptions options) {
  TAGFLEET_RETURN_IF_ERROR(options.Validate());
  TAGFLEET_ASSIGN_OR_RETURN(transport::Participant participant,
                            transport::Participant::Create(options.domain));

  transport::SubscriberOptions map_options;
  map_options.partition = options.partition;
  auto tag_map = transport::Subscriber<TagMapEntryMsg>::Create(participant, map_options);
  if (!tag_map.ok()) return tag_map.status().WithContext("tag map subscriber");
  auto tag_changes = transport::Subscriber<TagChangeMsg>::Create(participant, map_options);
  if (!tag_changes.ok()) return tag_changes.status().WithContext("tag change subscriber");

  const std::string query_partition = options.query_partition.value_or(options.partition);
  transport::SubscriberOptions request_options;
  request_options.partition = query_partition;
  request_options.limits.max_query_results = options.limits.max_limit;
  request_options.record_senders = true;  // fairness per participant (FairnessKey)
  auto requests = transport::Subscriber<InventoryRequestMsg>::Create(participant, request_options);
  if (!requests.ok()) return requests.status().WithContext("request subscriber");

  transport::PublisherOptions reply_options;
  reply_options.partition = query_partition;
  auto replies = transport::Publisher<InventoryReplyMsg>::Create(participant, reply_options);
  if (!replies.ok()) return replies.status().WithContext("reply publisher");

  std::optional<transport::Publisher<transport::StatusMsg>> status;
  if (options.status_period.count() > 0) {
    transport::PublisherOptions status_options;
    status_options.partition = options.partition;
    auto s = transport::Publisher<transport::StatusMsg>::Create(participant, status_options);
    if (!s.ok()) return s.status().WithContext("status publisher");
    status.emplace(std::move(*s));
  }

  TAGFLEET_ASSIGN_OR_RETURN(auto waitset, transport::WaitSet::Create(participant));
  TAGFLEET_RETURN_IF_ERROR(waitset.Attach(tag_map->read_condition()));
  TAGFLEET_RETURN_IF_ERROR(waitset.Attach(tag_changes->read_condition()));
  TAGFLEET_RETURN_IF_ERROR(waitset.Attach(requests->read_condition()));

  return std::unique_ptr<InventoryService>(new InventoryService(
      std::move(options), std::move(participant), std::move(*tag_map), std::move(*tag_changes),
      std::move(*requests), std::move(*replies), std::move(status), std::move(waitset)));
}

InventoryService::InventoryService(InventoryServiceOptions options,
                                   transport::Participant participant,
                                   transport::Subscriber<TagMapEntryMsg> tag_map,
                                   transport::Subscriber<TagChangeMsg> tag_changes,
                                   transport::Subscriber<InventoryRequestMsg> requests,
                                   transport::Publisher<InventoryReplyMsg> replies,
                                   std::optional<transport::Publisher<transport::StatusMsg>> status,
                                   transport::WaitSet waitset)
    : options_(std::move(options)),
      participant_(std::move(participant)),
      tag_map_(std::move(tag_map)),
      tag_changes_(std::move(tag_changes)),
      requests_(std::move(requests)),
      replies_(std::move(replies)),
      status_(std::move(status)),
      waitset_(std::move(waitset)),
      tags_(options_.cell_size_m),
      readiness_({.settle = options_.map_settle, .max_wait = options_.map_max_wait}),
      changes_(options_.max_changes),
      changes_readiness_({.settle = options_.map_settle, .max_wait = options_.map_max_wait}),
      queue_(options_.per_client_queue, options_.max_clients),
      telemetry_(options_.name, transport::NodeKind::kInventory),
      query_seconds_(telemetry_.Histogram(telemetry::histograms::kQuerySeconds)) {}

InventoryService::~InventoryService() { Stop(); }

void InventoryService::Start() {
  if (thread_.joinable() || stop_.load()) return;
  thread_ = std::thread([this] { Loop(); });
}

void InventoryService::Stop() {
  stop_.store(true);
  if (!thread_.joinable()) return;
  (void)waitset_.Wake();
  thread_.join();
}

void InventoryService::CountKind(transport::QueryKind kind) {
  switch (kind) {
    case transport::QueryKind::kWhere:
      counters_.queries_where.fetch_add(1, std::memory_order_relaxed);
      break;
    case transport::QueryKind::kNear:
      counters_.queries_near.fetch_add(1, std::memory_order_relaxed);
      break;
    case transport::QueryKind::kBox:
      counters_.queries_box.fetch_add(1, std::memory_order_relaxed);
      break;
    case transport::QueryKind::kChanges:
      counters_.queries_changes.fetch_add(1, std::memory_order_relaxed);
      break;
  }
}

void InventoryService::CountStatus(transport::ReplyStatus status) {
  switch (status) {
    case transport::ReplyStatus::kOk:
      counters_.answered_ok.fetch_add(1, std::memory_order_relaxed);
      break;
    case transport::ReplyStatus::kNotFound:
      counters_.not_found.fetch_add(1, std::memory_order_relaxed);
      break;
    case transport::ReplyStatus::kInvalidArgument:
    case transport::ReplyStatus::kInternal:  // Only an unknown query kind, which validation
                                             // refuses.
      counters_.invalid.fetch_add(1, std::memory_order_relaxed);
      break;
    case transport::ReplyStatus::kUnavailable:
      counters_.unavailable.fetch_add(1, std::memory_order_relaxed);
      break;
  }
}

void InventoryService::RecordQuery(transport::QueryKind kind, transport::ReplyStatus status,
                                   double seconds) {
  counters_.requests.fetch_add(1, std::memory_order_relaxed);
  CountKind(kind);
  CountStatus(status);
  query_seconds_.Observe(seconds);
}

InventoryStats InventoryService::stats() const {
  const auto get = [](const std::atomic<uint64_t>& a) { return a.load(std::memory_order_relaxed); };
  InventoryStats s;
  s.ready = counters_.ready.load(std::memory_order_relaxed);
  s.tags = get(counters_.tags);
  s.map_version = get(counters_.map_version);
  s.tag_updates = get(counters_.tag_updates);
  s.tag_map_refused = get(counters_.tag_map_refused);
  s.tag_map_dropped = tag_map_.rejects().total();
  s.requests = requests_.accepted();
  s.requests_dropped = requests_.rejects().total();
  s.queries_where = get(counters_.queries_where);
  s.queries_near = get(counters_.queries_near);
  s.queries_box = get(counters_.queries_box);
  s.queries_changes = get(counters_.queries_changes);
  s.tag_changes = get(counters_.tag_changes);
  s.tag_changes_received = get(counters_.tag_changes_received);
  s.tag_change_duplicates = get(counters_.tag_change_duplicates);
  s.tag_changes_dropped = tag_changes_.rejects().total();
  s.answered_ok = get(counters_.answered_ok);
  s.not_found = get(counters_.not_found);
  s.invalid = get(counters_.invalid);
  s.unavailable = get(counters_.unavailable);
  s.busy = get(counters_.busy);
  s.shed = get(counters_.shed);
  s.unclosed = get(counters_.unclosed);
  s.reply_failures = get(counters_.reply_failures);
  s.max_queued = get(counters_.max_queued);
  return s;
}

void InventoryService::Loop() {
  using Clock = std::chrono::steady_clock;
  spdlog::info("inventory {}: answering on partition '{}', tag map from partition '{}'",
               options_.name, options_.query_partition.value_or(options_.partition),
               options_.partition);
  Clock::time_point next_status = Clock::now();
  while (!stop_.load(std::memory_order_relaxed)) {
    bool worked = IngestTagMap();
    worked |= IngestChanges();
    UpdateReadiness();
    worked |= TakeRequests();
    worked |= AnswerQueued();
    worked |= SendRefusals();
    const Clock::time_point now = Clock::now();
    if (status_ && now >= next_status) {
      PublishStatus(counters_.ready.load() ? NodeState::kRunning : NodeState::kStarting);
      next_status = now + options_.status_period;
    }
    if (worked || !queue_.empty()) continue;
    // A replica still settling wakes up often enough to notice it became ready (and to say
    // so in its log and heartbeat) without a request to wake it.
    const bool settling =
        (!counters_.ready.load() && readiness_.any_samples()) || changes_.settling();
    auto wait = settling ? milliseconds(50) : kMaxWait;
    if (status_) {
      wait = std::min(wait, std::chrono::duration_cast<std::chrono::milliseconds>(
                                std::max(next_status - now, Clock::duration::zero())));
    }
    StatusOr<bool> woke = waitset_.Wait(wait);
    if (!woke.ok()) {
      log_.Log(kLogTakeFailed, spdlog::level::err, "inventory {}: wait: {}", options_.name,
               woke.status().ToString());
    }
  }
  if (status_) PublishStatus(NodeState::kStopping);
}

bool InventoryService::IngestTagMap() {
  size_t taken = 0;
  while (taken < options_.tag_map_per_round) {
    StatusOr<std::vector<TagMapEntryMsg>> batch =
        tag_map_.Take(std::min(kTakeChunk, options_.tag_map_per_round - taken));
    if (!batch.ok()) {
      log_.Log(kLogTakeFailed, spdlog::level::err, "inventory {}: taking tag map: {}",
               options_.name, batch.status().ToString());
      break;
    }
    if (batch->empty()) break;
    taken += batch->size();
    // One exclusive lock per chunk: readers wait for at most kTakeChunk upserts.
    tags_.Write([&](TagStore& store) {
      for (const TagMapEntryMsg& entry : *batch) {
        if (const Status s = store.Upsert(entry); !s.ok()) {
          counters_.tag_map_refused.fetch_add(1, std::memory_order_relaxed);
          log_.Log(kLogRefusedEntry, spdlog::level::warn, "inventory {}: tag map entry refused: {}",
                   options_.name, s.message());
        }
      }
    });
  }
  const TagStore& store = tags_.writer_view();
  if (taken > 0) {
    readiness_.OnSamples(MapReadiness::Clock::now());
    counters_.tags.store(store.size(), std::memory_order_relaxed);
    counters_.map_version.store(store.map_version(), std::memory_order_relaxed);
    counters_.tag_updates.store(store.updates(), std::memory_order_relaxed);
  }
  return taken > 0;
}

bool InventoryService::IngestChanges() {
  size_t taken = 0;
  while (taken < options_.tag_map_per_round) {
    StatusOr<std::vector<TagChangeMsg>> batch =
        tag_changes_.Take(std::min(kTakeChunk, options_.tag_map_per_round - taken));
    if (!batch.ok()) {
      log_.Log(kLogTakeFailed, spdlog::level::err, "inventory {}: taking tag changes: {}",
               options_.name, batch.status().ToString());
      break;
    }
    if (batch->empty()) break;
    taken += batch->size();
    changes_.Write([&](ChangeLog& log) {
      for (const TagChangeMsg& change : *batch) {
        switch (log.Add(change)) {
          case ChangeLog::AddResult::kAdded:
            counters_.tag_changes_received.fetch_add(1, std::memory_order_relaxed);
            break;
          case ChangeLog::AddResult::kDuplicate:
          case ChangeLog::AddResult::kReplaced:
            counters_.tag_change_duplicates.fetch_add(1, std::memory_order_relaxed);
            break;
          case ChangeLog::AddResult::kTooOld:
            log_.Log(kLogChangeTooOld, spdlog::level::debug,
                     "inventory {}: tag change {} older than the {} held, not kept", options_.name,
                     change.seq, log.size());
            break;
        }
      }
    });
  }
  if (taken > 0) {
    changes_readiness_.OnSamples(MapReadiness::Clock::now());
    counters_.tag_changes.store(changes_.writer_view().size(), std::memory_order_relaxed);
  }
  ChangesReady();
  return taken > 0;
}

bool InventoryService::ChangesReady() {
  const bool ready =
      !changes_readiness_.any_samples() || changes_readiness_.Ready(MapReadiness::Clock::now());
  changes_.SetSettling(!ready);
  return ready;
}

bool InventoryService::TakeRequests() {
  size_t taken = 0;
  while (taken < options_.intake_per_round) {
    StatusOr<std::vector<InventoryRequestMsg>> batch =
        requests_.Take(std::min(kTakeChunk, options_.intake_per_round - taken));
    if (!batch.ok()) {
      log_.Log(kLogTakeFailed, spdlog::level::err, "inventory {}: taking requests: {}",
               options_.name, batch.status().ToString());
      break;
    }
    if (batch->empty()) break;
    taken += batch->size();
    const std::vector<uint64_t>& senders = requests_.senders();
    for (size_t i = 0; i < batch->size(); ++i) {
      InventoryRequestMsg& request = (*batch)[i];
      const uint64_t sender = i < senders.size() ? senders[i] : 0;
      if (sender != 0 && requests_.open_instances(sender) > options_.max_open_requests) {
        counters_.unclosed.fetch_add(1, std::memory_order_relaxed);
        log_.Log(kLogUnclosed, spdlog::level::warn,
                 "inventory {}: dropped a request of client '{}': its participant holds {} "
                 "requests open (never unregistered), more than --max-open-requests {}",
                 options_.name, request.client_id, requests_.open_instances(sender),
                 options_.max_open_requests);
        continue;
      }
      CountKind(request.kind);
      Refusal refusal{request.client_id, request.request_id, OfferResult::kQueued};
      const std::string key = FairnessKey(sender, request.client_id);
      refusal.why = queue_.Offer(key, std::move(request));
      if (refusal.why == OfferResult::kQueued) continue;
      if (refused_.size() < options_.busy_replies_per_round) {
        refused_.push_back(std::move(refusal));
      } else {
        counters_.shed.fetch_add(1, std::memory_order_relaxed);
      }
    }
    RaiseMax(counters_.max_queued, queue_.size());
  }
  return taken > 0;
}

bool InventoryService::AnswerQueued() {
  if (queue_.empty()) return false;
  const bool ready = UpdateReadiness();
  const TagStore& store = tags_.writer_view();
  size_t answered = 0;
  while (answered < options_.answers_per_round) {
    std::optional<InventoryRequestMsg> request = queue_.Next();
    if (!request) break;
    ++answered;
    const auto start = std::chrono::steady_clock::now();
    InventoryReplyMsg reply;
    if (request->kind == transport::QueryKind::kChanges) {
      if (ChangesReady()) {
        reply = AnswerChanges(changes_.writer_view(), *request, options_.limits);
      } else {
        reply.client_id = request->client_id;
        reply.request_id = request->request_id;
        reply.status = ReplyStatus::kUnavailable;
        reply.map_version = changes_.writer_view().map_version();
        reply.message = fmt::format("receiving the tag changes ({} so far); retry later",
                                    changes_.writer_view().size());
      }
    } else if (ready || store.empty()) {
      reply = Answer(store, *request, options_.limits);
    } else {
      reply.client_id = request->client_id;
      reply.request_id = request->request_id;
      reply.status = ReplyStatus::kUnavailable;
      reply.map_version = store.map_version();
      reply.message =
          fmt::format("receiving the tag map ({} tags so far); retry later", store.size());
    }
    CountStatus(reply.status);
    SendReply(reply);
    query_seconds_.ObserveSince(start);
  }
  return answered > 0;
}

bool InventoryService::UpdateReadiness() {
  const bool ready = readiness_.Ready(MapReadiness::Clock::now());
  if (ready && !counters_.ready.exchange(true, std::memory_order_relaxed)) {
    tags_.SetReady();
    const TagStore& store = tags_.writer_view();
    spdlog::info("inventory {}: answering from {} tags (map version {})", options_.name,
                 store.size(), store.map_version());
  }
  return ready;
}

bool InventoryService::SendRefusals() {
  if (refused_.empty()) return false;
  InventoryReplyMsg reply;
  reply.status = ReplyStatus::kUnavailable;
  reply.map_version = tags_.writer_view().map_version();
  for (Refusal& r : refused_) {
    reply.client_id = std::move(r.client_id);
    reply.request_id = r.request_id;
    reply.message =
        r.why == OfferResult::kClientFull
            ? fmt::format("busy: {} requests of this client are already waiting; retry later",
                          queue_.per_client_cap())
            : fmt::format("busy: {} clients are already waiting; retry later",
                          queue_.max_clients());
    counters_.busy.fetch_add(1, std::memory_order_relaxed);
    SendReply(reply);
  }
  refused_.clear();
  return true;
}

void InventoryService::SendReply(const InventoryReplyMsg& reply) {
  if (const Status s = replies_.Write(reply); !s.ok()) {
    counters_.reply_failures.fetch_add(1, std::memory_order_relaxed);
    log_.Log(kLogReplyFailed, spdlog::level::warn,
             "inventory {}: reply {} to client {} not sent: {}", options_.name, reply.request_id,
             reply.client_id, s.ToString());
  }
}

void InventoryService::PublishStatus(NodeState state) {
  const InventoryStats s = stats();
  transport::StatusMsg msg;
  msg.node = options_.name;
  msg.kind = transport::NodeKind::kInventory;
  msg.state = state;
  msg.stamp_s = NowS();
  msg.detail = fmt::format("{} tags, map version {}", s.tags, s.map_version);
  AddCounter(msg, transport::counters::kTags, s.tags);
  AddCounter(msg, transport::counters::kTagUpdates, s.tag_updates);
  AddCounter(msg, transport::counters::kTagMapRefused, s.tag_map_refused);
  AddCounter(msg, transport::counters::kTagMapDropped, s.tag_map_dropped);
  AddCounter(msg, transport::counters::kRequests, s.requests);
  AddCounter(msg, transport::counters::kRequestsDropped, s.requests_dropped);
  AddCounter(msg, transport::counters::kQueriesWhere, s.queries_where);
  AddCounter(msg, transport::counters::kQueriesNear, s.queries_near);
  AddCounter(msg, transport::counters::kQueriesBox, s.queries_box);
  AddCounter(msg, transport::counters::kQueriesChanges, s.queries_changes);
  AddCounter(msg, transport::counters::kTagChanges, s.tag_changes);
  AddCounter(msg, transport::counters::kTagChangesReceived, s.tag_changes_received);
  AddCounter(msg, transport::counters::kTagChangeDuplicates, s.tag_change_duplicates);
  AddCounter(msg, transport::counters::kTagChangesDropped, s.tag_changes_dropped);
  AddCounter(msg, transport::counters::kAnsweredOk, s.answered_ok);
  AddCounter(msg, transport::counters::kNotFound, s.not_found);
  AddCounter(msg, transport::counters::kInvalid, s.invalid);
  AddCounter(msg, transport::counters::kUnavailable, s.unavailable);
  AddCounter(msg, transport::counters::kBusy, s.busy);
  AddCounter(msg, transport::counters::kShed, s.shed);
  AddCounter(msg, transport::counters::kUnclosed, s.unclosed);
  AddCounter(msg, transport::counters::kReplyFailures, s.reply_failures);
  telemetry_.Publish(msg);
  if (!status_) return;
  if (const Status w = status_->Write(msg); !w.ok()) {
    log_.Log(kLogStatusFailed, spdlog::level::warn, "inventory {}: heartbeat not sent: {}",
             options_.name, w.ToString());
  }
}

}  // namespace tagfleet::inventory
