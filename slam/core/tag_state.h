#ifndef TAGFLEET_SLAM_CORE_TAG_STATE_H_
#define TAGFLEET_SLAM_CORE_TAG_STATE_H_

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

// The one vocabulary of a tag's state in the map: the tags CSV's `state` column
// (io/tag_map_csv.h), TagMapEntry.state on the wire (transport/, docs/wire-protocol.md) and the
// inventory's replies and filters (docs/inventory.md) all use these names and numbers.
namespace tagfleet::slam {

// The numbers are the wire's (idl/tagfleet.idl, enum TagState): append only.
enum class TagState : uint8_t {
  kPresent = 0,   // Its reads place it where the estimate says (also: the state was not sent).
  kMoved = 1,     // Reserved: re-detected away from where it had been placed.
  kMissing = 2,   // Reserved: not detected where it had been placed, though robots passed by.
  kUnplaced = 3,  // Too weakly observed to place (TagEstimate::unplaced); x, y are still its
                  // best estimate.
};

inline constexpr std::array<TagState, 4> kTagStates = {TagState::kPresent, TagState::kMoved,
                                                       TagState::kMissing, TagState::kUnplaced};

// "present", "moved", "missing", "unplaced".
const char* TagStateName(TagState state);
// The exact lower-case name; nullopt for anything else.
std::optional<TagState> ParseTagState(std::string_view name);
// "present, moved, missing or unplaced", for messages that say what a field takes.
std::string TagStateNames();

// A set of states as a bit mask, bit (1 << TagState): the inventory's state filter.
inline constexpr uint32_t TagStateBit(TagState state) {
  return uint32_t{1} << static_cast<unsigned>(state);
}
inline constexpr uint32_t kAllTagStatesMask = (uint32_t{1} << kTagStates.size()) - 1;

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_CORE_TAG_STATE_H_
