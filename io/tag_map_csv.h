#ifndef TAGFLEET_IO_TAG_MAP_CSV_H_
#define TAGFLEET_IO_TAG_MAP_CSV_H_

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"
#include "slam/core/epc.h"
#include "slam/core/tag_state.h"

// A tag map as CSV: tags_estimated.csv of `tagfleet evaluate`, `map-tags`, `export` and the
// mapper's data directory, which the inventory service loads:
//   epc,x,y,cov_xx,cov_xy,cov_yy,n_reads,last_seen,robot,modes,state
// map frame, m and m²; n_reads ≥ 1 detections; last_seen ≥ 0 s; robot, modes and state optional
// when read (files written before the state column read as present). Columns are found by name
// (extra columns are ignored), '#' lines and blank lines are skipped.
//
// The state column holds a slam::TagState name (slam/core/tag_state.h). The mapping pass writes
// `present` (its reads place it) or `unplaced` (too weakly observed to place,
// slam::TagEstimate::unplaced: x, y and the covariance are still its best estimate, and every
// statistic counts it there); the reader takes every name of the vocabulary.
namespace tagfleet::io {

struct TagMapRow {
  slam::Epc epc;
  double x_m = 0.0, y_m = 0.0;
  double cov_xx_m2 = 0.0, cov_xy_m2 = 0.0, cov_yy_m2 = 0.0;
  int64_t n_reads = 0;
  double last_seen_s = 0.0;
  std::string last_robot;
  int num_modes = 1;  // Modes of the position posterior (> 1: the tag may be in several places).
  slam::TagState state = slam::TagState::kPresent;

  bool operator==(const TagMapRow&) const = default;
};

struct TagMapCsvOptions {
  // last_robot of every row when the file has no robot column (a robot id).
  std::string default_robot = "unknown";
};

// Every error names the file, the line and the field. Each EPC at most once (either case).
[[nodiscard]] StatusOr<std::vector<TagMapRow>> ParseTagMapCsv(std::string_view text,
                                                              const std::string& file_name,
                                                              const TagMapCsvOptions& options = {});
[[nodiscard]] StatusOr<std::vector<TagMapRow>> ReadTagMapCsv(const std::filesystem::path& path,
                                                             const TagMapCsvOptions& options = {});

// Every column; numbers in the shortest form that reads back exactly.
std::string FormatTagMapCsv(const std::vector<TagMapRow>& rows);
// Written atomically.
[[nodiscard]] Status WriteTagMapCsv(const std::filesystem::path& path,
                                    const std::vector<TagMapRow>& rows);

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_TAG_MAP_CSV_H_
