// tagfleet-mapper as its own process, SIGKILLed while a publisher streams into it, then
// restarted on the same data directory: every acknowledged message survives, the publisher
// resends from the new incarnation's watermark, and the run completes with every inquiry exactly
// once.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "io/pose_csv.h"
#include "services/mapper/data_dir.h"
#include "services/mapper/mapper_core.h"
#include "services/mapper/testing/fleet_client.h"
#include "services/mapper/testing/synthetic_fleet.h"
#include "services/mapper/testing/test_dirs.h"

namespace tagfleet::mapper {
namespace {

using std::chrono::milliseconds;
constexpr milliseconds kTimeout{20000};

class MapperProcess {
 public:
  explicit MapperProcess(std::vector<std::string> args) {
    // The build's own executable; TAGFLEET_BIN_DIR overrides it.
    const char* bin = std::getenv("TAGFLEET_BIN_DIR");
    const std::string exe =
        bin ? std::string(bin) + "/tagfleet-mapper" : std::string(TAGFLEET_MAPPER_EXE);
    pid_ = fork();
    if (pid_ == 0) {
      std::vector<char*> argv;
      argv.push_back(const_cast<char*>(exe.c_str()));
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(exe.c_str(), argv.data());
      std::perror(("exec " + exe).c_str());
      _exit(127);
    }
  }
  ~MapperProcess() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  void Kill() {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }
  // Exit code after SIGTERM, or -1 on a timeout.
  int Terminate(milliseconds timeout) {
    kill(pid_, SIGTERM);
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    int status = 0;
    while (std::chrono::steady_clock::now() < deadline) {
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(milliseconds(20));
    }
    return -1;
  }
  bool running() const { return pid_ > 0 && waitpid(pid_, nullptr, WNOHANG) == 0; }

