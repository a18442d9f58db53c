#include "services/mapper/mapper_core.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <queue>
#include <set>
#include <unordered_set>

#include "io/pose_csv.h"
#include "io/tag_map_csv.h"
#include "method/evaluation.h"
#include "method/tag_mapping.h"
#include "transport/rate_limited_log.h"

namespace tagfleet::mapper {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

transport::RateLimitedLog& ErrorLog() {
  static transport::RateLimitedLog log(std::chrono::seconds(1));
  return log;
}

}  // namespace

std::string RecoverySummary::ToString() const {
  std::string s = fmt::format(
      "recovered {} robots, {} inquiries, {} odometry samples in {:.2f} s (store {:.2f} s: "
      "snapshot {} with {} entries, {} WAL segments, {} records{}); rebuilt {} nodes, {} loop "
      "closures",
      robots, inquiries, odometry, replay_seconds + store.seconds, store.seconds,
      store.snapshot_number, store.snapshot_entries, store.segments_replayed,
      store.records_replayed,
      store.torn_tail_cut
          ? fmt::format(", torn tail of {} cut at {}", store.torn_tail_file, store.torn_tail_offset)
          : std::string(),
      nodes, loop_closures);
  if (pipeline_errors > 0)
    s += fmt::format(", {} stored messages refused by the pipeline", pipeline_errors);
  return s;
}

MapperCore::MapperCore(DataDirSetup setup, CoreOptions options)
    : setup_(std::move(setup)), options_(std::move(options)), sequencer_(options_.ingest) {}

MapperCore::~MapperCore() {
  if (store_) {
    const Status s = store_->Close();
    if (!s.ok()) spdlog::error("mapper: closing the store: {}", s.ToString());
  }
}

Status MapperCore::Close() {
  if (!store_) return Status::Ok();
  return store_->Close();
}

StatusOr<std::unique_ptr<MapperCore>> MapperCore::Open(const DataDirSetup& setup,
                                                       CoreOptions options) {
  std::unique_ptr<MapperCore> core(new MapperCore(setup, std::move(options)));
  db::StoreOptions store_options;
  store_options.sync_interval_s = core->options_.sync_interval_s;
  store_options.on_durable = core->options_.on_durable;
  auto store = db::FingerprintStore::Open(setup.store_dir().string(), std::move(store_options));
  if (!store.ok()) return store.status().WithContext("opening the store");
  core->store_ = std::move(store).value();
  const size_t stored_antennas = core->store_->num_antennas();
  if (stored_antennas != 0 && stored_antennas != setup.config.antennas.size())
    return FailedPreconditionError(
        fmt::format("the store in {} holds fingerprints with {} antennas, but {} are configured",
                    setup.store_dir().string(), stored_antennas, setup.config.antennas.size()));
  TAGFLEET_ASSIGN_OR_RETURN(auto pipeline, MakePipeline(setup.config, setup.calibration));
  core->pipeline_ = std::move(pipeline);
  TAGFLEET_RETURN_IF_ERROR(core->Replay());
  return core;
}

Status MapperCore::Replay() {
  const auto start = std::chrono::steady_clock::now();
  recovery_.store = store_->recovery_report();
  {
    std::lock_guard<std::mutex> lock(pipeline_mu_);
    const ReplayCounts counts = FeedStoreLocked();
    recovery_.inquiries = counts.inquiries;
    recovery_.odometry = counts.odometry;
    recovery_.pipeline_errors = pipeline_errors_;
    recovery_.nodes = pipeline_->graph().num_nodes();
    recovery_.loop_closures = pipeline_->loop_closures().size();
    SetDeferDetectionLocked();
  }
  const std::vector<std::string> names = store_->Robots();
  for (const std::string& name : names) sequencer_.Seed(name, store_->DurableWatermark(name));
  recovery_.robots = names.size();
  recovery_.replay_seconds = SecondsSince(start);
  return Status::Ok();
}

