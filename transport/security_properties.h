#ifndef TAGFLEET_TRANSPORT_SECURITY_PROPERTIES_H_
#define TAGFLEET_TRANSPORT_SECURITY_PROPERTIES_H_

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"

namespace tagfleet::transport {

// The environment variable that turns DDS Security on for every participant of a process: the
// directory of one identity made by deploy/security/make-credentials.sh (docs/security.md).
// Unset or empty: no security, and Participant::Create warns.
inline constexpr const char* kIdentityEnv = "TAGFLEET_DDS_IDENTITY";

// The file in an identity directory that lists the participant's security properties.
inline constexpr std::string_view kSecurityPropertiesFile = "dds-security.properties";

struct SecurityProperty {
  std::string name;
  std::string value;
  bool operator==(const SecurityProperty&) const = default;
};

// Reads DIR/dds-security.properties: `name=value` lines, '#' comments and blank lines ignored.
// Only DDS Security names (dds.sec.*, org.eclipse.cyclonedds.sec.*) are accepted. The values of
// the certificate, key, CA, governance, permissions and CRL properties are file names relative
// to DIR (or absolute); they become "file:" URIs of absolute paths, and each file must be
// readable. The library path, init and finalize properties of Cyclone's three plugins are added
// unless the file sets them (Cyclone requires all of them once any security property is set):
// the plugins in `plugin_dir`, or by bare name on the loader's path when it is empty.
//   kNotFound         no such directory or properties file, or a file it names is missing
//   kInvalidArgument  a malformed line, a name that is no security property, a name twice
[[nodiscard]] StatusOr<std::vector<SecurityProperty>> ReadSecurityProperties(
    const std::filesystem::path& dir, const std::filesystem::path& plugin_dir);

}  // namespace tagfleet::transport

#endif  // TAGFLEET_TRANSPORT_SECURITY_PROPERTIES_H_
