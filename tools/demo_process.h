#ifndef TAGFLEET_TOOLS_DEMO_PROCESS_H_
#define TAGFLEET_TOOLS_DEMO_PROCESS_H_

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "common/status.h"

namespace tagfleet::tools {

// A child process started with posix_spawn, stdout and stderr appended to a log file. The
// destructor stops a child that is still running (SIGTERM, then SIGKILL after a grace period),
// so no child outlives the demo, whatever path it takes out.
class ChildProcess {
 public:
  // `env` entries ("NAME=value") are added to (or replace) the demo's own environment.
  [[nodiscard]] static StatusOr<ChildProcess> Spawn(std::string name,
                                                    const std::vector<std::string>& argv,
                                                    const std::vector<std::string>& env,
                                                    const std::filesystem::path& log);
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&& other) noexcept;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess();

  const std::string& name() const { return name_; }
  pid_t pid() const { return pid_; }
  const std::filesystem::path& log() const { return log_; }

  // Reaps the child if it has exited; true while it runs.
  bool Running();
  // The exit code once it has exited (128 + signal number if a signal ended it).
  std::optional<int> exit_code() const { return exit_code_; }
  // Waits up to `timeout` for the child to exit; its exit code, or nullopt if still running.
  std::optional<int> Wait(std::chrono::milliseconds timeout);
  void Signal(int signal);
  // SIGTERM, wait up to `grace`, then SIGKILL; returns the exit code.
  int Stop(std::chrono::milliseconds grace);

 private:
  ChildProcess(std::string name, pid_t pid, std::filesystem::path log)
      : name_(std::move(name)), pid_(pid), log_(std::move(log)) {}

  std::string name_;
  pid_t pid_ = -1;
  std::filesystem::path log_;
  std::optional<int> exit_code_;
};

// The last `max_lines` lines of a text file (for error messages about a child's log).
std::string TailOfFile(const std::filesystem::path& path, size_t max_lines);

}  // namespace tagfleet::tools

#endif  // TAGFLEET_TOOLS_DEMO_PROCESS_H_