MapperCore::ReplayCounts MapperCore::FeedStoreLocked() {
  ReplayCounts counts;
  // Per robot, its messages in seq order (odometry and inquiries share one seq space).
  struct Robot {
    std::vector<RobotMessage> messages;
    size_t next = 0;
  };
  const std::vector<std::string> names = store_->Robots();
  std::vector<Robot> robots(names.size());
  for (size_t r = 0; r < names.size(); ++r) {
    std::vector<RobotMessage>& m = robots[r].messages;
    store_->VisitOdometry(names[r], [&](uint64_t seq, const slam::OdometrySample& s) {
      m.push_back({seq, s});
    });
    store_->VisitInquiries(names[r], [&](uint64_t seq, const slam::Inquiry& q) {
      m.push_back({seq, q});
    });
    std::sort(m.begin(), m.end(),
              [](const RobotMessage& a, const RobotMessage& b) { return a.seq < b.seq; });
    for (const RobotMessage& msg : m) (msg.is_inquiry() ? counts.inquiries : counts.odometry)++;
  }
  // Across robots: by stamp, odometry first at equal stamps, then store robot order: the order
  // of method::FeedDataset, i.e. of `tagfleet evaluate`. Within a robot strictly by seq.
  using Key = std::tuple<double, int, size_t>;
  std::priority_queue<Key, std::vector<Key>, std::greater<>> heads;
  auto push = [&](size_t r) {
    const Robot& robot = robots[r];
    if (robot.next < robot.messages.size()) {
      const RobotMessage& m = robot.messages[robot.next];
      heads.emplace(m.stamp_s(), m.is_inquiry() ? 1 : 0, r);
    }
  };
  for (size_t r = 0; r < robots.size(); ++r) push(r);
  while (!heads.empty()) {
    const size_t r = std::get<2>(heads.top());
    heads.pop();
    FeedPipelineLocked(robots[r].messages[robots[r].next]);
    ++robots[r].next;
    push(r);
  }
  return counts;
}

void MapperCore::FeedPipelineLocked(const RobotMessage& m) {
  Status s;
  if (m.is_inquiry()) {
    s = pipeline_->AddInquiry(std::get<slam::Inquiry>(m.body));
  } else {
    const auto& o = std::get<slam::OdometrySample>(m.body);
    s = pipeline_->AddOdometry(o.robot, o.stamp_s, o.pose);
    if (s.ok()) {
      LatestOdometry& latest = latest_odometry_[o.robot];
      latest.stamp_s = o.stamp_s;
      latest.pose = o.pose;
    }
  }
  if (!s.ok()) {
    ++pipeline_errors_;
    ErrorLog().Log(1, spdlog::level::warn, "mapper: {} seq {} of robot {} not mapped: {}",
                   m.is_inquiry() ? "inquiry" : "odometry", m.seq, m.robot(), s.message());
  }
  BumpChangeCounterLocked();
}

void MapperCore::BumpChangeCounterLocked() {
  const slam::PoseGraph& g = pipeline_->graph();
  change_counter_.store(g.num_nodes() + g.num_edges(), std::memory_order_release);
  pending_detections_.store(pipeline_->pending_detections(), std::memory_order_release);
}

void MapperCore::SetDeferDetectionLocked() {
  // Turning deferral on leaves nothing to run; a replayed pipeline has detected everything.
  (void)pipeline_->SetDeferDetection(options_.defer_detection);
}

size_t MapperCore::DetectNext() {
  std::lock_guard<std::mutex> lock(pipeline_mu_);
  const Status s = pipeline_->DetectNext();
  if (!s.ok()) {
    ++pipeline_errors_;
    ErrorLog().Log(1, spdlog::level::warn, "mapper: loop-closure detection: {}", s.message());
  }
  BumpChangeCounterLocked();
  return pipeline_->pending_detections();
}

