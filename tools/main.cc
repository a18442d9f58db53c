#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <map>

#include "common/cli.h"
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
  spdlog::level::level_enum log_level = spdlog::level::info;
  tagfleet::cli::AddLogLevelOption(app, &log_level);

  auto& registry = CommandRegistry();
  std::sort(registry.begin(), registry.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  std::map<CLI::App*, std::function<int()>> runners;
  for (const auto& entry : registry) {
    CLI::App* sub = app.add_subcommand(entry.name);
    runners[sub] = entry.setup(*sub);
  }

  // --help and --version give 0, every other parse error is a usage error (exit code 2).
  if (const auto exit_code = tagfleet::cli::Parse(app, argc, argv)) return *exit_code;
  // stdout carries each command's result (tables, --json documents); log lines go to stderr so
  // that `tagfleet X --json | jq` always reads one clean document.
  spdlog::set_default_logger(spdlog::stderr_color_mt("tagfleet"));
  spdlog::set_level(log_level);
  spdlog::set_pattern("%^[%L]%$ %v");
  for (auto& [sub, run] : runners) {
    if (sub->parsed()) return run();
  }
  return tagfleet::cli::kExitUsage;
}
