// DATA/mapper.json (docs/mapper.md): parsed, validated, and if accepted written and read back.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "services/mapper/mapper_config.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tagfleet;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  StatusOr<mapper::MapperConfig> config = mapper::MapperConfigFromJson(text, "mapper.json");
  if (!config.ok() || !config->Validate().ok()) return 0;
  // A valid config survives its own round trip unchanged.
  StatusOr<mapper::MapperConfig> again =
      mapper::MapperConfigFromJson(mapper::MapperConfigToJson(*config), "again.json");
  if (!again.ok() || !mapper::ConfigDifferences(*config, *again).empty()) std::abort();
  return 0;
}
