#include "tools/demo_credentials.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>

#include "tools/demo_process.h"

namespace tagfleet::tools {

namespace fs = std::filesystem;

std::optional<fs::path> FindDeployFile(const fs::path& bin, const fs::path& relative) {
  std::vector<fs::path> candidates;
#ifdef TAGFLEET_DEMO_SOURCE_DIR
  candidates.push_back(fs::path(TAGFLEET_DEMO_SOURCE_DIR) / "deploy" / relative);
#endif
  candidates.push_back(bin / "../../deploy" / relative);
  candidates.push_back(bin / "../deploy" / relative);
  candidates.push_back(fs::current_path() / "deploy" / relative);
  for (const fs::path& c : candidates) {
    std::error_code ec;
    if (fs::exists(c, ec)) return fs::weakly_canonical(c);
  }
  return std::nullopt;
}

StatusOr<fs::path> EnsureDemoCredentials(const fs::path& bin, const fs::path& dir,
                                         const std::vector<std::string>& robots,
                                         const fs::path& log) {
  const fs::path identities = dir / "identities";
  std::vector<std::string> names = robots;
  names.insert(names.end(), {kDemoMapperIdentity, kDemoInventoryIdentity, kDemoOperatorIdentity});
  bool complete = true;
  for (const std::string& name : names) {
    std::error_code ec;
    complete = complete && fs::exists(identities / name / "dds-security.properties", ec);
  }
  if (complete) return identities;

  const std::optional<fs::path> script = FindDeployFile(bin, "security/make-credentials.sh");
  if (!script) {
    return NotFoundError(
        "cannot find deploy/security/make-credentials.sh for the demo's credentials (or run "
        "with --insecure)");
  }
  const std::vector<std::string> argv = {"/bin/bash",
                                         script->string(),
                                         "--out",
                                         dir.string(),
                                         "--robots",
                                         fmt::format("{}", fmt::join(robots, ",")),
                                         "--services",
                                         fmt::format("{0}:{0},{1}:{1},{2}:{2}", kDemoMapperIdentity,
                                                     kDemoInventoryIdentity, kDemoOperatorIdentity),
                                         "--quiet"};
  TAGFLEET_ASSIGN_OR_RETURN(ChildProcess child,
                            ChildProcess::Spawn("make-credentials", argv, {}, log));
  const std::optional<int> code = child.Wait(std::chrono::minutes(2));
  if (code.value_or(1) != 0) {
    return InternalError(fmt::format(
        "making the demo's DDS Security credentials failed (exit {}; is openssl installed?); end "
        "of {}:\n{}",
        code.value_or(-1), log.string(), TailOfFile(log, 10)));
  }
  return identities;
}

}  // namespace tagfleet::tools
