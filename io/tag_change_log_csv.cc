#include "io/tag_change_log_csv.h"

#include "io/number_format.h"
#include "io/text_file.h"

namespace tagfleet::io {

std::string FormatTagChangeLogCsv(const std::vector<TagChangeLogRow>& rows) {
  std::string out = std::string(kTagChangeLogHeader) + "\n";
  for (const TagChangeLogRow& r : rows) {
    const slam::TagChange& c = r.change;
    const bool has_old = slam::HasOldPosition(c.kind), has_new = slam::HasNewPosition(c.kind);
    out += std::to_string(c.seq) + "," + FormatDouble(c.detected_s) + "," +
           FormatDouble(c.change_s) + "," + r.epc.ToString() + "," +
           slam::TagChangeKindName(c.kind) + "," + (has_old ? FormatDouble(c.old_x_m) : "") + "," +
           (has_old ? FormatDouble(c.old_y_m) : "") + "," +
           (has_new ? FormatDouble(c.new_x_m) : "") + "," +
           (has_new ? FormatDouble(c.new_y_m) : "") + "\n";
  }
  return out;
}

Status WriteTagChangeLogCsv(const std::filesystem::path& path,
                            const std::vector<TagChangeLogRow>& rows) {
  return WriteTextFileAtomically(path, FormatTagChangeLogCsv(rows));
}

}  // namespace tagfleet::io
