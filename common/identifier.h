#ifndef TAGFLEET_COMMON_IDENTIFIER_H_
#define TAGFLEET_COMMON_IDENTIFIER_H_

#include <cstddef>
#include <string>
#include <string_view>

#include "common/status.h"

// The one identifier syntax of dataset files, flags, configuration and the wire:
// [A-Za-z0-9_.-]{1,N}, safe in file names, CSV fields, JSON keys, DDS keys and SVG text without
// quoting. N depends on the kind of identifier; the wire's bounds (idl/tagfleet.idl) are these
// (transport/wire_limits.cc checks it at compile time). EPCs have their own syntax
// (slam/core/epc.h: 24 hex digits).
namespace tagfleet {

enum class IdKind {
  kRobot,    // robot ids: datasets, inquiries, odometry, start poses, tag maps
  kClient,   // inventory client ids
  kNode,     // node ids of status heartbeats
  kAntenna,  // antenna names
  kCounter,  // counter names of status heartbeats
  kName,     // other names that are no wire identifiers (layout kinds)
};

inline constexpr size_t kMaxRobotIdLength = 64;
inline constexpr size_t kMaxClientIdLength = 64;
inline constexpr size_t kMaxNodeIdLength = 64;
inline constexpr size_t kMaxAntennaNameLength = 32;
inline constexpr size_t kMaxCounterNameLength = 48;
inline constexpr size_t kMaxNameLength = 64;

constexpr size_t MaxIdLength(IdKind kind) {
  switch (kind) {
    case IdKind::kRobot:
      return kMaxRobotIdLength;
    case IdKind::kClient:
      return kMaxClientIdLength;
    case IdKind::kNode:
      return kMaxNodeIdLength;
    case IdKind::kAntenna:
      return kMaxAntennaNameLength;
    case IdKind::kCounter:
      return kMaxCounterNameLength;
    case IdKind::kName:
      return kMaxNameLength;
  }
  return 0;
}
// "robot id", "antenna name", ...
const char* IdKindName(IdKind kind);
// "[A-Za-z0-9_.-]{1,32}"
std::string IdRule(IdKind kind);

bool IsValidId(std::string_view text, IdKind kind);
// InvalidArgument naming the kind, the text (quoted, shortened) and the rule.
[[nodiscard]] Status CheckId(std::string_view text, IdKind kind);

}  // namespace tagfleet

#endif  // TAGFLEET_COMMON_IDENTIFIER_H_
