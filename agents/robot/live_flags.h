#ifndef TAGFLEET_AGENTS_ROBOT_LIVE_FLAGS_H_
#define TAGFLEET_AGENTS_ROBOT_LIVE_FLAGS_H_

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "agents/robot/event_source.h"
#include "agents/robot/live_source.h"
#include "agents/robot/source_spec.h"
#include "agents/robot/spool.h"
#include "common/status.h"

namespace tagfleet::agent {

// tagfleet-agent's flags for live sources and the spool (docs/live-robots.md).
struct LiveFlags {
  std::string antennas;       // --antennas left,right
  std::string antennas_file;  // --antennas-file antennas.csv
  double max_skew_s = 2.0;
  std::string spool_dir;
  bool no_spool = false;
  std::string port_file;
};

void AddLiveFlags(CLI::App& app, LiveFlags* flags);

// The live source's options from --antennas / --antennas-file and --max-skew-s. kInvalidArgument
// for contradicting or malformed flags; a missing or malformed antenna file is kNotFound /
// kInvalidArgument from its reader, named in the message.
[[nodiscard]] StatusOr<LiveSourceOptions> LiveOptionsFromFlags(const LiveFlags& flags,
                                                               const SourceSpec& spec);

// Where to spool: --spool-dir, else for a live source the default
// ${XDG_STATE_HOME:-$HOME/.local/state}/tagfleet/spool-ROBOT, else none. --no-spool turns it
// off. kInvalidArgument when a live source has no spool location and --no-spool is not given.
[[nodiscard]] StatusOr<std::optional<SpoolOptions>> SpoolFromFlags(const LiveFlags& flags,
                                                                   const SourceSpec& spec,
                                                                   const std::string& robot);

// Writes the port a tcp: source listens on to --port-file (atomically), if given.
[[nodiscard]] Status WritePortFile(const LiveFlags& flags, const EventSource& source);

}  // namespace tagfleet::agent

#endif  // TAGFLEET_AGENTS_ROBOT_LIVE_FLAGS_H_
