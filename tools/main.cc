#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <map>

#include "tools/command_registry.h"

namespace tagfleet::tools {

std::vector<CommandEntry>& CommandRegistry() {
  static std::vector<CommandEntry> registry;
  return registry;
}

}  // namespace tagfleet::tools

int main(int argc, char** argv) {
  using tagfleet::tools::CommandRegistry;
  CLI::App app{
      "tagfleet: RFID fingerprint SLAM for robot fleets.\n"
      "Simulate datasets, calibrate and evaluate loop closure, optimise pose graphs."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "tagfleet 0.1.0");
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "trace|debug|info|warn|error|off")
      ->capture_default_str();

  auto& registry = CommandRegistry();
  std::sort(registry.begin(), registry.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  std::map<CLI::App*, std::function<int()>> runners;
  for (const auto& entry : registry) {
    CLI::App* sub = app.add_subcommand(entry.name);
    runners[sub] = entry.setup(*sub);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // app.exit prints the message; --help and --version give 0, every other parse error is a
    // usage error (exit code 2), whatever CLI11's own code for it.
    return app.exit(e) == 0 ? 0 : 2;
  }
  spdlog::set_level(spdlog::level::from_str(log_level));
  spdlog::set_pattern("%^[%L]%$ %v");
  for (auto& [sub, run] : runners) {
    if (sub->parsed()) return run();
  }
  return 2;
}
