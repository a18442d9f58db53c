#ifndef TAGFLEET_SERVICES_MAPPER_MAPPER_CORE_H_
#define TAGFLEET_SERVICES_MAPPER_MAPPER_CORE_H_

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/status.h"
#include "fingerprint_db/fingerprint_store.h"
#include "services/mapper/data_dir.h"
#include "services/mapper/ingest.h"
#include "slam/core/odometry.h"
#include "slam/core/tag_dictionary.h"
#include "slam/graph/optimizer.h"
#include "slam/graph/pose_graph.h"
#include "slam/pipeline/mapping_pipeline.h"
#include "slam/tagmap/tag_map.h"
#include "transport/messages.h"
#include "transport/wire_limits.h"

namespace tagfleet::mapper {

struct CoreOptions {
  IngestSequencer::Options ingest;
  // Group commit of the store, in seconds; 0 runs no sync thread (export: nothing is written).
  double sync_interval_s = 0.010;
  // Live ingest: ApplyReady adds nodes but leaves their loop-closure detection queued for
  // DetectNext, so that the caller can publish latest poses first (MappingPipeline::
  // SetDeferDetection: the same loop closures for the same apply order). Off, ApplyReady detects
  // inline as replay and evaluate do.
  bool defer_detection = false;
  // The store's on_durable: called on its sync thread after each sync that advanced some
  // robot's watermark. Must only record or enqueue.
  std::function<void(const std::vector<db::RobotWatermark>&)> on_durable;
};

// What Open found in the store and rebuilt from it.
struct RecoverySummary {
  db::RecoveryReport store;
  size_t robots = 0;
  uint64_t inquiries = 0;
  uint64_t odometry = 0;
  size_t nodes = 0;
  size_t loop_closures = 0;
  uint64_t pipeline_errors = 0;
  double replay_seconds = 0.0;
  std::string ToString() const;
};

struct CoreStats {
  size_t robots = 0;
  size_t nodes = 0;
  size_t edges = 0;
  size_t loop_closures = 0;
  size_t frames = 0;               // Connected components among the robots' first nodes.
  uint64_t inquiries_applied = 0;  // Stored and fed live (replay not counted).
  uint64_t odometry_applied = 0;
  uint64_t store_errors = 0;  // Puts that failed: the message was not applied.
  // The store cannot write its log now (full disk, I/O error) and retries; nothing is
  // acknowledged meanwhile (docs/fingerprint-db.md, "When the disk fails").
  bool store_degraded = false;
  uint64_t store_write_failures = 0;
  uint64_t pipeline_errors = 0;  // Stored messages the pipeline refused (e.g. time going back).
  uint64_t graph_version = 0;
  size_t pending_detections = 0;  // Deferred loop-closure detections not run yet.
  size_t closures_dropped = 0;    // By the closure guard in the last final solve.
  size_t index_documents = 0;     // Fingerprints loop-closure queries are scored against.
};

// Which robots an ApplyReady call changed.
struct ApplyResult {
  size_t applied = 0;
  std::vector<std::string> robots_with_new_nodes;
};

// The mapper without DDS: the fingerprint store, the per-robot sequencer and the method pipeline,
// and everything that reads or writes them. The DDS service (mapper_service.h), `tagfleet export`
// and the benchmark drive it.
//
// Threads: Offer, ApplyReady and sequencer() belong to one ingest thread. Everything else may be
// called from any thread; one mutex guards the pipeline, held for a batch of applies, a graph
// copy or a solution write-back, never during a background solve.
class MapperCore {
 public:
  // Opens (recovers) the store in setup.store_dir(), builds the pipeline of setup.config and
  // replays every stored message into it in the order a live fleet delivers them (per robot in
  // seq order; across robots by stamp, odometry before inquiries at equal stamps), and seeds the
  // sequencer with each robot's durable watermark.
  [[nodiscard]] static StatusOr<std::unique_ptr<MapperCore>> Open(const DataDirSetup& setup,
                                                                  CoreOptions options);
  ~MapperCore();
  MapperCore(const MapperCore&) = delete;
  MapperCore& operator=(const MapperCore&) = delete;

