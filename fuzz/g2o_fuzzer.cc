// g2o and TORO pose-graph files (docs/pose-graph.md), parsed and, if accepted, evaluated.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "io/g2o_format.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  tagfleet::StatusOr<tagfleet::io::PoseGraphFile> file =
      tagfleet::io::ParsePoseGraph(text, "graph.g2o");
  if (!file.ok()) return 0;
  // Within the documented value ranges every accepted graph has a finite chi^2.
  if (!std::isfinite(tagfleet::slam::TotalChi2(file->graph))) std::abort();
  (void)tagfleet::io::FormatG2o(file->graph);
  return 0;
}