ApplyResult MapperCore::ApplyReady(std::span<const std::string> robots,
                                   const slam::TagDictionary& source_tags) {
  ApplyResult result;
  std::lock_guard<std::mutex> lock(pipeline_mu_);
  for (const std::string& robot : robots) {
    const std::optional<uint32_t> id_before = pipeline_->RobotIndex(robot);
    const size_t nodes_before =
        id_before ? pipeline_->history().nodes(*id_before).size() : size_t{0};
    while (const RobotMessage* next = sequencer_.Next(robot)) {
      StatusOr<db::PutOutcome> put = db::PutOutcome::kDuplicate;
      RobotMessage stored{next->seq, slam::OdometrySample{}};
      if (next->is_inquiry()) {
        slam::Inquiry inquiry = std::get<slam::Inquiry>(next->body);
        Status translated = Status::Ok();
        for (slam::SparseCounts& counts : inquiry.fingerprint.antennas) {
          for (slam::TagCount& c : counts) {
            if (c.tag >= tag_translation_.size()) tag_translation_.resize(c.tag + 1, -1);
            int64_t& t = tag_translation_[c.tag];
            if (t < 0) {
              StatusOr<slam::TagIndex> interned = store_->InternTag(source_tags.epc(c.tag));
              if (!interned.ok()) {
                translated = interned.status();
                break;
              }
              t = *interned;
            }
            c.tag = static_cast<slam::TagIndex>(t);
          }
          if (!translated.ok()) break;
          slam::Canonicalize(counts);
        }
        put = translated.ok() ? store_->PutInquiry(next->seq, inquiry)
                              : StatusOr<db::PutOutcome>(translated);
        stored.body = std::move(inquiry);
      } else {
        put = store_->PutOdometry(next->seq, std::get<slam::OdometrySample>(next->body));
        stored.body = std::get<slam::OdometrySample>(next->body);
      }
      if (!put.ok()) {
        // Not stored, so not applied: the robot waits here (its ack does not advance) and the
        // agent resends. A store waiting for its disk refuses puts once its pending bound is full
        // and accepts them again by itself when the log can be written.
        ++store_errors_;
        ErrorLog().Log(2, spdlog::level::err, "mapper: storing seq {} of robot {} failed: {}",
                       next->seq, robot, put.status().ToString());
        break;
      }
      if (*put == db::PutOutcome::kInserted) {
        FeedPipelineLocked(stored);
        (stored.is_inquiry() ? inquiries_applied_ : odometry_applied_)++;
      }
      // kDuplicate: stored before a restart beyond a gap, and replayed from there.
      sequencer_.Advance(robot);
      ++result.applied;
    }
    const std::optional<uint32_t> id = pipeline_->RobotIndex(robot);
    if (id && pipeline_->history().nodes(*id).size() > nodes_before)
      result.robots_with_new_nodes.push_back(robot);
  }
  return result;
}

CoreStats MapperCore::Stats() const {
  std::lock_guard<std::mutex> lock(pipeline_mu_);
  CoreStats s;
  const slam::PoseGraph& g = pipeline_->graph();
  s.nodes = g.num_nodes();
  s.edges = g.num_edges();
  s.loop_closures = pipeline_->loop_closures().size();
  std::set<size_t> frames;
  for (uint32_t id = 0; id < pipeline_->robots().size(); ++id) {
    if (pipeline_->history().nodes(id).empty()) continue;
    ++s.robots;
    if (auto n = g.FindNode({id, 0})) frames.insert(g.ComponentOf(*n));
  }
  s.frames = frames.size();
  s.inquiries_applied = inquiries_applied_;
  s.odometry_applied = odometry_applied_;
  s.store_errors = store_errors_;
  const db::StoreHealth health = store_->Health();
  s.store_degraded = health.degraded;
  s.store_write_failures = health.write_failures;
  s.pipeline_errors = pipeline_errors_;
  s.graph_version = graph_version();
  s.pending_detections = pipeline_->pending_detections();
  s.closures_dropped = closures_dropped_;
  s.index_documents = pipeline_->history().candidate_documents();
  return s;
}

std::vector<std::string> MapperCore::Robots() const {
  std::lock_guard<std::mutex> lock(pipeline_mu_);
  return pipeline_->robots();
}

slam::PipelineStats MapperCore::PipelineStats() const {
  std::lock_guard<std::mutex> lock(pipeline_mu_);
  return pipeline_->stats();
}

std::vector<slam::LoopClosureRecord> MapperCore::LoopClosures() const {
  std::lock_guard<std::mutex> lock(pipeline_mu_);
  return pipeline_->loop_closures();
}

