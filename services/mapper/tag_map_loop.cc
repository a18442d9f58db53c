#include "services/mapper/tag_map_loop.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>

#include "io/tag_map_csv.h"
#include "method/tag_mapping.h"
#include "services/mapper/tag_change_feed.h"

namespace tagfleet::mapper {

TagMapLoop::TagMapLoop(MapperCore& core, slam::DetectionModel model, TagMapLoopOptions options,
                       Publish publish, PublishChanges publish_changes)
    : core_(core),
      options_(options),
      publish_(std::move(publish)),
      publish_changes_(std::move(publish_changes)),
      map_(std::move(model), options_.map) {}

void TagMapLoop::Start() {
  std::lock_guard<std::mutex> lock(mu_);
  if (thread_.joinable()) return;
  stop_ = false;
  cancel_ = false;
  thread_ = std::thread([this] { Loop(); });
}

void TagMapLoop::Stop() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cancel_ = true;
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  cancel_ = false;
}

TagMapLoopStats TagMapLoop::stats() const {
  std::lock_guard<std::mutex> lock(mu_);
  return stats_;
}

transport::TagMapEntryMsg TagMapLoop::EntryLocked(const slam::TagMapEntry& e,
                                                  const slam::TagDictionary& tags) const {
  transport::TagMapEntryMsg m;
  m.epc = tags.epc(e.tag);
  m.x_m = e.estimate.mean.x();
  m.y_m = e.estimate.mean.y();
  m.cov_xx_m2 = e.estimate.covariance(0, 0);
  m.cov_xy_m2 = e.estimate.covariance(0, 1);
  m.cov_yy_m2 = e.estimate.covariance(1, 1);
  m.n_reads = static_cast<uint32_t>(std::min<int64_t>(e.num_reads, UINT32_MAX));
  m.last_seen_s = e.last_seen_s;
  m.last_robot = e.last_robot < robots_.size() ? robots_[e.last_robot] : std::string();
  m.map_version = map_version_;
  m.state = e.state;
  return m;
}

size_t TagMapLoop::RunRound(bool cancellable) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<transport::TagMapEntryMsg> changed;
  std::vector<transport::TagChangeMsg> new_changes;
  size_t tags = 0, inquiries = 0, pending = 0;
  uint64_t last_change_seq = 0;
  {
    std::lock_guard<std::mutex> lock(mu_);
    last_change_seq = stats_.last_change_seq;
  }
  {
    std::lock_guard<std::mutex> lock(map_mu_);
    const MapperCore::TagMapFeed feed = core_.TagMapFeedSince(known_);
    for (const MapperCore::TagMapFeed::Robot& r : feed.robots) {
      auto it = std::find(robots_.begin(), robots_.end(), r.name);
      const uint32_t id = static_cast<uint32_t>(it - robots_.begin());
      if (it == robots_.end()) {
        robots_.push_back(r.name);
        stamps_.emplace_back();
      }
      std::vector<double>& stamps = stamps_[id];
      // Inquiries already in the map follow their nodes; TagMap ignores small moves.
      for (uint32_t i = 0; i < stamps.size(); ++i)
        map_.UpdatePose({id, i}, r.trajectory.At(stamps[i]));
      for (const slam::Inquiry& q : r.new_inquiries) {
        const uint32_t i = static_cast<uint32_t>(stamps.size());
        map_.AddInquiry({id, i}, q.stamp_s, q.fingerprint, r.trajectory.At(q.stamp_s));
        stamps.push_back(q.stamp_s);
      }
      known_[r.name] = stamps.size();
    }
    map_version_ = feed.graph_version;
    const std::vector<slam::TagIndex> recomputed =
        cancellable ? map_.Recompute([this] { return cancel_.load(std::memory_order_relaxed); })
                    : map_.Recompute();
    pending = map_.num_pending();
    const slam::TagDictionary dictionary = core_.tag_dictionary();
    const auto& entries = map_.entries();
    for (slam::TagIndex tag : recomputed) {
      const auto e = entries.find(tag);
      if (e == entries.end() || !e->second.estimate.valid || tag >= dictionary.size()) continue;
      changed.push_back(EntryLocked(e->second, dictionary));
    }
    for (const auto& [tag, e] : entries) tags += e.estimate.valid ? 1 : 0;
    inquiries = map_.num_inquiries();
    if (publish_changes_)
      new_changes = UnpublishedChanges(map_.changes(), last_change_seq, dictionary, map_version_);
  }
  if (!changed.empty() && publish_) publish_(changed);
  // After the entries, so that a client that reads a change finds the tag's new state.
  size_t changes_written = 0;
  if (!new_changes.empty()) {
    changes_written = std::min(publish_changes_(new_changes), new_changes.size());
    if (changes_written > 0) last_change_seq = new_changes[changes_written - 1].seq;
  }
  std::lock_guard<std::mutex> lock(mu_);
  ++stats_.rounds;
  stats_.entries_published += changed.size();
  stats_.changes_published += changes_written;
  stats_.last_change_seq = last_change_seq;
  stats_.tags = tags;
  stats_.inquiries = inquiries;
  stats_.map_version = map_version_;
  stats_.last_changed = changed.size();
  stats_.pending = pending;
  stats_.last_round_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return changed.size();
}

std::vector<transport::TagMapEntryMsg> TagMapLoop::Entries() const {
  std::lock_guard<std::mutex> lock(map_mu_);
  const slam::TagDictionary dictionary = core_.tag_dictionary();
  std::vector<transport::TagMapEntryMsg> out;
  for (const auto& [tag, e] : map_.entries())
    if (e.estimate.valid && tag < dictionary.size()) out.push_back(EntryLocked(e, dictionary));
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.epc < b.epc; });
  return out;
}

Status TagMapLoop::WriteCsv(const std::filesystem::path& path) const {
  std::lock_guard<std::mutex> lock(map_mu_);
  return io::WriteTagMapCsv(path, method::TagRows(map_, core_.tag_dictionary(), robots_));
}

void TagMapLoop::Loop() {
  if (options_.nice > 0)
    (void)setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), options_.nice);
  uint64_t done_counter = 0, done_version = 0;
  bool first = true;
  while (true) {
    {
      std::unique_lock<std::mutex> lock(mu_);
      if (wake_.wait_for(lock, options_.period, [this] { return stop_; })) return;
    }
    // Either new inquiries or moved estimates can change tags.
    const uint64_t counter = core_.change_counter();
    const uint64_t version = core_.graph_version();
    if (!first && counter == done_counter && version == done_version) continue;
    first = false;
    const size_t n = RunRound(/*cancellable=*/true);
    done_counter = counter;
    done_version = version;
    const TagMapLoopStats s = stats();
    spdlog::info("mapper: tag map: {} tags from {} inquiries (graph v{}), {} updated in {:.2f} s{}",
                 s.tags, s.inquiries, s.map_version, n, s.last_round_s,
                 s.pending > 0 ? fmt::format(" (cut short: {} left for the next round)", s.pending)
                               : std::string());
  }
}

}  // namespace tagfleet::mapper
