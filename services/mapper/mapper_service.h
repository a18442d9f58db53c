#ifndef TAGFLEET_SERVICES_MAPPER_MAPPER_SERVICE_H_
#define TAGFLEET_SERVICES_MAPPER_MAPPER_SERVICE_H_

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>

#include "common/status.h"
#include "services/mapper/live_map.h"
#include "services/mapper/mapper_core.h"
#include "services/mapper/mapper_options.h"
#include "services/mapper/optimizer_loop.h"
#include "services/mapper/robot_limits.h"
#include "services/mapper/tag_map_loop.h"
#include "slam/core/tag_dictionary.h"
#include "telemetry/node_telemetry.h"
#include "transport/participant.h"
#include "transport/publisher.h"
#include "transport/rejection.h"
#include "transport/subscriber.h"
#include "transport/waitset.h"

namespace tagfleet::http {
class Server;  // http/server.h, included by the .cc after the Eigen users (live_map_routes.h).
}  // namespace tagfleet::http

namespace tagfleet::mapper {

struct MapperServiceStats {
  uint64_t incarnation = 0;
  uint64_t inquiries_received = 0;  // Passed transport validation.
  uint64_t odometry_received = 0;
  uint64_t passed_backwards = 0;  // Of those, seq not above the topic's last (resends).
  std::array<uint64_t, transport::kNumRejectReasons> rejected{};  // Both topics, per reason.
  uint64_t rejected_total = 0;
  IngestCounters ingest;
  RobotLimitCounters limits;
  size_t held_now = 0;
  CoreStats core;
  db::StoreStats store;
  OptimizerLoopStats optimizer;
  TagMapLoopStats tag_map;
  uint64_t acks_published = 0;
  uint64_t trajectories_published = 0;
  uint64_t status_published = 0;
};

// The DDS front end of the mapper (docs/mapper.md): receives inquiries and odometry, orders them
// per robot by seq, stores and maps them (MapperCore), acknowledges what the store made durable,
// optimises in the background (OptimizerLoop) and publishes corrected trajectories and a status
// heartbeat.
//
// Threads: an ingest thread (takes, applies, publishes acks, latest poses and status, and in
// between runs the loop-closure detection of what it applied: MapperCore::DetectNext), the
// optimiser thread (publishes full trajectories after each round), the tag map thread (publishes
// changed tag entries after each round), a snapshot thread and the
// store's sync thread (whose on_durable only enqueues acks and wakes the ingest thread).
class MapperService {
 public:
  // Prepares the data directory, recovers and replays the store, creates the DDS entities and
  // publishes an ack with the new incarnation for every robot the store knows. Does not start
  // any thread. FailedPrecondition: the options do not fit the data directory (see
  // PrepareDataDir; --site-plan without a start pose); tagfleet-mapper exits 2 for it, 1 for any
  // other error.
  // `telemetry` (optional; else the service makes its own) receives every heartbeat from the
  // first STARTING one on: given one that an HTTP server already serves, /healthz answers during
  // the recovery in Create.
  [[nodiscard]] static StatusOr<std::unique_ptr<MapperService>> Create(
      const MapperOptions& options, std::shared_ptr<telemetry::NodeTelemetry> telemetry = nullptr);
  // The telemetry's node id and kind for `options`.
  static std::shared_ptr<telemetry::NodeTelemetry> MakeTelemetry(const MapperOptions& options);
  // Without Stop(): threads are stopped, nothing final is computed or written (as after a crash,
  // except that the store syncs what it has).
  ~MapperService();

  void Start();
  // Thread-safe: asks the ingest thread to stop; Stop() does the rest.
  void RequestStop();
  // Stops ingest, syncs and publishes the last acks, lets the running optimisation round finish;
  // with `final_outputs` also runs the final optimisation, publishes the trajectories and writes
  // DATA/estimated.csv; closes the store.
  [[nodiscard]] Status Stop(bool final_outputs = true);

  uint64_t incarnation() const { return incarnation_; }
  MapperServiceStats Stats() const;
  MapperCore& core() { return *core_; }
  // The latest heartbeat and the latency histograms, for the HTTP front end (any thread).
  const telemetry::NodeTelemetry& telemetry() const { return *telemetry_; }
  const DataDirSetup& setup() const { return core_->setup(); }

