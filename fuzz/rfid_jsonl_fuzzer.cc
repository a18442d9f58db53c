// rfid.jsonl (docs/dataset-format.md): one JSON inquiry per line.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "io/rfid_jsonl.h"
#include "slam/core/tag_dictionary.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  tagfleet::slam::TagDictionary tags;
  (void)tagfleet::io::ParseRfidJsonl(text, "rfid.jsonl", tags);
  return 0;
}
