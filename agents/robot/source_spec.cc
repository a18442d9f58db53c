#include "agents/robot/source_spec.h"

#include <algorithm>
#include <charconv>

#include "agents/robot/dataset_source.h"
#include "sim/scenarios.h"

namespace tagfleet::agent {
namespace {

constexpr char kForms[] =
    "expected sim:SCENARIO[:SEED], replay:DATASET_DIR, stdin:, unix:PATH or tcp:HOST:PORT";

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
  if (text == "stdin:" || text == "stdin") {
    spec.kind = SourceSpec::Kind::kStdin;
    return spec;
  }
  if (text.starts_with("unix:")) {
    spec.kind = SourceSpec::Kind::kUnix;
    spec.path = std::string(text.substr(5));
    if (spec.path.empty()) return InvalidArgumentError(quoted + "no socket path; " + kForms);
    return spec;
  }
  if (text.starts_with("tcp:")) {
    spec.kind = SourceSpec::Kind::kTcp;
    const std::string_view rest = text.substr(4);
    const size_t colon = rest.rfind(':');
    if (colon == std::string_view::npos || colon == 0) {
      return InvalidArgumentError(quoted + "expected tcp:HOST:PORT");
    }
    std::string_view host = rest.substr(0, colon);
    if (host.starts_with('[') && host.ends_with(']')) host = host.substr(1, host.size() - 2);
    const std::string_view port = rest.substr(colon + 1);
    unsigned value = 0;
    const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), value);
    if (port.empty() || ec != std::errc() || end != port.data() + port.size() || value > 65535) {
      return InvalidArgumentError(quoted + "port \"" + std::string(port) +
                                  "\" is not a number in 0..65535");
    }
    if (host.empty() || (host.find(':') != std::string_view::npos && !rest.starts_with('['))) {
      return InvalidArgumentError(quoted + "expected tcp:HOST:PORT (an IPv6 address in [])");
    }
    spec.host = std::string(host);
    spec.port = static_cast<uint16_t>(value);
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

StatusOr<std::unique_ptr<EventSource>> OpenSource(const SourceSpec& spec, const std::string& robot,
                                                  LiveSourceOptions live) {
  if (spec.live() && live.antenna_names.empty()) {
    return InvalidArgumentError(
        "a live source needs the antenna names (--antennas or "
        "--antennas-file)");
  }
  std::unique_ptr<StreamChannel> channel;
  switch (spec.kind) {
    case SourceSpec::Kind::kReplay:
      return OpenReplaySource(spec.dataset, robot);
    case SourceSpec::Kind::kSim:
      return OpenSimSource(spec.scenario, spec.seed, robot);
    case SourceSpec::Kind::kStdin: {
      TAGFLEET_ASSIGN_OR_RETURN(channel, StreamChannel::OpenStdin());
      break;
    }
    case SourceSpec::Kind::kUnix: {
      TAGFLEET_ASSIGN_OR_RETURN(channel, StreamChannel::ListenUnix(spec.path));
      break;
    }
    case SourceSpec::Kind::kTcp: {
      TAGFLEET_ASSIGN_OR_RETURN(channel, StreamChannel::ListenTcp(spec.host, spec.port));
      break;
    }
  }
  std::sort(live.antenna_names.begin(), live.antenna_names.end());
  live.robot = robot;
  return std::unique_ptr<EventSource>(new LiveSource(std::move(channel), std::move(live)));
}

}  // namespace tagfleet::agent
