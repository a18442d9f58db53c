#include "sim/inventory_timeline.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <utility>

namespace tagfleet::sim {
namespace {

constexpr double kHourS = 3600.0;
// Redraws of a new place that lands too close to a present tag before it is kept anyway.
constexpr int kPlaceAttempts = 20;

// floor(x) + Bernoulli(x - floor(x)): the expected value is x exactly.
size_t RoundWithProbability(double x, Rng& rng) {
  const double whole = std::floor(x);
  return static_cast<size_t>(whole) + (Bernoulli(rng, x - whole) ? 1 : 0);
}

// The positions of the tags present, hashed into cubes of kMinTagSpacingM, to find a tag near a
// new place in constant time.
class Occupancy {
 public:
  void Add(const Eigen::Vector3d& p, uint32_t version) { cells_[Key(Cell(p))].push_back(version); }
  void Remove(const Eigen::Vector3d& p, uint32_t version) {
    auto it = cells_.find(Key(Cell(p)));
    if (it == cells_.end()) return;
    auto& list = it->second;
    list.erase(std::remove(list.begin(), list.end(), version), list.end());
  }
  bool Free(const Eigen::Vector3d& p, const std::vector<TagVersion>& versions) const {
    const Eigen::Vector3i c = Cell(p);
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(Key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == cells_.end()) continue;
          for (const uint32_t v : it->second) {
            if ((versions[v].tag.position_m - p).norm() < kMinTagSpacingM) return false;
          }
        }
      }
    }
    return true;
  }

 private:
  static Eigen::Vector3i Cell(const Eigen::Vector3d& p) {
    return {static_cast<int>(std::floor(p.x() / kMinTagSpacingM)),
            static_cast<int>(std::floor(p.y() / kMinTagSpacingM)),
            static_cast<int>(std::floor(p.z() / kMinTagSpacingM))};
  }
  static uint64_t Key(const Eigen::Vector3i& c) {
    return (static_cast<uint64_t>(static_cast<uint32_t>(c.x()) & 0x1FFFFF) << 42) |
           (static_cast<uint64_t>(static_cast<uint32_t>(c.y()) & 0x1FFFFF) << 21) |
           (static_cast<uint64_t>(static_cast<uint32_t>(c.z()) & 0x1FFFFF));
  }
  std::unordered_map<uint64_t, std::vector<uint32_t>> cells_;
};

enum class Event { kMove, kRemoval, kAddition };

}  // namespace

InventoryTimeline BuildInventoryTimeline(const Layout& layout, const TagPlacementSpec& spec,
                                         uint8_t epc_code, const std::vector<SimTag>& initial,
                                         const InventoryChangeOptions& options, Rng& rng) {
  InventoryTimeline out;
  out.versions.reserve(initial.size());
  for (size_t i = 0; i < initial.size(); ++i) {
    out.versions.push_back({initial[i], static_cast<slam::TagIndex>(i)});
  }
  if (!options.any() || layout.faces.empty()) return out;

  std::vector<TagVersion>& versions = out.versions;
  // The current version of each present tag; removal swaps the last into the gap.
  std::vector<uint32_t> present;
  Occupancy occupancy;
  for (uint32_t v = 0; v < versions.size(); ++v) {
    present.push_back(v);
    occupancy.Add(versions[v].tag.position_m, v);
  }
  const auto place = [&](size_t face, const slam::Epc& epc) {
    SimTag tag = PlaceTagOnFace(layout, face, spec, epc, rng);
    for (int attempt = 1; attempt < kPlaceAttempts && !occupancy.Free(tag.position_m, versions);
         ++attempt) {
      tag = PlaceTagOnFace(layout, face, spec, epc, rng);
    }
    return tag;
  };
  const auto record = [&](double t, const TagVersion& v, slam::TagChangeKind kind) {
    out.changes.push_back({t, v.tag.epc, kind, v.tag.position_m.x(), v.tag.position_m.y()});
  };

  uint64_t next_serial = initial.size();
  for (int hour = 0; hour < options.horizon_h; ++hour) {
    const double n = static_cast<double>(present.size());
    std::vector<std::pair<double, Event>> events;
    const auto schedule = [&](double expected, Event kind) {
      const size_t count = RoundWithProbability(expected, rng);
      for (size_t i = 0; i < count; ++i) {
        events.emplace_back(Uniform(rng, hour * kHourS, (hour + 1) * kHourS), kind);
      }
    };
    schedule(options.moves_per_hour * n, Event::kMove);
    schedule(options.removals_per_hour * n, Event::kRemoval);
    schedule(options.additions_per_hour * static_cast<double>(initial.size()), Event::kAddition);
    std::stable_sort(events.begin(), events.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });

    for (const auto& [t, kind] : events) {
      if (kind == Event::kAddition) {
        const slam::Epc epc = MakeEpc(epc_code, next_serial++);
        const size_t face = DrawFaceByLength(layout, -1, rng);
        TagVersion v{place(face, epc), static_cast<slam::TagIndex>(initial.size() + out.additions),
                     t};
        const uint32_t id = static_cast<uint32_t>(versions.size());
        occupancy.Add(v.tag.position_m, id);
        present.push_back(id);
        record(t, v, slam::TagChangeKind::kAppeared);
        versions.push_back(std::move(v));
        ++out.additions;
        continue;
      }
      if (present.empty()) continue;
      const size_t slot = UniformIndex(rng, present.size());
      const uint32_t old_id = present[slot];
      versions[old_id].until_s = t;
      occupancy.Remove(versions[old_id].tag.position_m, old_id);
      if (kind == Event::kRemoval) {
        record(t, versions[old_id], slam::TagChangeKind::kMissing);
        present[slot] = present.back();
        present.pop_back();
        ++out.removals;
        continue;
      }
      const TagVersion& old = versions[old_id];
      const size_t face = DrawFaceByLength(layout, layout.faces[old.tag.face].obstacle, rng);
      TagVersion v{place(face, old.tag.epc), old.index, t};
      v.tag.mounting_loss_db = old.tag.mounting_loss_db;  // The same product.
      const uint32_t id = static_cast<uint32_t>(versions.size());
      occupancy.Add(v.tag.position_m, id);
      present[slot] = id;
      record(t, v, slam::TagChangeKind::kMoved);
      versions.push_back(std::move(v));
      ++out.moves;
    }
  }
  return out;
}

}  // namespace tagfleet::sim
