#include "io/antennas_csv.h"

#include <algorithm>
#include <map>

#include "common/identifier.h"
#include "io/csv_reader.h"
#include "io/number_format.h"
#include "io/parse_error.h"
#include "slam/similarity/antenna_mirror.h"

namespace tagfleet::io {
namespace {

enum Column : size_t { kAntenna, kX, kY, kYaw, kMirror };

}  // namespace

StatusOr<std::vector<AntennaMount>> ParseAntennasCsv(std::string_view text,
                                                     const std::string& file_name) {
  CsvReader reader(text, file_name);
  TAGFLEET_RETURN_IF_ERROR(reader.ReadHeader({"antenna", "x", "y", "yaw", "mirror"}));
  std::vector<AntennaMount> mounts;
  while (true) {
    TAGFLEET_ASSIGN_OR_RETURN(const bool more, reader.NextRow());
    if (!more) break;
    AntennaMount m;
    m.antenna = reader.Field(kAntenna);
    m.mirror = reader.Field(kMirror);
    for (const size_t c : {kAntenna, kMirror}) {
      const std::string& name = c == kAntenna ? m.antenna : m.mirror;
      if (!IsValidId(name, IdKind::kAntenna))
        return reader.Error(c, QuoteForMessage(name) + " is not an antenna name (" +
                                   IdRule(IdKind::kAntenna) + ")");
    }
    TAGFLEET_ASSIGN_OR_RETURN(m.x_m, reader.RangedDouble(kX, ValueKind::kCoordinate));
    TAGFLEET_ASSIGN_OR_RETURN(m.y_m, reader.RangedDouble(kY, ValueKind::kCoordinate));
    TAGFLEET_ASSIGN_OR_RETURN(m.yaw_rad, reader.RangedDouble(kYaw, ValueKind::kAngle));
    mounts.push_back(std::move(m));
  }
  return mounts;
}

std::string FormatAntennasCsv(const std::vector<AntennaMount>& mounts) {
  std::string out = "antenna,x,y,yaw,mirror\n";
  for (const auto& m : mounts) {
    out += m.antenna;
    for (double v : {m.x_m, m.y_m, m.yaw_rad}) {
      out += ',';
      AppendDouble(out, v);
    }
    out += ',' + m.mirror + '\n';
  }
  return out;
}

StatusOr<std::vector<AntennaMount>> MatchAntennaMounts(
    std::vector<AntennaMount> mounts, const std::vector<std::string>& antenna_names,
    const std::string& where) {
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < antenna_names.size(); ++i) index.emplace(antenna_names[i], i);
  std::vector<AntennaMount> sorted(antenna_names.size());
  std::vector<bool> seen(antenna_names.size(), false);
  for (auto& m : mounts) {
    const auto it = index.find(m.antenna);
    if (it == index.end())
      return InvalidArgumentError(where + ": antenna \"" + m.antenna + "\" is not an antenna of " +
                                  kRfidFile);
    if (seen[it->second])
      return InvalidArgumentError(where + ": antenna \"" + m.antenna + "\" listed twice");
    if (!index.contains(m.mirror))
      return InvalidArgumentError(where + ": antenna \"" + m.antenna + "\" mirrors \"" + m.mirror +
                                  "\", which is not an antenna of " + kRfidFile);
    seen[it->second] = true;
    sorted[it->second] = std::move(m);
  }
  for (size_t i = 0; i < seen.size(); ++i)
    if (!seen[i])
      return InvalidArgumentError(where + ": antenna \"" + antenna_names[i] + "\" of " + kRfidFile +
                                  " has no row");
  for (const auto& m : sorted) {
    const AntennaMount& other = sorted[index.at(m.mirror)];
    if (other.mirror != m.antenna)
      return InvalidArgumentError(where + ": antenna \"" + m.antenna + "\" mirrors \"" + m.mirror +
                                  "\", but \"" + m.mirror + "\" mirrors \"" + other.mirror +
                                  "\"; mirroring must be mutual");
  }
  return sorted;
}

StatusOr<std::vector<uint32_t>> MirrorPartners(const std::vector<AntennaMount>& mounts,
                                               const std::vector<std::string>& antenna_names) {
  if (mounts.empty())
    return FailedPreconditionError(std::string("the dataset has no ") + kAntennasFile +
                                   ", so its antennas cannot be paired for opposite-direction "
                                   "matching");
  if (mounts.size() != antenna_names.size())
    return InvalidArgumentError(std::string(kAntennasFile) + " lists " +
                                std::to_string(mounts.size()) + " antennas, the dataset has " +
                                std::to_string(antenna_names.size()));
  std::vector<uint32_t> partner(mounts.size());
  for (size_t a = 0; a < mounts.size(); ++a) {
    const auto it = std::find(antenna_names.begin(), antenna_names.end(), mounts[a].mirror);
    if (it == antenna_names.end() || mounts[a].antenna != antenna_names[a])
      return InvalidArgumentError(std::string(kAntennasFile) +
                                  ": rows are not the dataset's antennas in order");
    partner[a] = static_cast<uint32_t>(it - antenna_names.begin());
  }
  if (const Status s = slam::AntennaMirror::Validate(partner); !s.ok())
    return FailedPreconditionError(std::string(kAntennasFile) + ": " + s.message());
  return partner;
}

}  // namespace tagfleet::io
