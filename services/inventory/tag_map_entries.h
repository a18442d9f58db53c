#ifndef TAGFLEET_SERVICES_INVENTORY_TAG_MAP_ENTRIES_H_
#define TAGFLEET_SERVICES_INVENTORY_TAG_MAP_ENTRIES_H_

#include <cstdint>
#include <vector>

#include "io/tag_map_csv.h"
#include "transport/messages.h"

// Rows of a tag map file (io/tag_map_csv.h) as the entries the inventory serves.
namespace tagfleet::inventory {

transport::TagMapEntryMsg ToTagMapEntry(const io::TagMapRow& row, uint64_t map_version);
// The inverse (one mode: entries carry no mode count).
io::TagMapRow ToTagMapRow(const transport::TagMapEntryMsg& entry);
std::vector<transport::TagMapEntryMsg> ToTagMapEntries(const std::vector<io::TagMapRow>& rows,
                                                       uint64_t map_version);

}  // namespace tagfleet::inventory

#endif  // TAGFLEET_SERVICES_INVENTORY_TAG_MAP_ENTRIES_H_
