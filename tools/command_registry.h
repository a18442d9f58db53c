#ifndef TAGFLEET_TOOLS_COMMAND_REGISTRY_H_
#define TAGFLEET_TOOLS_COMMAND_REGISTRY_H_

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace tagfleet::tools {

// A subcommand adds itself to `app` and returns the function to run when it is chosen.
// The function returns the process exit code (common/cli.h: 0 success, 1 failure, 2 bad usage;
// a command may add its own from 3 up, e.g. `tagfleet query`'s 3 "tag not seen").
using CommandSetup = std::function<std::function<int()>(CLI::App& app)>;

struct CommandEntry {
  std::string name;
  CommandSetup setup;
};

std::vector<CommandEntry>& CommandRegistry();

// Each *_command.cc defines one static registration:
//   static const CommandRegistration kReg("simulate", [](CLI::App& app) { ... });
struct CommandRegistration {
  CommandRegistration(std::string name, CommandSetup setup) {
    CommandRegistry().push_back({std::move(name), std::move(setup)});
  }
};

}  // namespace tagfleet::tools

#endif  // TAGFLEET_TOOLS_COMMAND_REGISTRY_H_
