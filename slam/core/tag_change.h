#ifndef TAGFLEET_SLAM_CORE_TAG_CHANGE_H_
#define TAGFLEET_SLAM_CORE_TAG_CHANGE_H_

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "slam/core/tag_dictionary.h"

// The one vocabulary of an inventory change the tag map detects: the tag map's change log
// (slam/tagmap/tag_map.h), the change topic and the inventory's `changes` query on the wire
// (transport/, docs/wire-protocol.md), the CLI's and HTTP's output (docs/inventory.md) and the
// simulator's ground truth of changes (io/tag_changes_csv.h) all use these names and numbers.
namespace tagfleet::slam {

// The numbers are the wire's (idl/tagfleet.idl, enum TagChangeKind): append only.
enum class TagChangeKind : uint8_t {
  kMoved = 0,     // Re-detected away from where it had been placed: old and new position.
  kAppeared = 1,  // First detected where earlier passes would have read it: new position only.
  kMissing = 2,   // Not detected on passes that would have read it: old (last) position only.
};

inline constexpr std::array<TagChangeKind, 3> kTagChangeKinds = {
    TagChangeKind::kMoved, TagChangeKind::kAppeared, TagChangeKind::kMissing};

// "moved", "appeared", "missing".
const char* TagChangeKindName(TagChangeKind kind);
// The exact lower-case name; nullopt for anything else.
std::optional<TagChangeKind> ParseTagChangeKind(std::string_view name);
// "moved, appeared or missing", for messages that say what a field takes.
std::string TagChangeKindNames();

// Whether a change of this kind carries a position before / after the change.
inline constexpr bool HasOldPosition(TagChangeKind kind) {
  return kind != TagChangeKind::kAppeared;
}
inline constexpr bool HasNewPosition(TagChangeKind kind) { return kind != TagChangeKind::kMissing; }

// One detected change. Times are fleet-clock seconds (the inquiries' stamps).
struct TagChange {
  uint64_t seq = 0;  // 1, 2, ... in the order the map detected them; a client resumes after one.
  TagIndex tag = 0;
  TagChangeKind kind = TagChangeKind::kMoved;
  // The stamp of the inquiry whose evidence made the change certain (when it was detected).
  double detected_s = 0.0;
  // The estimated time of the change itself: the first inquiry that contradicts the old state
  // (the first pass that missed the tag, or the first read away from its old place).
  double change_s = 0.0;
  double old_x_m = 0.0, old_y_m = 0.0;  // Meaningful iff HasOldPosition(kind).
  double new_x_m = 0.0, new_y_m = 0.0;  // Meaningful iff HasNewPosition(kind).
};

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_CORE_TAG_CHANGE_H_
