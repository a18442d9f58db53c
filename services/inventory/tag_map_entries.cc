#include "services/inventory/tag_map_entries.h"

namespace tagfleet::inventory {

transport::TagMapEntryMsg ToTagMapEntry(const io::TagMapRow& row, uint64_t map_version) {
  transport::TagMapEntryMsg e;
  e.epc = row.epc;
  e.x_m = row.x_m;
  e.y_m = row.y_m;
  e.cov_xx_m2 = row.cov_xx_m2;
  e.cov_xy_m2 = row.cov_xy_m2;
  e.cov_yy_m2 = row.cov_yy_m2;
  // The reader keeps n_reads within 1..2^32-1.
  e.n_reads = static_cast<uint32_t>(row.n_reads);
  e.last_seen_s = row.last_seen_s;
  e.last_robot = row.last_robot;
  e.map_version = map_version;
  e.state = row.state;
  return e;
}

io::TagMapRow ToTagMapRow(const transport::TagMapEntryMsg& e) {
  io::TagMapRow r;
  r.epc = e.epc;
  r.x_m = e.x_m;
  r.y_m = e.y_m;
  r.cov_xx_m2 = e.cov_xx_m2;
  r.cov_xy_m2 = e.cov_xy_m2;
  r.cov_yy_m2 = e.cov_yy_m2;
  r.n_reads = e.n_reads;
  r.last_seen_s = e.last_seen_s;
  r.last_robot = e.last_robot;
  r.state = e.state;
  return r;
}

std::vector<transport::TagMapEntryMsg> ToTagMapEntries(const std::vector<io::TagMapRow>& rows,
                                                       uint64_t map_version) {
  std::vector<transport::TagMapEntryMsg> entries;
  entries.reserve(rows.size());
  for (const io::TagMapRow& r : rows) entries.push_back(ToTagMapEntry(r, map_version));
  return entries;
}

}  // namespace tagfleet::inventory
