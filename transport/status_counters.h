#ifndef TAGFLEET_TRANSPORT_STATUS_COUNTERS_H_
#define TAGFLEET_TRANSPORT_STATUS_COUNTERS_H_

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "transport/messages.h"
#include "transport/rejection.h"

// The counters of the status heartbeats (tagfleet/status) as one typed table: each counter's
// wire name, what it counts and its unit. Nodes publish and readers (tagfleet demo, the fleet
// tests' status probe) read them through these definitions, so a misspelt counter fails to
// compile (or, given on tagfleet-status-probe's command line, is refused) instead of reading 0.
namespace tagfleet::transport {

// How a value moves: a counter only grows while the node runs (Prometheus rate() applies); a
// gauge is a level that may go up and down (sizes, flags, watermarks, versions).
enum class CounterKind { kCounter, kGauge };

struct CounterSpec {
  std::string_view name;  // A counter name (common/identifier.h), each once per node kind.
  std::string_view meaning;
  std::string_view unit;
  CounterKind kind = CounterKind::kCounter;
};

namespace counters {

// tagfleet-mapper
inline constexpr CounterSpec kInquiriesReceived{
    "inquiries_received", "inquiry samples that passed validation", "samples"};
inline constexpr CounterSpec kOdometryReceived{
    "odometry_received", "odometry samples that passed validation", "samples"};
inline constexpr CounterSpec kInquiriesApplied{
    "inquiries_applied", "inquiries stored and fed to the pipeline, each once", "inquiries"};
inline constexpr CounterSpec kOdometryApplied{
    "odometry_applied", "odometry samples stored and fed to the pipeline, each once", "samples"};
inline constexpr CounterSpec kDuplicates{"duplicates", "messages received again (resends)",
                                         "messages"};
inline constexpr CounterSpec kHeld{"held", "messages held ahead of a seq gap, in total",
                                   "messages"};
inline constexpr CounterSpec kReordered{"reordered", "held messages applied once the gap closed",
                                        "messages"};
inline constexpr CounterSpec kHeldNow{"held_now", "messages held ahead of a gap now", "messages",
                                      CounterKind::kGauge};
inline constexpr CounterSpec kDroppedBufferFull{
    "dropped_buffer_full", "messages dropped because a robot's reorder buffer was full",
    "messages"};
inline constexpr CounterSpec kDroppedRobotLimit{
    "dropped_robot_limit", "messages of robots beyond --max-robots", "messages"};
inline constexpr CounterSpec kDroppedHeldBytes{
    "dropped_held_bytes", "messages dropped because a robot's held messages reached --max-held-mib",
    "messages"};
inline constexpr CounterSpec kLimitedNewTags{
    "limited_new_tags", "inquiries refused: their robot's budget of new EPCs was spent", "samples"};
inline constexpr CounterSpec kLimitedInquiryRate{
    "limited_inquiry_rate", "inquiries refused: their robot was over its inquiry rate", "samples"};
inline constexpr CounterSpec kPassedBackwards{
    "passed_backwards", "received samples whose seq is not above their topic's last (resends)",
    "samples"};
inline constexpr CounterSpec kRejectedTotal{"rejected_total", "samples the validation refused",
                                            "samples"};
inline constexpr CounterSpec kStoreErrors{"store_errors", "failed writes to the store", "errors"};
inline constexpr CounterSpec kStoreDegraded{
    "store_degraded", "1 while the store cannot write its log and retries (node DEGRADED)", "flag",
    CounterKind::kGauge};
inline constexpr CounterSpec kStoreWriteFailures{
    "store_write_failures", "failed log writes or syncs since start (each retried)", "failures"};
inline constexpr CounterSpec kPipelineErrors{"pipeline_errors",
                                             "messages the mapping pipeline refused", "errors"};
inline constexpr CounterSpec kRobots{"robots", "robots with data", "robots", CounterKind::kGauge};
inline constexpr CounterSpec kNodes{"nodes", "pose-graph nodes", "nodes", CounterKind::kGauge};
inline constexpr CounterSpec kLoopClosures{"loop_closures", "loop-closure constraints",
                                           "constraints", CounterKind::kGauge};
inline constexpr CounterSpec kClosuresInconsistent{
    "closures_inconsistent",
    "loop closures above the closure guard's chi2 bound at the last background solution",
    "constraints", CounterKind::kGauge};
inline constexpr CounterSpec kClosuresDropped{
    "closures_dropped", "loop closures the closure guard dropped in the final solve", "constraints",
    CounterKind::kGauge};
inline constexpr CounterSpec kFrames{"frames", "separate frames among the robots", "frames",
                                     CounterKind::kGauge};
inline constexpr CounterSpec kGraphVersion{"graph_version", "version of the published estimate",
                                           "version", CounterKind::kGauge};
inline constexpr CounterSpec kOptimizerRounds{"optimizer_rounds", "background optimisation rounds",
                                              "rounds"};
inline constexpr CounterSpec kOptimizerDiscarded{
    "optimizer_discarded", "solutions dropped because components merged during the solve",
    "rounds"};
inline constexpr CounterSpec kAcksPublished{"acks_published", "acknowledgements written",
                                            "samples"};
inline constexpr CounterSpec kTrajectoriesPublished{"trajectories_published",
                                                    "corrected trajectories written", "samples"};
inline constexpr CounterSpec kTagMapRounds{"tag_map_rounds", "rounds of the running tag map",
                                           "rounds"};
inline constexpr CounterSpec kTagsMapped{
    "tags_mapped", "tags with an estimate in the running tag map", "tags", CounterKind::kGauge};
inline constexpr CounterSpec kTagEntriesPublished{"tag_entries_published",
                                                  "tag map entries written", "samples"};
inline constexpr CounterSpec kTagChangesPublished{
    "tag_changes_published", "tag changes written on tagfleet/tag_change", "samples"};
inline constexpr CounterSpec kTagMapInquiries{
    "tag_map_inquiries", "inquiries in the running tag map", "inquiries", CounterKind::kGauge};
inline constexpr CounterSpec kTagMapVersion{
    "tag_map_version", "graph version of the last tag map round's trajectories", "version",
    CounterKind::kGauge};

inline constexpr CounterSpec kPendingDetections{
    "pending_detections", "applied inquiries whose loop-closure detection has not run yet",
    "inquiries", CounterKind::kGauge};
inline constexpr CounterSpec kIndexDocuments{
    "index_documents", "fingerprints that loop-closure queries are scored against", "documents",
    CounterKind::kGauge};
inline constexpr CounterSpec kStoreTags{"store_tags", "EPCs in the store's dictionary", "tags",
                                        CounterKind::kGauge};
inline constexpr CounterSpec kStoreInquiries{"store_inquiries", "inquiries in the store",
                                             "inquiries", CounterKind::kGauge};
inline constexpr CounterSpec kStoreOdometry{"store_odometry", "odometry samples in the store",
                                            "samples", CounterKind::kGauge};
inline constexpr CounterSpec kStoreCombined{"store_combined", "combined fingerprints in the store",
                                            "documents", CounterKind::kGauge};
inline constexpr CounterSpec kStoreMemoryBytes{"store_memory_bytes",
                                               "memory of the store's tables and inverted indexes",
                                               "bytes", CounterKind::kGauge};
inline constexpr CounterSpec kWalBytesWritten{
    "wal_bytes_written", "bytes written to the store's write-ahead log since start", "bytes"};
inline constexpr CounterSpec kStoreSyncs{"store_syncs", "group commits (write and fdatasync)",
                                         "syncs"};
inline constexpr CounterSpec kSnapshots{"snapshots", "store snapshots written since start",
                                        "snapshots"};
inline constexpr CounterSpec kSnapshotAgeS{
    "snapshot_age_s", "time since the store's newest snapshot was written; absent before one", "s",
    CounterKind::kGauge};

// tagfleet-agent
inline constexpr CounterSpec kTotalMessages{"total_messages",
                                            "odometry and inquiries of the whole stream",
                                            "messages", CounterKind::kGauge};
inline constexpr CounterSpec kTotalInquiries{"total_inquiries", "inquiries of the whole stream",
                                             "inquiries", CounterKind::kGauge};
inline constexpr CounterSpec kGeneratedOdometry{"generated_odometry",
                                                "odometry samples produced so far", "samples"};
inline constexpr CounterSpec kGeneratedInquiries{"generated_inquiries", "inquiries produced so far",
                                                 "inquiries"};
inline constexpr CounterSpec kLastSeq{"last_seq", "seq of the newest message", "seq",
                                      CounterKind::kGauge};
inline constexpr CounterSpec kSentSeq{"sent_seq", "highest seq written to DDS", "seq",
                                      CounterKind::kGauge};
inline constexpr CounterSpec kAckedSeq{"acked_seq", "watermark the mapper acknowledged", "seq",
                                       CounterKind::kGauge};
inline constexpr CounterSpec kOutbox{"outbox", "messages kept until acknowledged", "messages",
                                     CounterKind::kGauge};
inline constexpr CounterSpec kInFlight{"in_flight", "messages sent and not yet acknowledged",
                                       "messages", CounterKind::kGauge};
inline constexpr CounterSpec kFirstSends{"first_sends", "messages written the first time",
                                         "messages"};
inline constexpr CounterSpec kResends{"resends", "writes of a seq that had been written before",
                                      "messages"};
inline constexpr CounterSpec kRewindsReconnect{
    "rewinds_reconnect", "resends from the watermark after the mapper came back", "rewinds"};
inline constexpr CounterSpec kRewindsIncarnation{
    "rewinds_incarnation", "resends from the watermark after a mapper restart", "rewinds"};
inline constexpr CounterSpec kRewindsStall{
    "rewinds_stall", "resends from the watermark after acknowledgements stalled", "rewinds"};
inline constexpr CounterSpec kAlreadyAcknowledged{
    "already_acknowledged", "messages added at or below the acknowledged watermark", "messages"};
inline constexpr CounterSpec kReconnects{
    "reconnects", "times the mapper was matched again after a loss", "reconnects"};
inline constexpr CounterSpec kWriteUnavailable{
    "write_unavailable", "writes refused by flow control (retried)", "writes"};
inline constexpr CounterSpec kTrajectories{"trajectories", "corrected trajectories received",
                                           "samples"};
inline constexpr CounterSpec kAgentGraphVersion{
    "graph_version", "version of the newest corrected trajectory", "version", CounterKind::kGauge};
inline constexpr CounterSpec kConnected{"connected", "1 while the mapper is matched", "flag",
                                        CounterKind::kGauge};
inline constexpr CounterSpec kCorrectionMm{"correction_mm",
                                           "distance between the corrected and the odometry pose",
                                           "mm", CounterKind::kGauge};
// tagfleet-agent with a spool (--spool-dir)
inline constexpr CounterSpec kSpoolRestored{
    "spool_restored", "unacknowledged messages reloaded from the spool at start", "messages"};
inline constexpr CounterSpec kSpoolDurableSeq{
    "spool_durable_seq", "highest seq fsync'd to the spool (nothing above is sent)", "seq",
    CounterKind::kGauge};
inline constexpr CounterSpec kSpoolSyncs{"spool_syncs", "group commits (fdatasync) of the spool",
                                         "syncs"};
inline constexpr CounterSpec kSpoolSegments{"spool_segments", "segment files in the spool now",
                                            "files", CounterKind::kGauge};
inline constexpr CounterSpec kSpoolBytes{"spool_bytes", "size of the spool now", "bytes",
                                         CounterKind::kGauge};
inline constexpr CounterSpec kSpoolErrors{"spool_errors",
                                          "failed spool writes or syncs (each retried)", "errors"};
// tagfleet-agent with a live source (stdin:, unix:, tcp:)
inline constexpr CounterSpec kLiveLines{"live_lines", "non-blank, non-comment lines received",
                                        "lines"};
inline constexpr CounterSpec kLiveResent{
    "live_resent", "lines a reconnected client repeated that the agent had already taken, skipped",
    "lines"};
inline constexpr CounterSpec kLiveBadLines{
    "live_bad_lines", "lines refused (syntax, field, unknown antenna, stamp order) and skipped",
    "lines"};
inline constexpr CounterSpec kLiveSkewed{
    "live_skewed", "inquiries further than --max-skew-s from the newest odometry, dropped",
    "inquiries"};
inline constexpr CounterSpec kLiveUncovered{
    "live_uncovered", "inquiries after the last odometry when the stream ended, dropped",
    "inquiries"};
inline constexpr CounterSpec kLiveConnections{"live_connections", "clients accepted", "clients"};
inline constexpr CounterSpec kLiveDisconnects{"live_disconnects", "clients that went away",
                                              "clients"};
inline constexpr CounterSpec kLiveRefused{"live_refused",
                                          "clients refused while another was streaming", "clients"};
inline constexpr CounterSpec kLiveBackpressurePauses{
    "live_backpressure_pauses", "times reading stopped because the outbox was full", "pauses"};

// tagfleet-inventory
inline constexpr CounterSpec kTags{"tags", "tags served", "tags", CounterKind::kGauge};
inline constexpr CounterSpec kTagUpdates{"tag_updates", "tag map samples that changed the store",
                                         "samples"};
inline constexpr CounterSpec kTagMapRefused{"tag_map_refused", "tag map samples the store refused",
                                            "samples"};
inline constexpr CounterSpec kTagMapDropped{
    "tag_map_dropped", "tag map samples the transport dropped as invalid", "samples"};
inline constexpr CounterSpec kRequests{"requests", "valid requests received", "requests"};
inline constexpr CounterSpec kRequestsDropped{
    "requests_dropped", "request samples the transport dropped as invalid", "samples"};
inline constexpr CounterSpec kQueriesWhere{
    "queries_where", "valid where requests received (one tag's position)", "requests"};
inline constexpr CounterSpec kQueriesNear{
    "queries_near", "valid near requests received (tags around a point)", "requests"};
inline constexpr CounterSpec kQueriesBox{
    "queries_box", "valid box requests received (tags in a rectangle)", "requests"};
inline constexpr CounterSpec kQueriesChanges{
    "queries_changes", "valid changes requests received (tag changes since a time)", "requests"};
inline constexpr CounterSpec kTagChanges{"tag_changes", "tag changes held", "changes",
                                         CounterKind::kGauge};
inline constexpr CounterSpec kTagChangesReceived{
    "tag_changes_received", "tag change samples that added a change", "samples"};
inline constexpr CounterSpec kTagChangeDuplicates{
    "tag_change_duplicates", "tag change samples of a seq already held (kept once)", "samples"};
inline constexpr CounterSpec kTagChangesDropped{
    "tag_changes_dropped", "tag change samples the transport dropped as invalid", "samples"};
inline constexpr CounterSpec kAnsweredOk{"answered_ok", "requests answered with results",
                                         "requests"};
inline constexpr CounterSpec kNotFound{"not_found", "requests answered not found", "requests"};
inline constexpr CounterSpec kInvalid{"invalid", "requests answered invalid", "requests"};
inline constexpr CounterSpec kUnavailable{
    "unavailable", "requests answered unavailable (no complete tag map yet)", "requests"};
inline constexpr CounterSpec kBusy{"busy", "requests the fair queue refused, told busy",
                                   "requests"};
inline constexpr CounterSpec kShed{
    "shed", "requests refused beyond the round's busy replies, unanswered", "requests"};
inline constexpr CounterSpec kUnclosed{
    "unclosed", "requests of a participant holding more than --max-open-requests open, unanswered",
    "requests"};
inline constexpr CounterSpec kReplyFailures{"reply_failures", "replies DDS refused", "replies"};

}  // namespace counters

// Every counter of a node kind, in publishing order; the mapper's rejected_<reason> counters
// (one per RejectReason, "samples the validation refused for that reason") follow
// kPassedBackwards.
std::span<const CounterSpec> CountersOf(NodeKind kind);
// "rejected_bad_id", ...
std::string_view RejectedCounterName(RejectReason reason);
// The node kinds that publish counters, in the order the documentation lists them.
std::span<const NodeKind> CountingNodeKinds();
// The spec of counter `name` of node kind `kind`, or nullptr.
const CounterSpec* FindCounter(NodeKind kind, std::string_view name);

// The names of the heartbeat's enums as the wire spells them: "mapper", "agent", "inventory",
// "tool"; "STARTING", "RUNNING", "DEGRADED", "STOPPING".
std::string_view NodeKindName(NodeKind kind);
std::string_view NodeStateName(NodeState state);

// Publishing and reading through the definitions.
void AddCounter(StatusMsg& msg, const CounterSpec& spec, uint64_t value);
std::optional<uint64_t> CounterValue(const StatusMsg& msg, const CounterSpec& spec);
std::optional<uint64_t> CounterValue(const StatusMsg& msg, std::string_view name);

}  // namespace tagfleet::transport

#endif  // TAGFLEET_TRANSPORT_STATUS_COUNTERS_H_
