#ifndef TAGFLEET_COMMON_CLI_H_
#define TAGFLEET_COMMON_CLI_H_

#include <spdlog/common.h>

#include <CLI/CLI.hpp>
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

// The command-line conventions shared by every tagfleet executable: the `tagfleet` CLI, the
// services (tagfleet-mapper, tagfleet-inventory), the robot agent and the test helpers. The exit
// codes are documented in docs/fleet.md ("Exit codes").
namespace tagfleet::cli {

// Exit codes. A program may add its own codes from 3 up (documented with the program), e.g.
// tagfleet-agent's 3 "stopped by a signal before everything was acknowledged".
inline constexpr int kExitOk = 0;  // success, and --help / --version
// A runtime failure: I/O, DDS, a timeout, and input files that are missing or malformed.
inline constexpr int kExitFailure = 1;
// Bad usage: an unknown flag, a missing required option, a value that is invalid on its face
// (out of range, not a number, not an accepted name) or options that contradict each other.
inline constexpr int kExitUsage = 2;

// Prints the parse error as CLI11 does (help and version to stdout, errors to stderr) and returns
// the exit code: kExitOk for --help and --version, kExitUsage for every other parse error,
// whatever CLI11's own code for it (e.g. 105 for a validation error, 106 for a required option).
int ExitCodeOf(const CLI::App& app, const CLI::ParseError& error);

// app.parse(argc, argv); std::nullopt if the program should go on, else the code to exit with
// (ExitCodeOf). Use:  if (auto code = cli::Parse(app, argc, argv)) return *code;
[[nodiscard]] std::optional<int> Parse(CLI::App& app, int argc, char** argv);

// The accepted --log-level names, in order of verbosity; matched case-insensitively.
inline constexpr std::array<std::string_view, 6> kLogLevelNames = {"trace", "debug", "info",
                                                                   "warn",  "error", "off"};

// The level named `name` (any case), or std::nullopt if it is none of kLogLevelNames.
// Unlike spdlog::level::from_str, an unknown name is an error, not "off".
[[nodiscard]] std::optional<spdlog::level::level_enum> ParseLogLevel(std::string_view name);

// "trace|debug|info|warn|error|off"
std::string LogLevelList();

// Adds --log-level to `app`, storing the chosen level in *level (whose value on entry is the
// default shown by --help). A name outside kLogLevelNames is a CLI::ValidationError that names the
// accepted values, so that the program exits with kExitUsage.
CLI::Option* AddLogLevelOption(CLI::App& app, spdlog::level::level_enum* level);

// Adds --config FILE: the program's options read from a TOML file (`name = value`, the long
// option names without the dashes; INI works too), with flags on the command line taking
// precedence. An unknown key or a malformed value is a usage error naming it. deploy/examples/
// holds one file per service.
CLI::Option* AddConfigFileOption(CLI::App& app);

// Keeps `old_name` (e.g. "--loss") working for one release after an option was renamed to
// `current`: the old spelling is hidden from --help, passes its value to `current` (through
// `convert`, if given, for a change of unit, e.g. milliseconds to seconds) and prints a warning
// to stderr naming the new spelling. docs/fleet.md, "Flag names", lists the renamed options.
CLI::Option* AddDeprecatedName(CLI::App& app, CLI::Option* current, const std::string& old_name,
                               std::function<std::string(const std::string&)> convert = nullptr);

}  // namespace tagfleet::cli

#endif  // TAGFLEET_COMMON_CLI_H_
