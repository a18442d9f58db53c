#include "common/cli.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <string>
#include <vector>

namespace tagfleet::cli {
namespace {

using ::testing::HasSubstr;

TEST(ParseLogLevel, AcceptsEveryNameInAnyCase) {
  EXPECT_EQ(ParseLogLevel("trace"), spdlog::level::trace);
  EXPECT_EQ(ParseLogLevel("debug"), spdlog::level::debug);
  EXPECT_EQ(ParseLogLevel("info"), spdlog::level::info);
  EXPECT_EQ(ParseLogLevel("warn"), spdlog::level::warn);
  EXPECT_EQ(ParseLogLevel("error"), spdlog::level::err);
  EXPECT_EQ(ParseLogLevel("off"), spdlog::level::off);
  EXPECT_EQ(ParseLogLevel("INFO"), spdlog::level::info);
  EXPECT_EQ(ParseLogLevel("Warn"), spdlog::level::warn);
  EXPECT_EQ(ParseLogLevel("eRRoR"), spdlog::level::err);
}

TEST(ParseLogLevel, RejectsOtherNames) {
  // spdlog::level::from_str gives "off" for an unknown name, so a typo silenced the logs. Its
  // own aliases (warning, err, critical) are refused too: the accepted names are one list.
  for (const char* name :
       {"verbose", "", "inf", "infos", " info", "warning", "err", "critical", "2"}) {
    EXPECT_EQ(ParseLogLevel(name), std::nullopt) << '"' << name << '"';
  }
}

TEST(LogLevelList, NamesEveryLevel) {
  EXPECT_EQ(LogLevelList(), "trace|debug|info|warn|error|off");
}

// Parses `args` (without the program name) with --log-level added; the exception's message if
// CLI11 refuses them, else "".
std::string ParseArgs(std::vector<std::string> args, spdlog::level::level_enum* level) {
  CLI::App app{"test"};
  AddLogLevelOption(app, level);
  args.insert(args.begin(), "prog");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return "";
}

TEST(AddLogLevelOption, KeepsTheDefaultWhenNotGiven) {
  spdlog::level::level_enum level = spdlog::level::info;
  EXPECT_EQ(ParseArgs({}, &level), "");
  EXPECT_EQ(level, spdlog::level::info);
}

TEST(AddLogLevelOption, SetsTheLevelInAnyCase) {
  spdlog::level::level_enum level = spdlog::level::info;
  EXPECT_EQ(ParseArgs({"--log-level", "debug"}, &level), "");
  EXPECT_EQ(level, spdlog::level::debug);
  EXPECT_EQ(ParseArgs({"--log-level=WARN"}, &level), "");
  EXPECT_EQ(level, spdlog::level::warn);
  EXPECT_EQ(ParseArgs({"--log-level", "Off"}, &level), "");
  EXPECT_EQ(level, spdlog::level::off);
}

TEST(AddLogLevelOption, RefusesAnUnknownNameNamingTheAcceptedOnes) {
  spdlog::level::level_enum level = spdlog::level::warn;
  const std::string error = ParseArgs({"--log-level", "verbose"}, &level);
  EXPECT_THAT(error, HasSubstr("--log-level"));
  EXPECT_THAT(error, HasSubstr("\"verbose\" is not a log level"));
  EXPECT_THAT(error, HasSubstr("trace, debug, info, warn, error, off"));
  EXPECT_EQ(level, spdlog::level::warn);
}

TEST(AddLogLevelOption, HelpShowsTheNamesAndTheDefault) {
  CLI::App app{"test"};
  spdlog::level::level_enum level = spdlog::level::warn;
  AddLogLevelOption(app, &level);
  const std::string help = app.help();
  EXPECT_THAT(help, HasSubstr("trace|debug|info|warn|error|off"));
  EXPECT_THAT(help, HasSubstr("--log-level LEVEL=warn"));
}

TEST(ExitCodeOf, HelpIsSuccessEveryOtherParseErrorIsUsage) {
  CLI::App app{"test"};
  int n = 0;
  app.add_option("--n", n)->required()->check(CLI::Range(1, 9));
  EXPECT_EQ(kExitOk, 0);
  EXPECT_EQ(kExitFailure, 1);
  EXPECT_EQ(kExitUsage, 2);
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  EXPECT_EQ(ExitCodeOf(app, CLI::CallForHelp()), kExitOk);
  EXPECT_EQ(ExitCodeOf(app, CLI::CallForVersion()), kExitOk);
  EXPECT_EQ(ExitCodeOf(app, CLI::RequiredError("--n")), kExitUsage);           // CLI11: 106
  EXPECT_EQ(ExitCodeOf(app, CLI::ValidationError("--n", "bad")), kExitUsage);  // CLI11: 105
  EXPECT_EQ(ExitCodeOf(app, CLI::ExtrasError({"--bogus"})), kExitUsage);
  testing::internal::GetCapturedStderr();
  testing::internal::GetCapturedStdout();
}

TEST(Parse, ReturnsNothingToGoOnOrTheExitCode) {
  auto run = [](std::vector<std::string> args) -> std::optional<int> {
    CLI::App app{"test"};
    int n = 0;
    app.add_option("--n", n)->required()->check(CLI::Range(1, 9));
    args.insert(args.begin(), "prog");
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    return Parse(app, static_cast<int>(argv.size()), argv.data());
  };
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  EXPECT_EQ(run({"--n", "3"}), std::nullopt);
  EXPECT_EQ(run({}), kExitUsage);
  EXPECT_EQ(run({"--n", "abc"}), kExitUsage);
  EXPECT_EQ(run({"--n", "10"}), kExitUsage);
  EXPECT_EQ(run({"--n", "3", "--bogus"}), kExitUsage);
  EXPECT_EQ(run({"--help"}), kExitOk);
  testing::internal::GetCapturedStderr();
  testing::internal::GetCapturedStdout();
}

// Parses `args` with an app that has --period-s and its deprecated spelling --period-ms.
struct RenamedApp {
  CLI::App app{"test"};
  double period_s = 1.0;
  CLI::Option* current = nullptr;
  RenamedApp() {
    current = app.add_option("--period-s", period_s, "period");
    AddDeprecatedName(app, current, "--period-ms",
                      [](const std::string& ms) { return std::to_string(std::stod(ms) / 1000.0); });
  }
  void Parse(std::vector<std::string> args) {
    args.insert(args.begin(), "prog");
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    app.parse(static_cast<int>(argv.size()), argv.data());
  }
};

TEST(AddDeprecatedName, TheOldSpellingSetsTheNewOptionWithItsUnitAndWarns) {
  RenamedApp r;
  testing::internal::CaptureStderr();
  r.Parse({"--period-ms", "250"});
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_DOUBLE_EQ(r.period_s, 0.25);
  EXPECT_EQ(r.current->count(), 1u);  // Counts as given, like the new spelling.
  EXPECT_THAT(err, HasSubstr("--period-ms is deprecated"));
  EXPECT_THAT(err, HasSubstr("use --period-s"));
}

TEST(AddDeprecatedName, TheNewSpellingDoesNotWarnAndTheOldOneIsHiddenFromHelp) {
  RenamedApp r;
  testing::internal::CaptureStderr();
  r.Parse({"--period-s", "2"});
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_DOUBLE_EQ(r.period_s, 2.0);
  EXPECT_THAT(r.app.help(), testing::Not(HasSubstr("--period-ms")));
}

// An app with --config and two options, parsed from `args` after writing `toml` to a file.
struct ConfigApp {
  CLI::App app{"test"};
  std::string data;
  double period_s = 1.0;
  // One file per test and process: CTest runs the tests of this binary in parallel processes.
  std::string path = ::testing::TempDir() + "cli_config_" +
                     ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
                     std::to_string(getpid()) + ".toml";
  explicit ConfigApp(const std::string& toml) {
    AddConfigFileOption(app);
    app.add_option("--data", data, "data");
    app.add_option("--period-s", period_s, "period");
    std::ofstream(path) << toml;
  }
  std::string Parse(std::vector<std::string> args) {
    args.insert(args.begin(), {"prog", "--config", path});
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    try {
      app.parse(static_cast<int>(argv.size()), argv.data());
    } catch (const CLI::ParseError& e) {
      return e.what();
    }
    return "";
  }
};

TEST(AddConfigFileOption, ReadsTheFileAndFlagsOverrideIt) {
  ConfigApp c("# a comment\ndata = \"/var/lib/x\"\nperiod-s = 2.5\n");
  EXPECT_EQ(c.Parse({"--period-s", "4"}), "");
  EXPECT_EQ(c.data, "/var/lib/x");
  EXPECT_DOUBLE_EQ(c.period_s, 4.0);
}

TEST(AddConfigFileOption, RefusesUnknownKeysAndBadValues) {
  ConfigApp unknown("dta = \"/x\"\n");
  EXPECT_THAT(unknown.Parse({}), HasSubstr("dta"));
  ConfigApp bad("period-s = \"soon\"\n");
  EXPECT_NE(bad.Parse({}), "");
}

}  // namespace
}  // namespace tagfleet::cli
