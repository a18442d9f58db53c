#include "agents/robot/source_spec.h"

#include <algorithm>
#include <charconv>

#include "agents/robot/dataset_source.h"
#include "sim/scenarios.h"

namespace tagfleet::agent {
namespace {

constexpr char kForms[] = "expected sim:SCENARIO[:SEED] or replay:DATASET_DIR";

std::string ScenarioList() {
  std::string list;
  for (const auto& n : sim::ScenarioNames()) list += (list.empty() ? "" : ", ") + n;
  return list;
}

}  // namespace

StatusOr<SourceSpec> ParseSourceSpec(std::string_view text) {
  const std::string quoted = "--source \"" + std::string(text) + "\": ";
  SourceSpec spec;
  if (text.starts_with("replay:")) {
    spec.kind = SourceSpec::Kind::kReplay;
    spec.dataset = std::string(text.substr(7));
    if (spec.dataset.empty()) return InvalidArgumentError(quoted + "no dataset folder; " + kForms);
    return spec;
  }
  if (text.starts_with("sim:")) {
    spec.kind = SourceSpec::Kind::kSim;
    std::string_view rest = text.substr(4);
    const size_t colon = rest.find(':');
    spec.scenario = std::string(rest.substr(0, colon));
    const std::vector<std::string> names = sim::ScenarioNames();
    if (std::find(names.begin(), names.end(), spec.scenario) == names.end()) {
      return InvalidArgumentError(quoted + "unknown scenario \"" + spec.scenario +
                                  "\" (known: " + ScenarioList() + ")");
    }
    if (colon != std::string_view::npos) {
      const std::string_view seed = rest.substr(colon + 1);
      const auto [end, ec] = std::from_chars(seed.data(), seed.data() + seed.size(), spec.seed);
      if (seed.empty() || ec != std::errc() || end != seed.data() + seed.size()) {
        return InvalidArgumentError(quoted + "seed \"" + std::string(seed) +
                                    "\" is not a non-negative integer");
      }
    }
    return spec;
  }
  return InvalidArgumentError(quoted + kForms);
}

StatusOr<std::unique_ptr<EventSource>> OpenSource(const SourceSpec& spec,
                                                  const std::string& robot) {
  if (spec.kind == SourceSpec::Kind::kReplay) return OpenReplaySource(spec.dataset, robot);
  return OpenSimSource(spec.scenario, spec.seed, robot);
}

}  // namespace tagfleet::agent
