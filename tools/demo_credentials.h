#ifndef TAGFLEET_TOOLS_DEMO_CREDENTIALS_H_
#define TAGFLEET_TOOLS_DEMO_CREDENTIALS_H_

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "common/status.h"

namespace tagfleet::tools {

// A file of this source tree's or installation's deploy/ folder (e.g. "cyclonedds/loopback.xml"):
// compiled in, found from build/bin, or beside bin/ (/opt/tagfleet in the image).
std::optional<std::filesystem::path> FindDeployFile(const std::filesystem::path& bin,
                                                    const std::filesystem::path& relative);

// The demo's throwaway DDS Security credentials (docs/security.md): one identity per robot and
// one each for the mapper, the inventory and the operator (the demo itself), made by
// deploy/security/make-credentials.sh in `dir` when one of them is missing and reused
// otherwise. Returns dir/identities, whose NAME/ folders are what TAGFLEET_DDS_IDENTITY names.
[[nodiscard]] StatusOr<std::filesystem::path> EnsureDemoCredentials(
    const std::filesystem::path& bin, const std::filesystem::path& dir,
    const std::vector<std::string>& robots, const std::filesystem::path& log);

// The identity names EnsureDemoCredentials makes for the services.
inline constexpr const char* kDemoMapperIdentity = "mapper";
inline constexpr const char* kDemoInventoryIdentity = "inventory";
inline constexpr const char* kDemoOperatorIdentity = "operator";

}  // namespace tagfleet::tools

#endif  // TAGFLEET_TOOLS_DEMO_CREDENTIALS_H_