void MapperCore::UpdateCopy(GraphCopy& copy) const {
  // Outside the lock: room for more than what a round adds. Growing the arrays during the
  // catch-up reallocated them under the lock, onto fresh pages (measured: catch-ups of up to
  // 23 ms CPU on 30 000 nodes, against 0.3 ms usually).
  copy.graph.ReserveHeadroom(std::max<size_t>(4096, copy.graph.num_nodes() / 2),
                             std::max<size_t>(8192, copy.graph.num_edges() / 2));
  std::lock_guard<std::mutex> lock(pipeline_mu_);
  if (copy.pipeline_generation != pipeline_generation_ || !copy.graph.CatchUp(pipeline_->graph()))
    copy.graph = pipeline_->graph();
  copy.pipeline_generation = pipeline_generation_;
  copy.change_counter = change_counter();
}

slam::OptimizerOptions MapperCore::OptimizerOptions() const {
  std::lock_guard<std::mutex> lock(pipeline_mu_);
  return pipeline_->options().optimizer;
}

bool MapperCore::ApplySolution(const slam::PoseGraph& copy,
                               std::span<const slam::Pose2> estimates) {
  const size_t solved = std::min(copy.num_nodes(), estimates.size());
  // One node per component of the copy among the solved nodes. Edges are only added, so each
  // of the copy's components lies within one component of today's graph, and two of them are
  // one now exactly when their roots are: the merge check under the lock is per component,
  // not per node.
  std::vector<size_t> copy_roots;
  {
    std::vector<bool> seen(copy.num_nodes(), false);
    for (size_t i = 0; i < solved; ++i) {
      const size_t root = copy.ComponentOf(i);
      if (!seen[root]) {
        seen[root] = true;
        copy_roots.push_back(root);
      }
    }
  }
  std::vector<slam::Pose2> all;
  // Room for the nodes added during the solve, so that the lock is not held for a reallocation.
  all.reserve(solved + solved / 8 + 4096);
  all.assign(estimates.begin(), estimates.begin() + static_cast<std::ptrdiff_t>(solved));

  std::lock_guard<std::mutex> lock(pipeline_mu_);
  const slam::PoseGraph& g = pipeline_->graph();
  if (g.num_nodes() < copy.num_nodes()) return false;  // Not a later state of the copy's graph.
  // Two components of the copy that are one now: the merge moved one of them rigidly, so the
  // solution's poses of it are in a frame that no longer exists.
  std::unordered_set<size_t> now_roots;
  for (const size_t root : copy_roots)
    if (!now_roots.insert(g.ComponentOf(root)).second) return false;
  all.resize(g.num_nodes());
  // Nodes added since the copy continue from their (now corrected) predecessors; a robot's
  // first node (no predecessor) keeps its estimate.
  for (size_t i = solved; i < all.size(); ++i) {
    all[i] = g.node(i).estimate;
    for (const size_t e : g.EdgesOf(i)) {
      const slam::GraphEdge& edge = g.edges()[e];
      if (edge.kind == slam::EdgeKind::kOdometry && edge.to == i && edge.from < i) {
        all[i] = all[edge.from] * edge.measurement;
        break;
      }
    }
  }
  pipeline_->ApplySolution(all);
  graph_version_.fetch_add(1, std::memory_order_acq_rel);
  return true;
}