 private:
  // Defined in the .cc, where http::Server is complete (its unique_ptr member needs it).
  MapperService(const MapperOptions& options, std::shared_ptr<telemetry::NodeTelemetry> telemetry);
  Status Init();
  void IngestLoop();
  // Runs deferred loop-closure detections one at a time until none is left, input or a wake is
  // waiting (then returns true), or `slice` has passed.
  bool DetectUntilInput(std::chrono::milliseconds slice);
  void OnDurable(const std::vector<db::RobotWatermark>& advanced);
  void PublishAcks(const std::map<std::string, uint64_t>& acks);
  void PublishPendingAcks();
  void PublishTrajectories(bool with_nodes, std::span<const std::string> only);
  void PublishTagMap(const std::vector<transport::TagMapEntryMsg>& entries);
  // TagMapLoop::PublishChanges: writes in order, stops at the first failure.
  size_t PublishTagChanges(const std::vector<transport::TagChangeMsg>& changes);
  void PublishStatus(transport::NodeState state);
  // --http-listen: the live map's snapshot (its layout from --site-plan) and the server with the
  // live map's and the telemetry's routes, started first thing in Init so that /healthz answers
  // (STARTING) during the store's recovery.
  Status StartHttp();
  void LogProgress();
  void SnapshotLoop();
  void StopThreads();

  const MapperOptions options_;
  uint64_t incarnation_ = 0;
  const std::shared_ptr<telemetry::NodeTelemetry> telemetry_;

  // Declared before core_ so that they outlive it: the store's sync thread calls OnDurable until
  // the store is closed.
  std::optional<transport::Participant> participant_;
  std::optional<transport::WaitSet> waitset_;
  std::mutex ack_mu_;
  std::map<std::string, uint64_t> pending_acks_;  // Robot -> newest durable watermark.
  std::atomic<bool> waitset_ready_{false};

  std::optional<transport::Publisher<transport::StatusMsg>> status_pub_;
  std::optional<transport::Publisher<transport::AckMsg>> ack_pub_;
  std::mutex trajectory_mu_;  // One writer at a time: the ingest and the optimiser thread.
  std::optional<transport::Publisher<transport::TrajectoryMsg>> trajectory_pub_;
  slam::TagDictionary received_tags_;          // The inquiry subscriber's; outlives it.
  std::unique_ptr<RobotLimits> robot_limits_;  // Its admission; outlives it.
  std::optional<transport::Subscriber<transport::InquiryMsg>> inquiry_sub_;
  std::optional<transport::Subscriber<transport::OdometryMsg>> odometry_sub_;

  std::unique_ptr<MapperCore> core_;
  std::unique_ptr<OptimizerLoop> optimizer_;
  std::optional<transport::Publisher<transport::TagMapEntryMsg>> tag_map_pub_;
  std::optional<transport::Publisher<transport::TagChangeMsg>> tag_change_pub_;
  std::unique_ptr<TagMapLoop> tag_map_;  // Null with --no-tags or without a detection model.

  std::atomic<bool> stop_{false};
  std::thread ingest_thread_;
  std::thread snapshot_thread_;
  std::mutex snapshot_mu_;
  std::condition_variable snapshot_wake_;
  bool snapshot_stop_ = false;
  bool stopped_ = false;

  std::atomic<uint64_t> acks_published_{0};
  std::atomic<uint64_t> trajectories_published_{0};
  std::atomic<uint64_t> status_published_{0};
  // Ingest thread only.
  std::map<std::string, std::chrono::steady_clock::time_point> reacked_;
  std::chrono::steady_clock::time_point next_status_{};
  std::chrono::steady_clock::time_point next_log_{};
  uint64_t logged_inquiries_ = 0;
  std::chrono::steady_clock::time_point logged_at_{};
  mutable std::mutex stats_mu_;  // Guards ingest_snapshot_.
  IngestCounters ingest_snapshot_;
  size_t held_snapshot_ = 0;
  // PublishStatus only (the ingest thread, or Init/Stop while it does not run).
  bool snapshot_time_known_ = false;
  uint64_t snapshots_seen_ = 0;
  double last_snapshot_unix_s_ = 0.0;

  // With --http-listen; declared last, so that the server stops before anything it reads goes.
  std::unique_ptr<LiveMap> live_map_;
  std::atomic<const MapperCore*> http_core_{nullptr};  // core_ once Init is done, for HTTP.
  std::unique_ptr<http::Server> http_;
};

}  // namespace tagfleet::mapper

#endif  // TAGFLEET_SERVICES_MAPPER_MAPPER_SERVICE_H_
