#ifndef TAGFLEET_IO_ANTENNAS_CSV_H_
#define TAGFLEET_IO_ANTENNAS_CSV_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"
#include "io/dataset.h"

namespace tagfleet::io {

// antennas.csv: antenna,x,y,yaw,mirror; one row per antenna of rfid.jsonl, position in m and
// boresight in rad in the robot frame, mirror the name of the antenna that sees the same side on a
// pass in the opposite direction (docs/dataset-format.md).
[[nodiscard]] StatusOr<std::vector<AntennaMount>> ParseAntennasCsv(std::string_view text,
                                                                   const std::string& file_name);
std::string FormatAntennasCsv(const std::vector<AntennaMount>& mounts);

// `mounts` sorted into `antenna_names` order after checking that they name exactly those
// antennas, once each, and that mirroring is mutual. `where` prefixes messages.
[[nodiscard]] StatusOr<std::vector<AntennaMount>> MatchAntennaMounts(
    std::vector<AntennaMount> mounts, const std::vector<std::string>& antenna_names,
    const std::string& where);

// Per antenna of `antenna_names` (mounts in that order), the index of its mirror. Fails, saying
// why, when the antennas cannot be paired: no antennas.csv, or every antenna mirrors itself.
[[nodiscard]] StatusOr<std::vector<uint32_t>> MirrorPartners(
    const std::vector<AntennaMount>& mounts, const std::vector<std::string>& antenna_names);

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_ANTENNAS_CSV_H_