 private:
  pid_t pid_ = -1;
};

TEST(MapperKillTest, AcknowledgedDataSurviveSigkill) {
  testing::TempDir dir("mapper-kill");
  testing::SyntheticFleetOptions o;
  o.robots = 2;
  o.duration_s = 60.0;
  const testing::SyntheticFleet fleet = testing::MakeSyntheticFleet(o);
  const std::string data = (dir.path() / "data").string();
  const std::string calibration = testing::WriteSyntheticCalibration(dir.path());
  const int domain = 1 + getpid() % 200;
  const std::string partition = "mapper-kill-" + std::to_string(getpid());
  std::vector<std::string> common = {
      "--data",      data,      "--domain",           std::to_string(domain),
      "--partition", partition, "--sync-interval-ms", "5",
      "--log-level", "warn"};
  auto args = common;
  args.insert(args.end(), {"--calibration", calibration});

  auto client = testing::FleetClient::Create(domain, partition, &fleet.tags);
  ASSERT_TRUE(client.ok()) << client.status().ToString();
  auto& c = **client;

  auto mapper = std::make_unique<MapperProcess>(args);
  ASSERT_TRUE(c.WaitForMapper(kTimeout).ok());
  // Stream both robots, step by step, and kill the mapper once a good part is acknowledged,
  // while messages are still in flight.
  std::vector<size_t> sent(fleet.robots.size(), 0);
  auto publish_step = [&](size_t steps) {
    for (size_t k = 0; k < steps; ++k)
      for (size_t r = 0; r < fleet.robots.size(); ++r) {
        const auto& msgs = fleet.robots[r].messages;
        for (int j = 0; j < 2 && sent[r] < msgs.size(); ++j)
          ASSERT_TRUE(c.Publish(msgs[sent[r]++]).ok());
      }
  };
  const uint64_t target = fleet.robots[0].messages.size() / 3;
  while (true) {
    publish_step(5);
    c.Poll();
    const auto a = c.ack("r1");
    if (a && a->watermark >= target) break;
    ASSERT_LT(sent[0], fleet.robots[0].messages.size()) << "never acknowledged";
    std::this_thread::sleep_for(milliseconds(2));
  }
  publish_step(20);  // In flight when the mapper dies.
  c.Poll();
  std::vector<uint64_t> acked;
  const uint64_t first_incarnation = c.ack("r1")->incarnation;
  for (const auto& r : fleet.robots) acked.push_back(c.ack(r.name) ? c.ack(r.name)->watermark : 0);
  mapper->Kill();

  // Restart on the same directory (the calibration comes from DATA now).
  mapper = std::make_unique<MapperProcess>(common);
  // The restart replays the store and rebuilds the graph before it acknowledges: on a machine
  // busy with other tests that has taken more than kTimeout.
  const auto deadline = std::chrono::steady_clock::now() + 3 * kTimeout;
  for (size_t r = 0; r < fleet.robots.size(); ++r) {
    const std::string& name = fleet.robots[r].name;
    while (true) {
      c.Poll();
      const auto a = c.ack(name);
      if (a && a->incarnation != first_incarnation) break;
      ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "no ack from the restarted mapper";
      std::this_thread::sleep_for(milliseconds(10));
    }
    const uint64_t w = c.ack(name)->watermark;
    EXPECT_GE(w, acked[r]) << name << ": acknowledged data lost";
    sent[r] = w;  // The agent resends everything above the new watermark.
  }
  const uint64_t second_incarnation = c.ack("r1")->incarnation;
  ASSERT_TRUE(c.WaitForMapper(kTimeout).ok());
  while (sent[0] < fleet.robots[0].messages.size() || sent[1] < fleet.robots[1].messages.size())
    publish_step(10);
  // As an agent's outbox does: what stays unacknowledged for a second is sent again from the
  // watermark. On a loaded machine the restarted mapper's readers may match this writer only
  // after the first resends went out (volatile topics: those are gone), leaving a gap.
  const auto ack_deadline = std::chrono::steady_clock::now() + kTimeout;
  std::vector<uint64_t> progress(fleet.robots.size(), 0);
  auto last_progress = std::chrono::steady_clock::now();
  size_t resent_rounds = 0;
  while (true) {
    c.Poll();
    bool all = true;
    for (size_t r = 0; r < fleet.robots.size(); ++r) {
      const auto a = c.ack(fleet.robots[r].name);
      const uint64_t w = a && a->incarnation == second_incarnation ? a->watermark : 0;
      all &= w >= fleet.robots[r].messages.size();
      if (w > progress[r]) {
        progress[r] = w;
        last_progress = std::chrono::steady_clock::now();
      }
    }
    if (all) break;
    ASSERT_LT(std::chrono::steady_clock::now(), ack_deadline)
        << "not everything acknowledged after " << resent_rounds << " resend rounds";
    if (std::chrono::steady_clock::now() - last_progress > std::chrono::seconds(1)) {
      for (size_t r = 0; r < fleet.robots.size(); ++r) {
        const auto& msgs = fleet.robots[r].messages;
        for (size_t i = progress[r]; i < msgs.size(); ++i) ASSERT_TRUE(c.Publish(msgs[i]).ok());
      }
      ++resent_rounds;
      last_progress = std::chrono::steady_clock::now();
    }
    std::this_thread::sleep_for(milliseconds(10));
  }
  EXPECT_EQ(mapper->Terminate(kTimeout), 0) << "SIGTERM: final optimisation and exit 0";

  auto csv = io::ReadPoseCsvFile(std::filesystem::path(data) / "estimated.csv");
  ASSERT_TRUE(csv.ok()) << csv.status().ToString();
  EXPECT_EQ(csv->size(), fleet.inquiries()) << "every inquiry a node, once";
  // The store holds each message exactly once.
  auto setup = LoadDataDir(data);
  ASSERT_TRUE(setup.ok()) << setup.status().ToString();
  CoreOptions options;
  options.sync_interval_s = 0.0;
  auto core = MapperCore::Open(*setup, options);
  ASSERT_TRUE(core.ok()) << core.status().ToString();
  EXPECT_EQ((*core)->recovery().inquiries, fleet.inquiries());
  EXPECT_EQ((*core)->recovery().odometry, fleet.inquiries());
  EXPECT_EQ((*core)->recovery().nodes, fleet.inquiries());
  EXPECT_EQ((*core)->recovery().pipeline_errors, 0u);
}

}  // namespace
}  // namespace tagfleet::mapper
