#ifndef TAGFLEET_IO_RFID_JSONL_H_
#define TAGFLEET_IO_RFID_JSONL_H_

#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"
#include "slam/core/fingerprint.h"
#include "slam/core/tag_dictionary.h"

namespace tagfleet::io {

// rfid.jsonl parsed, in file order.
struct RfidLog {
  // The antenna set shared by every inquiry, sorted; fingerprint antenna i is antenna_names[i].
  std::vector<std::string> antenna_names;
  std::vector<slam::Inquiry> inquiries;
  std::vector<int> lines;  // Line number of each inquiry, for later cross-file checks.
};

// One JSON object per line: {"robot":"r1","t":12.5,"reads":{"left":{"<EPC>":3},"right":{}}}.
// Unknown top-level keys are ignored; EPCs are interned into `tags`. Per robot, t strictly
// increases down the file.
[[nodiscard]] StatusOr<RfidLog> ParseRfidJsonl(std::string_view text, const std::string& file_name,
                                               slam::TagDictionary& tags);

// One line per inquiry in the given order: antennas in `antenna_names` order, EPCs sorted, zero
// counts left out and repeated tags summed. Every fingerprint must have one list per antenna and
// only indices of `tags`.
std::string FormatRfidJsonl(const std::vector<std::string>& antenna_names,
                            const std::vector<slam::Inquiry>& inquiries,
                            const slam::TagDictionary& tags);

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_RFID_JSONL_H_
