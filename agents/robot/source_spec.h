#ifndef TAGFLEET_AGENTS_ROBOT_SOURCE_SPEC_H_
#define TAGFLEET_AGENTS_ROBOT_SOURCE_SPEC_H_

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "agents/robot/event_source.h"
#include "common/status.h"

namespace tagfleet::agent {

// --source: "sim:SCENARIO[:SEED]" (seed 1 if omitted) or "replay:DATASET_DIR".
struct SourceSpec {
  enum class Kind { kSim, kReplay };
  Kind kind = Kind::kSim;
  std::string scenario;  // kSim
  uint64_t seed = 1;     // kSim
  std::string dataset;   // kReplay
};

// kInvalidArgument with a message that shows the accepted forms.
[[nodiscard]] StatusOr<SourceSpec> ParseSourceSpec(std::string_view text);

// Opens the source for one robot: reads the dataset or runs the simulator.
[[nodiscard]] StatusOr<std::unique_ptr<EventSource>> OpenSource(const SourceSpec& spec,
                                                                const std::string& robot);

}  // namespace tagfleet::agent

#endif  // TAGFLEET_AGENTS_ROBOT_SOURCE_SPEC_H_
