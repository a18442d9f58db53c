#include "transport/security_properties.h"

#include <array>
#include <fstream>
#include <set>
#include <system_error>
#include <utility>

namespace tagfleet::transport {
namespace {

constexpr std::array<std::string_view, 7> kFileProperties = {
    "dds.sec.auth.identity_ca",           "dds.sec.auth.identity_certificate",
    "dds.sec.auth.private_key",           "dds.sec.access.permissions_ca",
    "dds.sec.access.governance",          "dds.sec.access.permissions",
    "org.eclipse.cyclonedds.sec.auth.crl"};

struct Plugin {
  std::string_view prefix;  // dds.sec.<prefix>.library.*
  std::string_view name;    // what Cyclone looks up on the loader's path: lib<name>.so
  std::string_view init;
  std::string_view finalize;
};
// Cyclone's three built-in plugins and their entry points.
constexpr std::array<Plugin, 3> kPlugins = {{
    {"auth", "dds_security_auth", "init_authentication", "finalize_authentication"},
    {"access", "dds_security_ac", "init_access_control", "finalize_access_control"},
    {"crypto", "dds_security_crypto", "init_crypto", "finalize_crypto"},
}};

bool StartsWith(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

std::string_view Trim(std::string_view s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const size_t e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

bool IsFileProperty(std::string_view name) {
  for (std::string_view f : kFileProperties)
    if (f == name) return true;
  return false;
}

}  // namespace

StatusOr<std::vector<SecurityProperty>> ReadSecurityProperties(
    const std::filesystem::path& dir, const std::filesystem::path& plugin_dir) {
  std::error_code ec;
  const std::filesystem::path base = std::filesystem::absolute(dir, ec);
  if (ec) return NotFoundError("identity directory " + dir.string() + ": " + ec.message());
  const std::filesystem::path file = base / kSecurityPropertiesFile;
  std::ifstream in(file);
  if (!in)
    return NotFoundError("identity directory " + dir.string() + ": cannot read " + file.string() +
                         " (made by deploy/security/make-credentials.sh)");
  std::vector<SecurityProperty> out;
  std::set<std::string, std::less<>> names;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string_view text = Trim(line);
    if (text.empty() || text.front() == '#') continue;
    const std::string where = file.string() + ":" + std::to_string(number);
    const size_t eq = text.find('=');
    if (eq == std::string_view::npos) return InvalidArgumentError(where + ": not name=value");
    const std::string name(Trim(text.substr(0, eq)));
    std::string value(Trim(text.substr(eq + 1)));
    if (!StartsWith(name, "dds.sec.") && !StartsWith(name, "org.eclipse.cyclonedds.sec."))
      return InvalidArgumentError(where + ": '" + name + "' is not a DDS Security property");
    if (!names.insert(name).second)
      return InvalidArgumentError(where + ": '" + name + "' is set twice");
    if (value.empty()) return InvalidArgumentError(where + ": '" + name + "' has no value");
    if (IsFileProperty(name)) {
      const std::filesystem::path path = base / value;  // an absolute value replaces base
      if (!std::ifstream(path))
        return NotFoundError(where + ": " + name + ": cannot read " + path.string());
      value = "file:" + path.lexically_normal().string();
    }
    out.push_back({name, std::move(value)});
  }
  for (const Plugin& p : kPlugins) {
    const std::string prefix = "dds.sec." + std::string(p.prefix) + ".library.";
    if (names.count(prefix + "path") == 0) {
      const std::string name(p.name);
      out.push_back({prefix + "path",
                     plugin_dir.empty() ? name : (plugin_dir / ("lib" + name + ".so")).string()});
    }
    if (names.count(prefix + "init") == 0) out.push_back({prefix + "init", std::string(p.init)});
    if (names.count(prefix + "finalize") == 0)
      out.push_back({prefix + "finalize", std::string(p.finalize)});
  }
  return out;
}

}  // namespace tagfleet::transport
