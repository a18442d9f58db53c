#include "common/cli.h"

#include <cctype>
#include <cstdio>
#include <utility>

namespace tagfleet::cli {
namespace {

constexpr std::array<spdlog::level::level_enum, kLogLevelNames.size()> kLogLevels = {
    spdlog::level::trace, spdlog::level::debug, spdlog::level::info,
    spdlog::level::warn,  spdlog::level::err,   spdlog::level::off};

bool EqualsIgnoringCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  }
  return true;
}

std::string LogLevelName(spdlog::level::level_enum level) {
  for (size_t i = 0; i < kLogLevels.size(); ++i) {
    if (kLogLevels[i] == level) return std::string(kLogLevelNames[i]);
  }
  return std::string(spdlog::level::to_string_view(level).data(),
                     spdlog::level::to_string_view(level).size());
}

}  // namespace

int ExitCodeOf(const CLI::App& app, const CLI::ParseError& error) {
  return app.exit(error) == 0 ? kExitOk : kExitUsage;
}

std::optional<int> Parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return ExitCodeOf(app, e);
  }
  return std::nullopt;
}

std::optional<spdlog::level::level_enum> ParseLogLevel(std::string_view name) {
  for (size_t i = 0; i < kLogLevelNames.size(); ++i) {
    if (EqualsIgnoringCase(name, kLogLevelNames[i])) return kLogLevels[i];
  }
  return std::nullopt;
}

std::string LogLevelList() {
  std::string list;
  for (std::string_view name : kLogLevelNames) {
    if (!list.empty()) list += '|';
    list += name;
  }
  return list;
}

CLI::Option* AddLogLevelOption(CLI::App& app, spdlog::level::level_enum* level) {
  const CLI::Validator valid(
      [](std::string& value) -> std::string {
        if (ParseLogLevel(value)) return {};
        std::string names;
        for (std::string_view name : kLogLevelNames) {
          if (!names.empty()) names += ", ";
          names += name;
        }
        return "\"" + value + "\" is not a log level; use one of " + names + " (any case)";
      },
      "", "log level");
  return app
      .add_option_function<std::string>(
          "--log-level", [level](const std::string& value) { *level = *ParseLogLevel(value); },
          "Log level: " + LogLevelList() + " (any case)")
      ->type_name("LEVEL")
      ->check(valid)
      ->default_str(LogLevelName(*level));
}

CLI::Option* AddConfigFileOption(CLI::App& app) {
  app.allow_config_extras(false);
  return app
      .set_config("--config", "",
                  "Read options from this TOML file (long option names without the dashes, "
                  "e.g. data = \"/var/lib/tagfleet/data\"); command-line flags override it")
      ->type_name("FILE")
      ->check(CLI::ExistingFile);
}

CLI::Option* AddDeprecatedName(CLI::App& app, CLI::Option* current, const std::string& old_name,
                               std::function<std::string(const std::string&)> convert) {
  const std::string new_name = current->get_name();
  return app
      .add_option_function<std::string>(
          old_name,
          [current, old_name, new_name, convert](const std::string& value) {
            std::fprintf(stderr,
                         "warning: %s is deprecated and goes away in the next release; use %s\n",
                         old_name.c_str(), new_name.c_str());
            current->add_result(convert ? convert(value) : value);
            current->run_callback();
          },
          "Deprecated spelling of " + new_name)
      ->group("");
}

}  // namespace tagfleet::cli
