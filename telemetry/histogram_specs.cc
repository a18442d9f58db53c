#include "telemetry/histogram_specs.h"

#include <array>

namespace tagfleet::telemetry {
namespace {

constexpr std::array kMapper = {histograms::kDetectionSeconds, histograms::kOptimizerRoundSeconds};
constexpr std::array kInventory = {histograms::kQuerySeconds};

}  // namespace

std::span<const HistogramSpec> HistogramsOf(transport::NodeKind kind) {
  switch (kind) {
    case transport::NodeKind::kMapper:
      return kMapper;
    case transport::NodeKind::kInventory:
      return kInventory;
    case transport::NodeKind::kAgent:
    case transport::NodeKind::kTool:
      return {};
  }
  return {};
}

}  // namespace tagfleet::telemetry
