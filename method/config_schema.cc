#include "method/config_schema.h"

#include <fmt/format.h>

namespace tagfleet::method {

std::string JsonText(const nlohmann::ordered_json& value) {
  if (value.is_string()) return value.get<std::string>();
  if (value.is_number_float()) return fmt::format("{}", value.get<double>());
  if (value.is_array()) {
    std::string s;
    for (size_t i = 0; i < value.size(); ++i) s += (i ? "," : "") + JsonText(value[i]);
    return s;
  }
  return value.dump();
}

std::set<std::string> AddedFlags::Given() const {
  std::set<std::string> given;
  for (const auto& [key, option] : options)
    if (option != nullptr && option->count() > 0) given.insert(key);
  return given;
}

}  // namespace tagfleet::method
