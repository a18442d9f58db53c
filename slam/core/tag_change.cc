#include "slam/core/tag_change.h"

namespace tagfleet::slam {

const char* TagChangeKindName(TagChangeKind kind) {
  switch (kind) {
    case TagChangeKind::kMoved:
      return "moved";
    case TagChangeKind::kAppeared:
      return "appeared";
    case TagChangeKind::kMissing:
      return "missing";
  }
  return "moved";
}

std::optional<TagChangeKind> ParseTagChangeKind(std::string_view name) {
  for (TagChangeKind k : kTagChangeKinds)
    if (name == TagChangeKindName(k)) return k;
  return std::nullopt;
}

std::string TagChangeKindNames() {
  std::string out;
  for (size_t i = 0; i < kTagChangeKinds.size(); ++i) {
    if (i > 0) out += i + 1 == kTagChangeKinds.size() ? " or " : ", ";
    out += TagChangeKindName(kTagChangeKinds[i]);
  }
  return out;
}

}  // namespace tagfleet::slam
