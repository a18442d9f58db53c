#include "slam/core/tag_state.h"

namespace tagfleet::slam {

const char* TagStateName(TagState state) {
  switch (state) {
    case TagState::kPresent:
      return "present";
    case TagState::kMoved:
      return "moved";
    case TagState::kMissing:
      return "missing";
    case TagState::kUnplaced:
      return "unplaced";
  }
  return "present";
}

std::optional<TagState> ParseTagState(std::string_view name) {
  for (TagState s : kTagStates)
    if (name == TagStateName(s)) return s;
  return std::nullopt;
}

std::string TagStateNames() {
  std::string out;
  for (size_t i = 0; i < kTagStates.size(); ++i) {
    if (i > 0) out += i + 1 == kTagStates.size() ? " or " : ", ";
    out += TagStateName(kTagStates[i]);
  }
  return out;
}

}  // namespace tagfleet::slam