StatusOr<slam::OptimizerSummary> MapperCore::FinalOptimize(std::optional<double> max_seconds,
                                                           bool rebuild) {
  std::lock_guard<std::mutex> lock(pipeline_mu_);
  if (rebuild) {
    // The live graph depends on arrival order (each fingerprint is compared with what arrived
    // before it) and its estimates on the background rounds, and with a robust loss the solve
    // from there can settle in another minimum. Rebuilt from the store in evaluate's order and
    // solved from its start, the final result is `tagfleet evaluate`'s on the same data.
    const auto start = std::chrono::steady_clock::now();
    TAGFLEET_ASSIGN_OR_RETURN(auto pipeline, MakePipeline(setup_.config, setup_.calibration));
    pipeline_ = std::move(pipeline);
    ++pipeline_generation_;
    latest_odometry_.clear();
    const uint64_t errors_before = pipeline_errors_;
    (void)FeedStoreLocked();
    SetDeferDetectionLocked();
    spdlog::info(
        "mapper: rebuilt {} nodes, {} loop closures from the store in {:.2f} s{}",
        pipeline_->graph().num_nodes(), pipeline_->loop_closures().size(), SecondsSince(start),
        pipeline_errors_ > errors_before
            ? fmt::format(" ({} stored messages refused)", pipeline_errors_ - errors_before)
            : std::string());
  }
  const Status flushed = pipeline_->Flush();
  if (!flushed.ok()) spdlog::warn("mapper: end of data: {}", flushed.message());
  BumpChangeCounterLocked();
  slam::OptimizerOptions options = pipeline_->options().optimizer;
  options.max_seconds = max_seconds;
  // As evaluate: closures inconsistent with their calibrated covariance are dropped and the
  // graph solved again without them.
  method::ClosureGuardReport guard;
  TAGFLEET_ASSIGN_OR_RETURN(
      slam::SolveResult solved,
      method::SolveGraphGuarded(pipeline_->graph(), setup_.config.method.init, options,
                                method::EffectiveClosureSelection(setup_.config.method), &guard));
  closures_dropped_ = guard.dropped.size();
  if (!guard.dropped.empty())
    spdlog::info("mapper: the closure guard dropped {} of {} loop closures ({} solves)",
                 guard.dropped.size(), pipeline_->loop_closures().size(), guard.rounds);
  if (!solved.summary.usable)
    return InternalError("the final optimisation found no usable solution: " +
                         solved.summary.message);
  pipeline_->ApplySolution(solved.estimates);
  graph_version_.fetch_add(1, std::memory_order_acq_rel);
  return solved.summary;
}

bool MapperCore::InMapFrameLocked(uint32_t robot_id) const {
  const slam::PoseGraph& g = pipeline_->graph();
  const std::optional<size_t> first = g.FindNode({robot_id, 0});
  if (!first) return false;
  if (g.ComponentHasPrior(*first)) return true;
  // Without configured start poses the map frame is that of the first node ever added.
  return setup_.config.start_poses.empty() && g.ComponentOf(*first) == g.ComponentOf(0);
}

std::vector<transport::TrajectoryMsg> MapperCore::Trajectories(bool with_nodes, bool own_frames,
                                                               std::span<const std::string> only,
                                                               size_t max_nodes) const {
  std::lock_guard<std::mutex> lock(pipeline_mu_);
  std::vector<transport::TrajectoryMsg> out;
  auto emit = [&](uint32_t id) {
    const std::string& robot = pipeline_->robots()[id];
    const auto& nodes = pipeline_->history().nodes(id);
    if (nodes.empty()) return;
    if (!own_frames && !InMapFrameLocked(id)) return;
    const std::optional<slam::StampedPose> latest = pipeline_->LatestEstimate(id);
    if (!latest) return;
    transport::TrajectoryMsg msg;
    msg.robot = robot;
    msg.graph_version = graph_version();
    const slam::Pose2& estimate = latest->pose;
    msg.latest_stamp_s = nodes.back().stamp_s;
    msg.latest_pose = estimate;
    if (auto it = latest_odometry_.find(robot);
        it != latest_odometry_.end() && it->second.stamp_s > nodes.back().stamp_s) {
      msg.latest_stamp_s = it->second.stamp_s;
      msg.latest_pose = estimate * nodes.back().odom.Between(it->second.pose);
    }
    if (with_nodes) {
      const size_t first = nodes.size() > max_nodes ? nodes.size() - max_nodes : 0;
      msg.omitted_nodes = static_cast<uint32_t>(first);
      // With place reduction an inquiry's pose follows from its robot's nodes.
      for (const slam::StampedPose& p : pipeline_->Estimates(id, static_cast<uint32_t>(first))) {
        if (!msg.nodes.stamps_s.empty() && p.stamp_s <= msg.nodes.stamps_s.back()) continue;
        msg.nodes.stamps_s.push_back(p.stamp_s);
        msg.nodes.poses.push_back(p.pose);
      }
    }
    out.push_back(std::move(msg));
  };
  if (only.empty()) {
    for (uint32_t id = 0; id < pipeline_->robots().size(); ++id) emit(id);
  } else {
    for (const std::string& robot : only)
      if (const auto id = pipeline_->RobotIndex(robot)) emit(*id);
  }
  return out;
}

