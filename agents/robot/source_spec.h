#ifndef TAGFLEET_AGENTS_ROBOT_SOURCE_SPEC_H_
#define TAGFLEET_AGENTS_ROBOT_SOURCE_SPEC_H_

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "agents/robot/event_source.h"
#include "agents/robot/live_source.h"
#include "common/status.h"

namespace tagfleet::agent {

// --source: "sim:SCENARIO[:SEED]" (seed 1 if omitted), "replay:DATASET_DIR", or a live stream
// (docs/live-robots.md): "stdin:", "unix:PATH" or "tcp:HOST:PORT" (HOST an address or name,
// [IPv6] in brackets; PORT 0 = any free port).
struct SourceSpec {
  enum class Kind { kSim, kReplay, kStdin, kUnix, kTcp };
  Kind kind = Kind::kSim;
  std::string scenario;  // kSim
  uint64_t seed = 1;     // kSim
  std::string dataset;   // kReplay
  std::string path;      // kUnix
  std::string host;      // kTcp
  uint16_t port = 0;     // kTcp

  bool live() const { return kind == Kind::kStdin || kind == Kind::kUnix || kind == Kind::kTcp; }
};

// kInvalidArgument with a message that shows the accepted forms.
[[nodiscard]] StatusOr<SourceSpec> ParseSourceSpec(std::string_view text);

// Opens the source for one robot: reads the dataset, runs the simulator, or opens the live
// stream with `live` (its robot is set to `robot`; antenna_names must not be empty).
[[nodiscard]] StatusOr<std::unique_ptr<EventSource>> OpenSource(const SourceSpec& spec,
                                                                const std::string& robot,
                                                                LiveSourceOptions live = {});

}  // namespace tagfleet::agent

#endif  // TAGFLEET_AGENTS_ROBOT_SOURCE_SPEC_H_