  const RecoverySummary& recovery() const { return recovery_; }
  const DataDirSetup& setup() const { return setup_; }

  // --- Ingest thread ---
  OfferOutcome Offer(RobotMessage message) { return sequencer_.Offer(std::move(message)); }
  // Applies, for each robot in `robots`, every message that is now next in seq order: stores it
  // (PutInquiry / PutOdometry) and feeds the pipeline. Inquiry tag indices are those of
  // `source_tags` (always the same dictionary) and are translated to the store's.
  ApplyResult ApplyReady(std::span<const std::string> robots,
                         const slam::TagDictionary& source_tags);
  const IngestSequencer& sequencer() const { return sequencer_; }
  // With defer_detection: runs the oldest queued detection (the lock is held for that one only,
  // so other threads get in between) and returns how many are left.
  size_t DetectNext();
  size_t pending_detections() const { return pending_detections_.load(std::memory_order_acquire); }

  // --- Any thread ---
  std::vector<db::RobotWatermark> DurableWatermarks() const { return store_->DurableWatermarks(); }
  uint64_t DurableWatermark(std::string_view robot) const {
    return store_->DurableWatermark(robot);
  }
  [[nodiscard]] Status Sync() { return store_->Sync(); }
  [[nodiscard]] Status Snapshot() { return store_->Snapshot(); }
  db::StoreStats StoreStats() const { return store_->Stats(); }
  // Grows with every node and edge added to the graph.
  uint64_t change_counter() const { return change_counter_.load(std::memory_order_acquire); }
  uint64_t graph_version() const { return graph_version_.load(std::memory_order_acquire); }
  CoreStats Stats() const;
  std::vector<std::string> Robots() const;  // Registered in the pipeline, in id order.
  slam::PipelineStats PipelineStats() const;
  std::vector<slam::LoopClosureRecord> LoopClosures() const;

  // A background round: bring a copy up to date under the lock, solve outside, write back.
  struct GraphCopy {
    slam::PoseGraph graph;
    uint64_t change_counter = 0;
    uint64_t pipeline_generation = 0;  // Of the pipeline the copy was taken from; 0: none.
  };
  // Makes `copy` equal to the current graph. The ingest thread waits for the lock meanwhile, so
  // a copy taken from this pipeline before is caught up (PoseGraph::CatchUp: flat arrays and
  // what was added since; 0.3 ms median on 30 000 nodes where a whole copy, with an allocation
  // per node, took 4.5 ms); any other copy is replaced by a whole one.
  void UpdateCopy(GraphCopy& copy) const;
  GraphCopy CopyGraph() const {
    GraphCopy copy;
    UpdateCopy(copy);
    return copy;
  }
  slam::OptimizerOptions OptimizerOptions() const;
  // Writes `estimates` (a solution of `copy`) and chains the nodes added since the copy onto
  // them by their odometry edges; bumps the graph version. Returns false and writes nothing if
  // components merged since the copy (the solution is in frames that no longer exist) or the
  // graph is not a later state of the copy's. What only needs the copy is done before the lock
  // is taken.
  bool ApplySolution(const slam::PoseGraph& copy, std::span<const slam::Pose2> estimates);
  // End of data: with `rebuild`, first rebuilds the pipeline from the store in the replay order
  // (the order of `tagfleet evaluate`; no background estimates); then turns inquiries still
  // waiting for odometry into nodes, solves the whole graph with the configuration's init and
  // iterations (`max_seconds` if given) and writes it back. Takes the lock throughout.
  [[nodiscard]] StatusOr<slam::OptimizerSummary> FinalOptimize(std::optional<double> max_seconds,
                                                               bool rebuild = false);

