#ifndef TAGFLEET_METHOD_METHOD_CONFIG_SCHEMA_H_
#define TAGFLEET_METHOD_METHOD_CONFIG_SCHEMA_H_

#include <string_view>

#include "method/config_schema.h"
#include "method/method_config.h"

namespace tagfleet::method {

// The fields of MethodConfig: keys of mapper.json, flags of `tagfleet evaluate` and
// `tagfleet-mapper` (and the checks of `tagfleet sweep`'s grids).
const ConfigSchema<MethodConfig>& MethodConfigSchema();
// The field with `key`; aborts on an unknown key (a programmer error).
const ConfigField<MethodConfig>& MethodConfigField(std::string_view key);

// The single-value flags of the method, as evaluate and the mapper take them, with the
// deprecated spellings of AddDeprecatedMethodNames.
void AddMethodFlags(CLI::App& app, MethodConfig& config, AddedFlags& added);
// The method flags' names of the previous release, still accepted with a warning: --loss (now
// --loop-closure-loss). For apps that add the method flags through a larger schema.
void AddDeprecatedMethodNames(CLI::App& app);

}  // namespace tagfleet::method

#endif  // TAGFLEET_METHOD_METHOD_CONFIG_SCHEMA_H_
