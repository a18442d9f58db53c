#include "services/mapper/mapper_service.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <iterator>
#include <limits>
#include <random>

#include "http/server.h"
#include "io/layout_csv.h"
#include "io/text_file.h"
#include "method/site_plan_reader.h"
#include "method/tag_mapping.h"
#include "services/mapper/mapper_http.h"
#include "services/mapper/snapshot_time.h"
#include "services/mapper/trajectory_window.h"
#include "transport/status_counters.h"

namespace tagfleet::mapper {
namespace {

using Clock = std::chrono::steady_clock;

uint64_t NewIncarnation() {
  std::random_device rd;
  uint64_t v = 0;
  while (v == 0) {
    v = (static_cast<uint64_t>(rd()) << 32) ^ rd() ^
        static_cast<uint64_t>(std::chrono::system_clock::now().time_since_epoch().count());
  }
  return v;
}

double WallSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace

MapperService::MapperService(const MapperOptions& options,
                             std::shared_ptr<telemetry::NodeTelemetry> telemetry)
    : options_(options), telemetry_(std::move(telemetry)) {}

std::shared_ptr<telemetry::NodeTelemetry> MapperService::MakeTelemetry(
    const MapperOptions& options) {
  return std::make_shared<telemetry::NodeTelemetry>(options.node_name,
                                                    transport::NodeKind::kMapper);
}

StatusOr<std::unique_ptr<MapperService>> MapperService::Create(
    const MapperOptions& options, std::shared_ptr<telemetry::NodeTelemetry> telemetry) {
  TAGFLEET_RETURN_IF_ERROR(options.Validate());
  if (telemetry == nullptr) telemetry = MakeTelemetry(options);
  std::unique_ptr<MapperService> service(new MapperService(options, std::move(telemetry)));
  TAGFLEET_RETURN_IF_ERROR(service->Init());
  return service;
}

Status MapperService::Init() {
  incarnation_ = NewIncarnation();
  if (!options_.http_listen.empty()) TAGFLEET_RETURN_IF_ERROR(StartHttp());
  TAGFLEET_ASSIGN_OR_RETURN(DataDirSetup setup, PrepareDataDir(options_));
  for (const std::string& note : setup.notes) spdlog::warn("mapper: {}", note);

  StatusOr<transport::Participant> participant =
      transport::Participant::Create(transport::Domain::FromFlag(options_.dds_domain));
  if (!participant.ok()) return participant.status().WithContext("DDS participant");
  participant_.emplace(std::move(participant).value());
  TAGFLEET_ASSIGN_OR_RETURN(transport::WaitSet waitset, transport::WaitSet::Create(*participant_));
  waitset_.emplace(std::move(waitset));
  waitset_ready_ = true;

  transport::PublisherOptions pub;
  pub.partition = options_.partition;
  TAGFLEET_ASSIGN_OR_RETURN(auto status_pub,
                            transport::Publisher<transport::StatusMsg>::Create(*participant_, pub));
  status_pub_.emplace(std::move(status_pub));
  PublishStatus(transport::NodeState::kStarting);

  spdlog::info("mapper: data {}{}, incarnation {:016x}, {}", setup.dir.string(),
               setup.first_start ? " (new)" : "", incarnation_, setup.config.Describe());
  CoreOptions core_options;
  core_options.ingest.max_held_per_robot = options_.reorder_buffer;
  core_options.ingest.max_held_bytes_per_robot = options_.max_held_mib << 20;
  core_options.ingest.max_robots = options_.max_robots;
  core_options.sync_interval_s = options_.sync_interval_s;
  // A single detection can take tens of milliseconds of CPU and a batch's hundreds; every robot
  // behind them would wait that long for its latest pose. Detection runs when no input waits.
  core_options.defer_detection = true;
  core_options.on_durable = [this](const std::vector<db::RobotWatermark>& w) { OnDurable(w); };
  TAGFLEET_ASSIGN_OR_RETURN(std::unique_ptr<MapperCore> core,
                            MapperCore::Open(setup, std::move(core_options)));
  core_ = std::move(core);
  spdlog::info("mapper: {}", core_->recovery().ToString());

  TAGFLEET_ASSIGN_OR_RETURN(auto ack_pub,
                            transport::Publisher<transport::AckMsg>::Create(*participant_, pub));
  ack_pub_.emplace(std::move(ack_pub));
  TAGFLEET_ASSIGN_OR_RETURN(
      auto trajectory_pub,
      transport::Publisher<transport::TrajectoryMsg>::Create(*participant_, pub));
  trajectory_pub_.emplace(std::move(trajectory_pub));

  transport::SubscriberOptions sub;
  sub.partition = options_.partition;
  sub.known_antennas = core_->setup().config.antennas;
  sub.dictionary = &received_tags_;
  RobotLimitOptions limits = options_.robot_limits;
  limits.max_robots = options_.max_robots;
  robot_limits_ = std::make_unique<RobotLimits>(limits);
  sub.admit_inquiry = [limits = robot_limits_.get()](std::string_view robot, size_t new_tags) {
    return limits->AdmitInquiry(robot, new_tags, RobotLimits::Clock::now());
  };
  // The mapper orders and deduplicates by seq itself (ingest.h): a resend below the topic's
  // last seq may be exactly what fills a gap.
  sub.pass_backwards_seq = true;
  sub.limits = options_.limits;
  sub.limits.max_tracked_sources = static_cast<uint32_t>(options_.max_robots);
  TAGFLEET_ASSIGN_OR_RETURN(
      auto inquiry_sub, transport::Subscriber<transport::InquiryMsg>::Create(*participant_, sub));
  inquiry_sub_.emplace(std::move(inquiry_sub));
  sub.dictionary = nullptr;
  sub.admit_inquiry = nullptr;
  sub.known_antennas.clear();
  TAGFLEET_ASSIGN_OR_RETURN(
      auto odometry_sub, transport::Subscriber<transport::OdometryMsg>::Create(*participant_, sub));
  odometry_sub_.emplace(std::move(odometry_sub));
  TAGFLEET_RETURN_IF_ERROR(waitset_->Attach(inquiry_sub_->read_condition()));
  TAGFLEET_RETURN_IF_ERROR(waitset_->Attach(odometry_sub_->read_condition()));

  // Everything recovered is durable: tell every known robot's agent, with the new incarnation.
  std::map<std::string, uint64_t> acks;
  for (const db::RobotWatermark& w : core_->DurableWatermarks()) acks[w.robot] = w.seq;
  PublishAcks(acks);

  OptimizerLoopOptions loop;
  loop.period = std::chrono::round<std::chrono::milliseconds>(
      std::chrono::duration<double>(options_.optimize_period_s));
  loop.budget_s = options_.optimize_budget_s;
  loop.max_iterations = options_.optimize_iterations;
  loop.round_seconds = &telemetry_->Histogram(telemetry::histograms::kOptimizerRoundSeconds);
  optimizer_ =
      std::make_unique<OptimizerLoop>(*core_, loop, [this] { PublishTrajectories(true, {}); });

  std::shared_ptr<const slam::SitePlan> site_plan;
  if (!options_.site_plan.empty()) {
    // Without a start pose the map frame is wherever the first robot began, not the plan's.
    if (core_->setup().config.start_poses.empty())
      return FailedPreconditionError(
          "--site-plan: the plan is in the site's frame, so the map frame must be too: give "
          "--start-pose for at least one robot");
    StatusOr<slam::SitePlan> plan = method::ReadSitePlan(options_.site_plan);
    if (!plan.ok()) return plan.status().WithContext("--site-plan");
    spdlog::info("mapper: tag map with the site plan {} ({} storage areas)", options_.site_plan,
                 plan->size());
    site_plan = std::make_shared<const slam::SitePlan>(std::move(plan).value());
  }
  const slam::DetectionModel& model = core_->setup().calibration.detection_model;
  if (options_.no_tags) {
    spdlog::info("mapper: no tag map (--no-tags)");
  } else if (model.empty()) {
    spdlog::info(
        "mapper: no tag map: the calibration has no detection model (calibrate with "
        "tags.csv)");
  } else if (model.num_antennas() != static_cast<int>(core_->setup().config.antennas.size())) {
    spdlog::warn("mapper: no tag map: the detection model has {} antennas, the mapper {}",
                 model.num_antennas(), core_->setup().config.antennas.size());
  } else {
    TAGFLEET_ASSIGN_OR_RETURN(
        auto tag_map_pub,
        transport::Publisher<transport::TagMapEntryMsg>::Create(*participant_, pub));
    tag_map_pub_.emplace(std::move(tag_map_pub));
    TAGFLEET_ASSIGN_OR_RETURN(
        auto tag_change_pub,
        transport::Publisher<transport::TagChangeMsg>::Create(*participant_, pub));
    tag_change_pub_.emplace(std::move(tag_change_pub));
    TagMapLoopOptions tag_loop;
    tag_loop.period = std::chrono::duration_cast<std::chrono::milliseconds>(
        std::chrono::duration<double>(options_.tag_map_period_s));
    tag_loop.map.posterior.site_plan = site_plan;
    tag_loop.map.max_visits = slam::kLifelongMaxVisits;
    tag_loop.map.changes.enabled = options_.tag_change_passes > 0;
    if (tag_loop.map.changes.enabled)
      tag_loop.map.changes.missed_passes = options_.tag_change_passes;
    spdlog::info("mapper: tag map covariance scale {}",
                 method::DescribeCovarianceScale(tag_loop.map.posterior, model));
    tag_map_ = std::make_unique<TagMapLoop>(
        *core_, model, tag_loop,
        [this](const std::vector<transport::TagMapEntryMsg>& e) { PublishTagMap(e); },
        [this](const std::vector<transport::TagChangeMsg>& c) { return PublishTagChanges(c); });
  }
  if (live_map_) live_map_->SetGraphVersion(core_->graph_version());
  http_core_.store(core_.get(), std::memory_order_release);
  return Status::Ok();
}

Status MapperService::StartHttp() {
  live_map_ = std::make_unique<LiveMap>();
  if (!options_.site_plan.empty()) {
    // Read again for the page: the tag map's plan leaves out walls, which the page draws.
    TAGFLEET_ASSIGN_OR_RETURN(std::string text, io::ReadTextFile(options_.site_plan));
    StatusOr<std::vector<io::LayoutRect>> layout = io::ParseLayoutCsv(text, options_.site_plan);
    if (!layout.ok()) return layout.status().WithContext("--site-plan");
    live_map_->SetLayout(std::move(layout).value());
  }
  TAGFLEET_ASSIGN_OR_RETURN(
      http_, StartMapperHttp(options_, *live_map_, *telemetry_,
                             [this](std::span<const std::string> only, bool with_poses)
                                 -> std::optional<std::vector<transport::TrajectoryMsg>> {
                               const MapperCore* core = http_core_.load(std::memory_order_acquire);
                               if (core == nullptr) return std::nullopt;
                               return core->Trajectories(with_poses, options_.publish_own_frames,
                                                         only, std::numeric_limits<size_t>::max());
                             }));
  spdlog::info("mapper: live map at http://{}/", http_->bound_address().ToString());
  return Status::Ok();
}

MapperService::~MapperService() {
  // The HTTP workers read the core (the trajectories): they stop before it goes.
  if (http_) http_->Stop();
  StopThreads();
  tag_map_.reset();
  optimizer_.reset();
  core_.reset();  // Closes the store (syncing what it holds) while OnDurable's targets live.
}

void MapperService::Start() {
  stop_ = false;
  const auto now = Clock::now();
  next_status_ = now;
  next_log_ = now + std::chrono::duration_cast<Clock::duration>(
                        std::chrono::duration<double>(options_.log_period_s));
  logged_at_ = now;
  ingest_thread_ = std::thread([this] { IngestLoop(); });
  optimizer_->Start();
  if (tag_map_) tag_map_->Start();
  if (options_.snapshot_interval_s > 0.0)
    snapshot_thread_ = std::thread([this] { SnapshotLoop(); });
}

void MapperService::RequestStop() {
  stop_ = true;
  if (waitset_ready_) (void)waitset_->Wake();
}

void MapperService::StopThreads() {
  RequestStop();
  if (ingest_thread_.joinable()) ingest_thread_.join();
  {
    std::lock_guard<std::mutex> lock(snapshot_mu_);
    snapshot_stop_ = true;
  }
  snapshot_wake_.notify_all();
  if (snapshot_thread_.joinable()) snapshot_thread_.join();
  if (optimizer_) optimizer_->Stop();
  if (tag_map_) tag_map_->Stop();
}

Status MapperService::Stop(bool final_outputs) {
  if (stopped_) return Status::Ok();
  stopped_ = true;
  RequestStop();
  if (ingest_thread_.joinable()) ingest_thread_.join();
  PublishStatus(transport::NodeState::kStopping);
  Status result = core_->Sync();
  if (!result.ok()) spdlog::error("mapper: final sync failed: {}", result.ToString());
  PublishPendingAcks();
  StopThreads();
  if (final_outputs) {
    const auto start = Clock::now();
    StatusOr<slam::OptimizerSummary> summary = core_->FinalOptimize(
        options_.final_budget_s > 0.0 ? std::optional<double>(options_.final_budget_s)
                                      : std::nullopt,
        options_.final_rebuild);
    if (!summary.ok()) {
      spdlog::error("mapper: final optimisation: {}", summary.status().ToString());
      if (result.ok()) result = summary.status();
    } else {
      spdlog::info("mapper: final optimisation: {} iterations, chi2 {:.6g} -> {:.6g}, {:.2f} s",
                   summary->iterations, summary->initial_chi2, summary->final_chi2,
                   std::chrono::duration<double>(Clock::now() - start).count());
      PublishTrajectories(true, {});
      PublishStatus(transport::NodeState::kStopping);  // With the final solve's counters.
    }
    const Status written = core_->WriteEstimatedCsv(core_->setup().estimated_csv());
    if (!written.ok()) {
      spdlog::error("mapper: writing {}: {}", core_->setup().estimated_csv().string(),
                    written.ToString());
      if (result.ok()) result = written;
    } else {
      spdlog::info("mapper: wrote {}", core_->setup().estimated_csv().string());
    }
    // The running tag map brought up to the final trajectories: the entries the inventory
    // holds and tags_estimated.csv are the same estimates.
    const auto tags_path = core_->setup().dir / kTagsEstimatedFile;
    if (tag_map_) {
      const auto tags_start = Clock::now();
      const size_t updated = tag_map_->RunRound();
      const TagMapLoopStats ts = tag_map_->stats();
      spdlog::info("mapper: final tag map: {} tags, {} updated in {:.2f} s", ts.tags, updated,
                   std::chrono::duration<double>(Clock::now() - tags_start).count());
      if (const Status tags = tag_map_->WriteCsv(tags_path); tags.ok()) {
        spdlog::info("mapper: wrote {}", tags_path.string());
      } else {
        spdlog::error("mapper: writing {}: {}", tags_path.string(), tags.ToString());
        if (result.ok()) result = tags;
      }
    } else {
      spdlog::info("mapper: no {}", kTagsEstimatedFile);
    }
  }
  const Status closed = core_->Close();
  if (!closed.ok() && result.ok()) result = closed;
  LogProgress();
  return result;
}

void MapperService::OnDurable(const std::vector<db::RobotWatermark>& advanced) {
  {
    std::lock_guard<std::mutex> lock(ack_mu_);
    for (const db::RobotWatermark& w : advanced) {
      uint64_t& v = pending_acks_[w.robot];
      v = std::max(v, w.seq);
    }
  }
  if (waitset_ready_) (void)waitset_->Wake();
}

void MapperService::PublishAcks(const std::map<std::string, uint64_t>& acks) {
  for (const auto& [robot, w] : acks) {
    // One seq space per robot: both watermarks are the same durable prefix (docs/mapper.md).
    transport::AckMsg ack{robot, incarnation_, w, w};
    const Status s = ack_pub_->Write(ack);
    if (!s.ok()) {
      spdlog::warn("mapper: ack of {} at {}: {}", robot, w, s.ToString());
      continue;
    }
    acks_published_.fetch_add(1, std::memory_order_relaxed);
  }
}

void MapperService::PublishPendingAcks() {
  std::map<std::string, uint64_t> acks;
  {
    std::lock_guard<std::mutex> lock(ack_mu_);
    acks.swap(pending_acks_);
  }
  if (!acks.empty()) PublishAcks(acks);
}

void MapperService::PublishTrajectories(bool with_nodes, std::span<const std::string> only) {
  if (!with_nodes && only.empty()) return;
  auto publish = [&](const std::vector<transport::TrajectoryMsg>& msgs) {
    for (const transport::TrajectoryMsg& m : msgs) {
      // Per sample, so that the ingest thread's latest poses slip in between a round's full
      // trajectories.
      std::lock_guard<std::mutex> lock(trajectory_mu_);
      const Status s = trajectory_pub_->Write(m);
      if (!s.ok()) {
        spdlog::warn("mapper: trajectory of {}: {}", m.robot, s.ToString());
        continue;
      }
      trajectories_published_.fetch_add(1, std::memory_order_relaxed);
    }
  };
  if (!with_nodes) {
    const std::vector<transport::TrajectoryMsg> latest =
        core_->Trajectories(false, options_.publish_own_frames, only);
    publish(latest);
    if (live_map_) live_map_->UpdateRobots(latest);
    return;
  }
  // Robot by robot: the core's lock is held for one robot's poses at a time. The topic gets the
  // newest --trajectory-nodes poses; the live map, in process, draws whole trajectories.
  std::vector<transport::TrajectoryMsg> all;
  const std::vector<std::string> robots = core_->Robots();
  const size_t window = options_.trajectory_nodes;
  for (const std::string& robot : robots) {
    std::vector<transport::TrajectoryMsg> msgs = core_->Trajectories(
        true, options_.publish_own_frames, std::span<const std::string>(&robot, 1),
        live_map_ ? transport::kMaxTrajectoryNodes : window);
    if (!live_map_) {
      publish(msgs);
      continue;
    }
    std::vector<transport::TrajectoryMsg> windows = msgs;
    for (transport::TrajectoryMsg& m : windows) KeepNewestNodes(m, window);
    publish(windows);
    std::move(msgs.begin(), msgs.end(), std::back_inserter(all));
  }
  if (!live_map_) return;
  live_map_->UpdateRobots(all);
  live_map_->SetGraphVersion(core_->graph_version());
  const std::vector<slam::LoopClosureRecord> closures = core_->LoopClosures();
  live_map_->SetLoopClosures(
      LoopClosureSegments(closures, core_->Robots(), all, live_map_->options().max_loop_closures),
      closures.size());
}

void MapperService::PublishTagMap(const std::vector<transport::TagMapEntryMsg>& entries) {
  if (live_map_) live_map_->UpdateTags(entries);
  for (const transport::TagMapEntryMsg& e : entries) {
    const Status s = tag_map_pub_->Write(e);
    if (!s.ok()) spdlog::warn("mapper: tag map entry {}: {}", e.epc.ToString(), s.ToString());
  }
}

size_t MapperService::PublishTagChanges(const std::vector<transport::TagChangeMsg>& changes) {
  for (size_t i = 0; i < changes.size(); ++i) {
    if (const Status s = tag_change_pub_->Write(changes[i]); !s.ok()) {
      spdlog::warn("mapper: tag change {} ({} {}): {}; retried next round", changes[i].seq,
                   slam::TagChangeKindName(changes[i].kind), changes[i].epc.ToString(),
                   s.ToString());
      return i;
    }
  }
  return changes.size();
}

MapperServiceStats MapperService::Stats() const {
  MapperServiceStats s;
  s.incarnation = incarnation_;
  if (inquiry_sub_ && odometry_sub_) {
    s.inquiries_received = inquiry_sub_->accepted();
    s.odometry_received = odometry_sub_->accepted();
    s.passed_backwards = inquiry_sub_->passed_backwards() + odometry_sub_->passed_backwards();
    for (size_t r = 0; r < transport::kNumRejectReasons; ++r) {
      const auto reason = static_cast<transport::RejectReason>(r);
      s.rejected[r] =
          inquiry_sub_->rejects().count(reason) + odometry_sub_->rejects().count(reason);
      s.rejected_total += s.rejected[r];
    }
  }
  {
    std::lock_guard<std::mutex> lock(stats_mu_);
    s.ingest = ingest_snapshot_;
    if (robot_limits_) s.limits = robot_limits_->counters();
    s.held_now = held_snapshot_;
  }
  s.core = core_->Stats();
  s.store = core_->StoreStats();
  if (optimizer_) s.optimizer = optimizer_->stats();
  if (tag_map_) s.tag_map = tag_map_->stats();
  s.acks_published = acks_published_.load();
  s.trajectories_published = trajectories_published_.load();
  s.status_published = status_published_.load();
  return s;
}

void MapperService::PublishStatus(transport::NodeState state) {
  transport::StatusMsg msg;
  msg.node = options_.node_name;
  msg.kind = transport::NodeKind::kMapper;
  msg.stamp_s = WallSeconds();
  if (core_) {
    const MapperServiceStats s = Stats();
    if (state == transport::NodeState::kRunning && s.core.store_degraded)
      state = transport::NodeState::kDegraded;
    msg.detail =
        fmt::format("robots {}, nodes {}, closures {}, frames {}, graph v{}", s.core.robots,
                    s.core.nodes, s.core.loop_closures, s.core.frames, s.core.graph_version);
    using namespace transport;
    AddCounter(msg, counters::kInquiriesReceived, s.inquiries_received);
    AddCounter(msg, counters::kOdometryReceived, s.odometry_received);
    AddCounter(msg, counters::kInquiriesApplied, s.core.inquiries_applied);
    AddCounter(msg, counters::kOdometryApplied, s.core.odometry_applied);
    AddCounter(msg, counters::kDuplicates, s.ingest.duplicates);
    AddCounter(msg, counters::kHeld, s.ingest.held);
    AddCounter(msg, counters::kReordered, s.ingest.reordered);
    AddCounter(msg, counters::kHeldNow, s.held_now);
    AddCounter(msg, counters::kDroppedBufferFull, s.ingest.dropped_full);
    AddCounter(msg, counters::kDroppedRobotLimit, s.ingest.robot_limit);
    AddCounter(msg, counters::kDroppedHeldBytes, s.ingest.dropped_held_bytes);
    AddCounter(msg, counters::kLimitedNewTags, s.limits.limited_new_tags);
    AddCounter(msg, counters::kLimitedInquiryRate, s.limits.limited_inquiry_rate);
    AddCounter(msg, counters::kPassedBackwards, s.passed_backwards);
    for (size_t r = 0; r < kNumRejectReasons; ++r)
      msg.counters.emplace_back(RejectedCounterName(static_cast<RejectReason>(r)), s.rejected[r]);
    AddCounter(msg, counters::kRejectedTotal, s.rejected_total);
    AddCounter(msg, counters::kStoreErrors, s.core.store_errors);
    AddCounter(msg, counters::kStoreDegraded, s.core.store_degraded ? 1 : 0);
    AddCounter(msg, counters::kStoreWriteFailures, s.core.store_write_failures);
    AddCounter(msg, counters::kPipelineErrors, s.core.pipeline_errors);
    AddCounter(msg, counters::kRobots, s.core.robots);
    AddCounter(msg, counters::kNodes, s.core.nodes);
    AddCounter(msg, counters::kLoopClosures, s.core.loop_closures);
    AddCounter(msg, counters::kClosuresInconsistent, s.optimizer.inconsistent_closures);
    AddCounter(msg, counters::kClosuresDropped, s.core.closures_dropped);
    AddCounter(msg, counters::kFrames, s.core.frames);
    AddCounter(msg, counters::kGraphVersion, s.core.graph_version);
    AddCounter(msg, counters::kOptimizerRounds, s.optimizer.rounds);
    AddCounter(msg, counters::kOptimizerDiscarded, s.optimizer.discarded);
    AddCounter(msg, counters::kAcksPublished, s.acks_published);
    AddCounter(msg, counters::kTrajectoriesPublished, s.trajectories_published);
    AddCounter(msg, counters::kTagMapRounds, s.tag_map.rounds);
    AddCounter(msg, counters::kTagsMapped, s.tag_map.tags);
    AddCounter(msg, counters::kTagEntriesPublished, s.tag_map.entries_published);
    AddCounter(msg, counters::kTagChangesPublished, s.tag_map.changes_published);
    AddCounter(msg, counters::kTagMapInquiries, s.tag_map.inquiries);
    AddCounter(msg, counters::kTagMapVersion, s.tag_map.map_version);
    AddCounter(msg, counters::kPendingDetections, s.core.pending_detections);
    AddCounter(msg, counters::kIndexDocuments, s.core.index_documents);
    AddCounter(msg, counters::kStoreTags, s.store.tags);
    AddCounter(msg, counters::kStoreInquiries, s.store.inquiries);
    AddCounter(msg, counters::kStoreOdometry, s.store.odometry);
    AddCounter(msg, counters::kStoreCombined, s.store.combined);
    AddCounter(msg, counters::kStoreMemoryBytes, s.store.memory.total());
    AddCounter(msg, counters::kWalBytesWritten, s.store.wal_bytes_written);
    AddCounter(msg, counters::kStoreSyncs, s.store.syncs);
    AddCounter(msg, counters::kSnapshots, s.store.snapshots);
    // The directory is read only when the store took a snapshot since the last look.
    if (!snapshot_time_known_ || s.store.snapshots != snapshots_seen_) {
      last_snapshot_unix_s_ = NewestSnapshotUnixSeconds(core_->setup().store_dir());
      snapshots_seen_ = s.store.snapshots;
      snapshot_time_known_ = true;
    }
    if (last_snapshot_unix_s_ > 0.0) {
      AddCounter(msg, counters::kSnapshotAgeS,
                 static_cast<uint64_t>(std::max(0.0, msg.stamp_s - last_snapshot_unix_s_)));
    }
  }
  msg.state = state;
  // Before the DDS write, so that /healthz and /readyz follow the state even if DDS refuses it.
  telemetry_->Publish(msg);
  const Status st = status_pub_->Write(msg);
  if (!st.ok()) {
    spdlog::warn("mapper: status: {}", st.ToString());
    return;
  }
  status_published_.fetch_add(1, std::memory_order_relaxed);
}

void MapperService::LogProgress() {
  const MapperServiceStats s = Stats();
  const auto now = Clock::now();
  const double dt = std::chrono::duration<double>(now - logged_at_).count();
  const double rate =
      dt > 0 ? static_cast<double>(s.core.inquiries_applied - logged_inquiries_) / dt : 0.0;
  logged_inquiries_ = s.core.inquiries_applied;
  logged_at_ = now;
  spdlog::info(
      "mapper: robots {}, inquiries {} ({:.0f}/s), odometry {}, nodes {}, closures {}, frames {}, "
      "graph v{} (last round {:.3f} s on {} nodes), held {}, duplicates {}, rejected {}, "
      "acks {}",
      s.core.robots, s.core.inquiries_applied, rate, s.core.odometry_applied, s.core.nodes,
      s.core.loop_closures, s.core.frames, s.core.graph_version, s.optimizer.last_round_s,
      s.optimizer.last_nodes, s.held_now, s.ingest.duplicates, s.rejected_total, s.acks_published);
}

void MapperService::IngestLoop() {
  std::vector<RobotMessage> batch;
  std::set<std::string> duplicate_robots;
  std::set<std::string> new_nodes;
  // The last detection slice stopped because input or a wake was waiting (a Wait consumed it).
  bool input_waiting = false;
  while (!stop_.load()) {
    const auto now = Clock::now();
    auto timeout = std::chrono::duration_cast<std::chrono::milliseconds>(next_status_ - now);
    timeout = std::clamp(timeout, std::chrono::milliseconds(0), std::chrono::milliseconds(50));
    if (input_waiting || core_->pending_detections() > 0) timeout = std::chrono::milliseconds(0);
    StatusOr<bool> woke = waitset_->Wait(timeout);
    if (!woke.ok()) {
      spdlog::error("mapper: waitset: {}", woke.status().ToString());
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (stop_.load()) break;
    batch.clear();
    duplicate_robots.clear();
    new_nodes.clear();
    // Odometry first: at each time step a robot publishes odometry before the inquiry.
    StatusOr<std::vector<transport::OdometryMsg>> odometry = odometry_sub_->Take(512);
    if (odometry.ok()) {
      for (transport::OdometryMsg& o : *odometry)
        batch.push_back(
            RobotMessage{o.seq, slam::OdometrySample{std::move(o.robot), o.stamp_s, o.pose}});
    } else {
      spdlog::error("mapper: taking odometry: {}", odometry.status().ToString());
    }
    StatusOr<std::vector<transport::InquiryMsg>> inquiries = inquiry_sub_->Take(512);
    if (inquiries.ok()) {
      for (transport::InquiryMsg& q : *inquiries)
        batch.push_back(RobotMessage{q.seq, std::move(q.inquiry)});
    } else {
      spdlog::error("mapper: taking inquiries: {}", inquiries.status().ToString());
    }
    // Per robot in seq order, so that what this batch itself fills is applied, not held.
    std::stable_sort(batch.begin(), batch.end(), [](const RobotMessage& a, const RobotMessage& b) {
      return a.robot() != b.robot() ? a.robot() < b.robot() : a.seq < b.seq;
    });
    // A robot's corrected latest pose goes out as soon as its part of the batch is applied (its
    // detections wait for DetectUntilInput below; a detection can only move the robot's frame
    // into another's, which the next sample carries).
    auto publish_new = [&] {
      if (new_nodes.empty()) return;
      const std::vector<std::string> robots(new_nodes.begin(), new_nodes.end());
      PublishTrajectories(false, robots);
      new_nodes.clear();
    };
    for (size_t i = 0; i < batch.size(); ++i) {
      RobotMessage& m = batch[i];
      const std::string robot = m.robot();
      const OfferOutcome outcome = core_->Offer(std::move(m));
      if (outcome == OfferOutcome::kReady) {
        const ApplyResult applied =
            core_->ApplyReady(std::span<const std::string>(&robot, 1), received_tags_);
        for (const std::string& r : applied.robots_with_new_nodes) new_nodes.insert(r);
      } else if (outcome == OfferOutcome::kDuplicate) {
        duplicate_robots.insert(robot);
      }
      if (i + 1 == batch.size() || batch[i + 1].robot() != robot) publish_new();
    }
    {
      std::lock_guard<std::mutex> lock(stats_mu_);
      ingest_snapshot_ = core_->sequencer().counters();
      held_snapshot_ = core_->sequencer().total_held();
    }
    PublishPendingAcks();
    // A resend of what is stored already: the agent may have missed the ack, so repeat it (at
    // most once a second per robot).
    if (!duplicate_robots.empty()) {
      std::map<std::string, uint64_t> reacks;
      const auto t = Clock::now();
      for (const std::string& robot : duplicate_robots) {
        auto [it, fresh] = reacked_.try_emplace(robot, t);
        if (!fresh && t - it->second < std::chrono::seconds(1)) continue;
        it->second = t;
        if (const uint64_t w = core_->DurableWatermark(robot); w > 0) reacks[robot] = w;
      }
      PublishAcks(reacks);
    }
    const auto t = Clock::now();
    if (t >= next_status_) {
      PublishStatus(transport::NodeState::kRunning);
      next_status_ = t + std::chrono::duration_cast<Clock::duration>(
                             std::chrono::duration<double>(options_.status_period_s));
    }
    if (t >= next_log_) {
      LogProgress();
      next_log_ = t + std::chrono::duration_cast<Clock::duration>(
                          std::chrono::duration<double>(options_.log_period_s));
    }
    // Short slices, so that the status heartbeat and the log above keep their periods while a
    // backlog of detections is worked off.
    input_waiting = DetectUntilInput(std::chrono::milliseconds(10));
  }
}

bool MapperService::DetectUntilInput(std::chrono::milliseconds slice) {
  const auto end = Clock::now() + slice;
  telemetry::LatencyHistogram& detection =
      telemetry_->Histogram(telemetry::histograms::kDetectionSeconds);
  while (core_->pending_detections() > 0 && !stop_.load()) {
    const auto start = Clock::now();
    (void)core_->DetectNext();
    detection.ObserveSince(start);
    // A zero wait only checks the attached conditions and the wake guard.
    const StatusOr<bool> woke = waitset_->Wait(std::chrono::milliseconds(0));
    if (woke.ok() && *woke) return true;
    if (Clock::now() >= end) return false;
  }
  return false;
}

void MapperService::SnapshotLoop() {
  const auto interval = std::chrono::duration_cast<std::chrono::milliseconds>(
      std::chrono::duration<double>(options_.snapshot_interval_s));
  while (true) {
    {
      std::unique_lock<std::mutex> lock(snapshot_mu_);
      if (snapshot_wake_.wait_for(lock, interval, [this] { return snapshot_stop_; })) return;
    }
    const auto start = Clock::now();
    const Status s = core_->Snapshot();
    if (!s.ok()) {
      spdlog::error("mapper: snapshot: {}", s.ToString());
    } else {
      spdlog::info("mapper: snapshot written in {:.2f} s",
                   std::chrono::duration<double>(Clock::now() - start).count());
    }
  }
}

}  // namespace tagfleet::mapper
