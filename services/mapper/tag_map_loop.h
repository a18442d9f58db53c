#ifndef TAGFLEET_SERVICES_MAPPER_TAG_MAP_LOOP_H_
#define TAGFLEET_SERVICES_MAPPER_TAG_MAP_LOOP_H_

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "common/status.h"
#include "services/mapper/mapper_core.h"
#include "slam/tagmap/detection_model.h"
#include "slam/tagmap/tag_map.h"
#include "transport/messages.h"

namespace tagfleet::mapper {

struct TagMapLoopOptions {
  // From the end of one round to the start of the next. A round recomputes the tags near
  // inquiries that are new or moved, which after a large correction can be most of the map.
  std::chrono::milliseconds period{5000};
  int nice = 15;  // Below the optimiser (10): ingest, then the graph, then the tag map.
  slam::TagMapOptions map;
};

struct TagMapLoopStats {
  uint64_t rounds = 0;
  uint64_t entries_published = 0;
  uint64_t changes_published = 0;  // Tag changes handed to PublishChanges and written.
  uint64_t last_change_seq = 0;    // seq of the latest change published; 0: none.
  size_t tags = 0;                 // Tags with an estimate.
  size_t inquiries = 0;            // Inquiries in the map.
  uint64_t map_version = 0;        // Graph version of the last round's trajectories.
  double last_round_s = 0.0;
  size_t last_changed = 0;
  size_t pending = 0;  // Tags a cut-short round left for the next.
};

// The second mapping pass while the mapper runs (docs/mapper.md, "Tag map"): each round takes
// the inquiries stored since the last round and every map-frame robot's current estimates from
// the core, updates the incremental slam::TagMap (new inquiries added, moved ones re-posed),
// recomputes the tags whose evidence changed and hands exactly those entries to `publish`, then
// the map's change log beyond the last change published to `publish_changes`.
class TagMapLoop {
 public:
  using Publish = std::function<void(const std::vector<transport::TagMapEntryMsg>&)>;
  // Writes the changes (in seq order) and returns how many of them, from the front, it wrote;
  // the rest are offered again the next round.
  using PublishChanges = std::function<size_t(const std::vector<transport::TagChangeMsg>&)>;
  TagMapLoop(MapperCore& core, slam::DetectionModel model, TagMapLoopOptions options,
             Publish publish, PublishChanges publish_changes = nullptr);
  ~TagMapLoop() { Stop(); }
  TagMapLoop(const TagMapLoop&) = delete;
  TagMapLoop& operator=(const TagMapLoop&) = delete;

  void Start();
  // Cuts the running round short (what it computed is published), then returns.
  void Stop();

  // One round on the calling thread, whether or not anything changed; returns the entries it
  // published. With `cancellable`, Stop() cuts it short: the tags it did not reach are
  // recomputed by the next round.
  size_t RunRound(bool cancellable = false);
  // Every tag with an estimate, sorted by EPC.
  std::vector<transport::TagMapEntryMsg> Entries() const;
  // tags_estimated.csv of the current map (epc,x,y,cov_xx,cov_xy,cov_yy,n_reads,last_seen,robot,
  // modes,state), atomically.
  [[nodiscard]] Status WriteCsv(const std::filesystem::path& path) const;
  TagMapLoopStats stats() const;

 private:
  void Loop();
  transport::TagMapEntryMsg EntryLocked(const slam::TagMapEntry& e,
                                        const slam::TagDictionary& tags) const;

  MapperCore& core_;
  const TagMapLoopOptions options_;
  Publish publish_;
  PublishChanges publish_changes_;

  mutable std::mutex map_mu_;  // Guards the map state below; held for a round.
  slam::TagMap map_;
  std::vector<std::string> robots_;                // NodeKey::robot -> name.
  std::unordered_map<std::string, size_t> known_;  // Robot -> inquiries in the map.
  std::vector<std::vector<double>> stamps_;        // NodeKey -> inquiry stamp.
  uint64_t map_version_ = 0;

  std::thread thread_;
  mutable std::mutex mu_;  // Guards stop_ and stats_.
  std::condition_variable wake_;
  bool stop_ = false;
  std::atomic<bool> cancel_{false};  // Set by Stop(): the running round ends early.
  TagMapLoopStats stats_;
};

}  // namespace tagfleet::mapper

#endif  // TAGFLEET_SERVICES_MAPPER_TAG_MAP_LOOP_H_