  // Robot trajectories in the map frame: the latest pose (last node with the odometry since
  // chained on) and, with `with_nodes`, the newest `max_nodes` poses (one per inquiry, strictly
  // increasing stamps; `omitted_nodes` counts the older ones left out). Robots that have not
  // joined the map frame only with `own_frames`. `only`: these robots (all if empty).
  std::vector<transport::TrajectoryMsg> Trajectories(
      bool with_nodes, bool own_frames, std::span<const std::string> only = {},
      size_t max_nodes = transport::kMaxTrajectoryNodes) const;
  // Every robot's poses, one per stamp (map frame of its component), grouped by robot.
  std::vector<slam::StampedPose> EstimatedPoses() const;
  // EstimatedPoses as robot,t,x,y,theta, atomically.
  [[nodiscard]] Status WriteEstimatedCsv(const std::filesystem::path& path) const;

  // Tag positions along the current trajectories (the second mapping pass, tools/tagmap) with the
  // calibration's detection model, atomically (epc,x,y,cov_xx,cov_xy,cov_yy,n_reads,last_seen,
  // robot,modes). FailedPrecondition if the calibration has no detection model or this build has
  // no tag mapping.
  // `progress` as slam::TagMap::Recompute's.
  [[nodiscard]] Status WriteTagsCsv(
      const std::filesystem::path& path, const slam::TagMapOptions& options = {},
      const std::function<void(size_t done, size_t total)>& progress = nullptr) const;

  // What the running second mapping pass (TagMapLoop) needs since its last call: every robot in
  // the map frame with its node estimates, and its stored inquiries after the first
  // `known[robot]` (store tag indices; tag_dictionary() names them). Robots outside the map
  // frame are left out until they join it.
  struct TagMapFeed {
    struct Robot {
      std::string name;
      slam::Trajectory trajectory;               // Node estimates, strictly increasing stamps.
      std::vector<slam::Inquiry> new_inquiries;  // In seq order.
    };
    std::vector<Robot> robots;
    uint64_t graph_version = 0;  // Of the estimates.
  };
  TagMapFeed TagMapFeedSince(const std::unordered_map<std::string, size_t>& known) const;
  slam::TagDictionary tag_dictionary() const { return store_->Tags(); }

  // Syncs and closes the store. Later calls that write fail.
  [[nodiscard]] Status Close();

 private:
  MapperCore(DataDirSetup setup, CoreOptions options);
  Status Replay();
  struct ReplayCounts {
    uint64_t inquiries = 0;
    uint64_t odometry = 0;
  };
  // Feeds every stored message to pipeline_ in the replay order. pipeline_mu_ held.
  ReplayCounts FeedStoreLocked();
  // Feeds one stored message (store tag indices) to the pipeline. pipeline_mu_ held.
  void FeedPipelineLocked(const RobotMessage& message);
  bool InMapFrameLocked(uint32_t robot_id) const;
  void BumpChangeCounterLocked();
  // Applies options_.defer_detection to a new pipeline (after its replay).
  void SetDeferDetectionLocked();

  DataDirSetup setup_;
  CoreOptions options_;
  std::unique_ptr<db::FingerprintStore> store_;
  IngestSequencer sequencer_;
  RecoverySummary recovery_;
  std::vector<int64_t> tag_translation_;  // Source tag index -> store tag index, -1 unknown.

  mutable std::mutex pipeline_mu_;  // Guards everything below.
  std::unique_ptr<slam::MappingPipeline> pipeline_;
  struct LatestOdometry {
    double stamp_s = 0.0;
    slam::Pose2 pose;
  };
  std::unordered_map<std::string, LatestOdometry> latest_odometry_;
  uint64_t inquiries_applied_ = 0;
  uint64_t odometry_applied_ = 0;
  uint64_t store_errors_ = 0;
  uint64_t pipeline_errors_ = 0;
  size_t closures_dropped_ = 0;       // Guarded by pipeline_mu_.
  uint64_t pipeline_generation_ = 1;  // Bumped when pipeline_ is replaced (a rebuild).
  std::atomic<uint64_t> change_counter_{0};
  std::atomic<uint64_t> graph_version_{0};
  std::atomic<size_t> pending_detections_{0};  // pipeline_->pending_detections().
};

}  // namespace tagfleet::mapper

#endif  // TAGFLEET_SERVICES_MAPPER_MAPPER_CORE_H_
