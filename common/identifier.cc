#include "common/identifier.h"

namespace tagfleet {

const char* IdKindName(IdKind kind) {
  switch (kind) {
    case IdKind::kRobot:
      return "robot id";
    case IdKind::kClient:
      return "client id";
    case IdKind::kNode:
      return "node id";
    case IdKind::kAntenna:
      return "antenna name";
    case IdKind::kCounter:
      return "counter name";
    case IdKind::kName:
      return "name";
  }
  return "identifier";
}

std::string IdRule(IdKind kind) {
  return "[A-Za-z0-9_.-]{1," + std::to_string(MaxIdLength(kind)) + "}";
}

bool IsValidId(std::string_view text, IdKind kind) {
  if (text.empty() || text.size() > MaxIdLength(kind)) return false;
  for (char c : text) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '.' || c == '-';
    if (!ok) return false;
  }
  return true;
}

Status CheckId(std::string_view text, IdKind kind) {
  if (IsValidId(text, kind)) return Status::Ok();
  constexpr size_t kShown = 48;
  std::string shown(text.substr(0, kShown));
  if (text.size() > kShown) shown += "...";
  return InvalidArgumentError(std::string(IdKindName(kind)) + " '" + shown + "' (" +
                              std::to_string(text.size()) + " characters) is not " + IdRule(kind));
}

}  // namespace tagfleet
