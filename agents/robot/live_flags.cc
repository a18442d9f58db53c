#include "agents/robot/live_flags.h"

#include <algorithm>
#include <cstdlib>
#include <set>

#include "common/identifier.h"
#include "io/antennas_csv.h"
#include "io/text_file.h"

namespace tagfleet::agent {

void AddLiveFlags(CLI::App& app, LiveFlags* flags) {
  app.add_option("--antennas", flags->antennas,
                 "Live sources: the reader's antenna names, comma-separated (left,right); an "
                 "inquiry naming another is a bad line");
  app.add_option("--antennas-file", flags->antennas_file,
                 "Live sources: the antenna file of the robot (antennas.csv of the dataset "
                 "format: antenna,x,y,yaw,mirror), instead of --antennas");
  app.add_option("--max-skew-s", flags->max_skew_s,
                 "Live sources: an inquiry stamped further than this from the newest odometry "
                 "stamp is counted as skewed and dropped (one clock for reader and odometry)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0e6));
  app.add_option("--spool-dir", flags->spool_dir,
                 "Make every message durable here before sending it, and resume from it after "
                 "a restart (default for live sources: $XDG_STATE_HOME or ~/.local/state, "
                 "tagfleet/spool-ROBOT; replays spool only when given)");
  app.add_flag("--no-spool", flags->no_spool,
               "Keep the outbox in memory only (a restarted live agent loses what was not yet "
               "acknowledged)");
  app.add_option("--port-file", flags->port_file,
                 "tcp: sources: write the port listened on here once bound (for tcp:HOST:0)");
}

StatusOr<LiveSourceOptions> LiveOptionsFromFlags(const LiveFlags& flags, const SourceSpec& spec) {
  LiveSourceOptions options;
  options.max_skew_s = flags.max_skew_s;
  if (!spec.live()) {
    if (!flags.antennas.empty() || !flags.antennas_file.empty() || !flags.port_file.empty()) {
      return InvalidArgumentError(
          "--antennas, --antennas-file and --port-file are for live sources (stdin:, unix:, "
          "tcp:); a replay or simulation brings its own antennas");
    }
    return options;
  }
  if (!flags.port_file.empty() && spec.kind != SourceSpec::Kind::kTcp) {
    return InvalidArgumentError("--port-file is for tcp: sources");
  }
  if (flags.antennas.empty() == flags.antennas_file.empty()) {
    return InvalidArgumentError(
        "a live source needs exactly one of --antennas and --antennas-file");
  }
  if (!flags.antennas.empty()) {
    std::string_view rest = flags.antennas;
    while (true) {
      const size_t comma = rest.find(',');
      options.antenna_names.emplace_back(rest.substr(0, comma));
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
  } else {
    TAGFLEET_ASSIGN_OR_RETURN(const std::string text, io::ReadTextFile(flags.antennas_file));
    TAGFLEET_ASSIGN_OR_RETURN(const std::vector<io::AntennaMount> mounts,
                              io::ParseAntennasCsv(text, flags.antennas_file));
    for (const io::AntennaMount& m : mounts) options.antenna_names.push_back(m.antenna);
    std::vector<std::string> sorted = options.antenna_names;
    std::sort(sorted.begin(), sorted.end());
    TAGFLEET_RETURN_IF_ERROR(io::MatchAntennaMounts(mounts, sorted, flags.antennas_file).status());
  }
  std::set<std::string> seen;
  for (const std::string& name : options.antenna_names) {
    if (!IsValidId(name, IdKind::kAntenna)) {
      return InvalidArgumentError("antenna \"" + name + "\" is not an antenna name (" +
                                  IdRule(IdKind::kAntenna) + ")");
    }
    if (!seen.insert(name).second) return InvalidArgumentError("antenna \"" + name + "\" twice");
  }
  std::sort(options.antenna_names.begin(), options.antenna_names.end());
  return options;
}

StatusOr<std::optional<SpoolOptions>> SpoolFromFlags(const LiveFlags& flags, const SourceSpec& spec,
                                                     const std::string& robot) {
  if (flags.no_spool) {
    if (!flags.spool_dir.empty()) return InvalidArgumentError("--spool-dir with --no-spool");
    return std::optional<SpoolOptions>();
  }
  SpoolOptions options;
  options.robot = robot;
  if (!flags.spool_dir.empty()) {
    options.dir = flags.spool_dir;
    return std::optional<SpoolOptions>(options);
  }
  if (!spec.live()) return std::optional<SpoolOptions>();
  const char* state = std::getenv("XDG_STATE_HOME");
  const char* home = std::getenv("HOME");
  if (state != nullptr && *state == '/') {
    options.dir = std::filesystem::path(state) / "tagfleet" / ("spool-" + robot);
  } else if (home != nullptr && *home == '/') {
    options.dir = std::filesystem::path(home) / ".local/state/tagfleet" / ("spool-" + robot);
  } else {
    return InvalidArgumentError(
        "a live source spools its messages on the robot: give --spool-dir DIR (neither "
        "XDG_STATE_HOME nor HOME is set for the default), or --no-spool to keep them in memory");
  }
  return std::optional<SpoolOptions>(options);
}

Status WritePortFile(const LiveFlags& flags, const EventSource& source) {
  if (flags.port_file.empty()) return Status::Ok();
  const auto* live = dynamic_cast<const LiveSource*>(&source);
  if (live == nullptr || live->channel() == nullptr) return Status::Ok();
  return io::WriteTextFileAtomically(flags.port_file,
                                     std::to_string(live->channel()->bound_port()) + "\n");
}

}  // namespace tagfleet::agent