std::vector<slam::StampedPose> MapperCore::EstimatedPoses() const {
  std::vector<slam::StampedPose> poses;
  {
    std::lock_guard<std::mutex> lock(pipeline_mu_);
    for (const std::string& robot : pipeline_->robots()) {
      double last = -1.0;
      bool any = false;
      for (slam::StampedPose& p : pipeline_->Estimates(robot)) {
        // Two inquiries at one stamp are two nodes; the file holds one pose per stamp.
        if (any && p.stamp_s <= last) continue;
        last = p.stamp_s;
        any = true;
        poses.push_back(std::move(p));
      }
    }
  }
  return poses;
}

Status MapperCore::WriteEstimatedCsv(const std::filesystem::path& path) const {
  return io::WritePoseCsvFile(path, EstimatedPoses());
}

Status MapperCore::WriteTagsCsv(
    const std::filesystem::path& path, const slam::TagMapOptions& options,
    const std::function<void(size_t done, size_t total)>& progress) const {
  const slam::DetectionModel& model = setup_.calibration.detection_model;
  if (model.empty())
    return FailedPreconditionError(
        "the calibration has no detection model (calibrate with tags.csv) for tag mapping");
  io::Dataset data;
  data.antenna_names = setup_.config.antennas;
  data.tags = store_->Tags();
  std::map<std::string, slam::Trajectory> trajectories;
  {
    std::lock_guard<std::mutex> lock(pipeline_mu_);
    for (const std::string& robot : pipeline_->robots()) {
      slam::Trajectory t;
      for (const slam::StampedPose& p : pipeline_->Estimates(robot)) {
        if (!t.stamps_s.empty() && p.stamp_s <= t.stamps_s.back()) continue;
        t.stamps_s.push_back(p.stamp_s);
        t.poses.push_back(p.pose);
      }
      if (t.empty()) continue;
      // Dataset::Robots() orders robots by their odometry; one sample each is enough here.
      data.odometry.push_back({robot, t.stamps_s.front(), t.poses.front()});
      trajectories.emplace(robot, std::move(t));
    }
  }
  for (const auto& [robot, t] : trajectories)
    store_->VisitInquiries(robot,
                           [&](uint64_t, const slam::Inquiry& q) { data.inquiries.push_back(q); });
  TAGFLEET_ASSIGN_OR_RETURN(std::vector<io::TagMapRow> rows,
                            method::MapTags(data, trajectories, model, options, progress));
  return io::WriteTagMapCsv(path, rows);
}

MapperCore::TagMapFeed MapperCore::TagMapFeedSince(
    const std::unordered_map<std::string, size_t>& known) const {
  TagMapFeed feed;
  {
    std::lock_guard<std::mutex> lock(pipeline_mu_);
    feed.graph_version = graph_version();
    const std::vector<std::string>& robots = pipeline_->robots();
    for (uint32_t id = 0; id < robots.size(); ++id) {
      if (!InMapFrameLocked(id)) continue;
      TagMapFeed::Robot r;
      r.name = robots[id];
      for (const slam::StampedPose& p : pipeline_->Estimates(r.name)) {
        if (!r.trajectory.stamps_s.empty() && p.stamp_s <= r.trajectory.stamps_s.back()) continue;
        r.trajectory.stamps_s.push_back(p.stamp_s);
        r.trajectory.poses.push_back(p.pose);
      }
      if (!r.trajectory.empty()) feed.robots.push_back(std::move(r));
    }
  }
  // The store has its own lock: ingest may go on meanwhile. Inquiries stored after the estimates
  // were taken lie beyond the trajectory's end and get its last pose until the next call.
  for (TagMapFeed::Robot& r : feed.robots) {
    const auto it = known.find(r.name);
    const size_t skip = it == known.end() ? 0 : it->second;
    size_t i = 0;
    store_->VisitInquiries(r.name, [&](uint64_t, const slam::Inquiry& q) {
      if (i++ >= skip) r.new_inquiries.push_back(q);
    });
  }
  return feed;
}

}  // namespace tagfleet::mapper
