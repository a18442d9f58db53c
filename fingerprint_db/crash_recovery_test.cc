// Crash test: a child process (fingerprint_db_crash_writer) writes to the store and reports every
// durable watermark; it is SIGKILLed at seeded random moments, including during recovery, sync,
// segment rotation and snapshots. After every kill the database must hold every acknowledged
// message exactly once, with its content, and accept new writes.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "fingerprint_db/db_files.h"
#include "fingerprint_db/fingerprint_store.h"
#include "fingerprint_db/testing/deterministic_records.h"
#include "fingerprint_db/testing/store_fixtures.h"
#include "fingerprint_db/testing/temp_dir.h"

extern char** environ;

namespace tagfleet::db {
namespace {

constexpr uint32_t kTags = 30;  // As in the writer.

std::string WriterPath() {
  if (const char* bin = std::getenv("TAGFLEET_BIN_DIR")) {
    return std::string(bin) + "/fingerprint_db_crash_writer";
  }
  // Run by hand: the writer is built next to this test binary.
  return (std::filesystem::read_symlink("/proc/self/exe").parent_path() /
          "fingerprint_db_crash_writer")
      .string();
}

struct ChildRun {
  std::map<std::string, uint64_t> acked;  // Highest watermark each robot was told.
  bool ready = false;
  int snapshots_finished = 0;
  bool killed_in_snapshot = false;
  std::vector<std::string> errors;
};

// Starts the writer and SIGKILLs it `delay` after it printed READY or, if `from_spawn`, after its
// start (which lands inside its recovery); with `after_snapshot`, `delay` after READY and its
// first finished snapshot. Collects its output, including lines still in the pipe
// after its death: it wrote them, so those acks were sent.
ChildRun RunAndKill(const std::string& dir, uint32_t seed, std::chrono::microseconds delay,
                    bool from_spawn, bool after_snapshot) {
  ChildRun run;
  int fds[2];
  EXPECT_EQ(::pipe2(fds, O_CLOEXEC), 0);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  const std::string writer = WriterPath();
  const std::string seed_arg = std::to_string(seed);
  // 3 robots at 10,000 messages/s: enough traffic for many group commits, rotations and
  // snapshots per run, little enough that recovery and the checks stay fast.
  std::string robots_arg = "3", rate_arg = "10000";
  char* argv[] = {const_cast<char*>(writer.c_str()),
                  const_cast<char*>(dir.c_str()),
                  const_cast<char*>(seed_arg.c_str()),
                  robots_arg.data(),
                  rate_arg.data(),
                  nullptr};
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, writer.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  if (rc != 0) {
    ADD_FAILURE() << "cannot start " << writer << ": " << std::strerror(rc);
    ::close(fds[0]);
    return run;
  }
  std::string out;
  char buf[4096];
  ssize_t n;
  if (!from_spawn) {
    // The machine may be busy: wait for the child's own signal rather than guess its start-up.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    const auto waiting = [&] {
      return out.find("READY\n") == std::string::npos ||
             (after_snapshot && out.find("SNAPSHOT-END\n") == std::string::npos);
    };
    while (waiting() && std::chrono::steady_clock::now() < deadline) {
      pollfd p{fds[0], POLLIN, 0};
      if (::poll(&p, 1, 100) <= 0) continue;
      if ((n = ::read(fds[0], buf, sizeof(buf))) <= 0) break;
      out.append(buf, static_cast<size_t>(n));
    }
  }
  std::this_thread::sleep_for(delay);
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (!(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)) {
    run.errors.push_back("writer exited by itself with status " + std::to_string(status));
  }
  while ((n = ::read(fds[0], buf, sizeof(buf))) > 0) out.append(buf, static_cast<size_t>(n));
  ::close(fds[0]);
  std::istringstream lines(out);
  std::string line;
  while (std::getline(lines, line)) {
    if (lines.eof() && !out.empty() && out.back() != '\n') break;  // A line cut by the kill.
    std::istringstream fields(line);
    std::string kind;
    fields >> kind;
    if (kind == "READY") {
      run.ready = true;
    } else if (kind == "D") {
      std::string robot;
      uint64_t seq = 0;
      fields >> robot >> seq;
      uint64_t& a = run.acked[robot];
      if (seq < a) run.errors.push_back("watermark of " + robot + " went backwards");
      a = std::max(a, seq);
    } else if (kind == "SNAPSHOT-BEGIN") {
      run.killed_in_snapshot = true;
    } else if (kind == "SNAPSHOT-END") {
      run.killed_in_snapshot = false;
      ++run.snapshots_finished;
    } else if (kind == "ERROR") {
      run.errors.push_back(line);
    }
  }
  return run;
}

// Every acknowledged message of `robot` is stored exactly once; contents of seqs from
// `check_content_from` on are compared with what the writer wrote.
void ExpectAcknowledgedPresent(const FingerprintStore& store, const std::string& robot,
                               uint64_t acked, uint64_t check_content_from, int kill) {
  std::map<uint64_t, int> inquiries, odometry, combined;
  store.VisitInquiries(robot, [&](uint64_t seq, const slam::Inquiry& q) {
    ++inquiries[seq];
    if (seq >= check_content_from && q != testing::InquiryFor(robot, seq, kTags)) {
      ADD_FAILURE() << "kill " << kill << ": inquiry content " << seq;
    }
  });
  store.VisitOdometry(robot, [&](uint64_t seq, const slam::OdometrySample& o) {
    ++odometry[seq];
    const slam::OdometrySample want = testing::OdometryFor(robot, seq);
    if (seq >= check_content_from &&
        (o.stamp_s != want.stamp_s || o.pose.x_m != want.pose.x_m || o.pose.y_m != want.pose.y_m ||
         o.pose.theta_rad != want.pose.theta_rad)) {
      ADD_FAILURE() << "kill " << kill << ": odometry content " << seq;
    }
  });
  store.VisitCombined(robot, [&](const slam::CombinedFingerprint& c, std::span<const uint64_t> w) {
    ++combined[c.newest_seq];
    if (c.newest_seq >= check_content_from &&
        (c != testing::CombinedFor(robot, c.newest_seq, kTags) || w.size() != 2 ||
         w[0] != c.newest_seq - 2 || w[1] != c.newest_seq)) {
      ADD_FAILURE() << "kill " << kill << ": combined content " << c.newest_seq;
    }
  });
  for (const auto& [seq, n] : inquiries) ASSERT_EQ(n, 1) << robot << " inquiry " << seq;
  for (const auto& [seq, n] : odometry) ASSERT_EQ(n, 1) << robot << " odometry " << seq;
  for (const auto& [seq, n] : combined) ASSERT_EQ(n, 1) << robot << " combined " << seq;
  for (uint64_t seq = 1; seq <= acked; ++seq) {
    const auto& kind = testing::IsInquirySeq(seq) ? inquiries : odometry;
    ASSERT_EQ(kind.count(seq), 1u) << "kill " << kill << ": " << robot << " seq " << seq
                                   << " was acknowledged (watermark " << acked << ") but is lost";
    // A combined fingerprint is not covered by the watermark; the newest two may be lost and
    // are re-formed by the next writer (crash_writer_main.cc), as the pipeline does on restart.
    if (testing::ClosesWindow(seq) && seq + 2 <= acked) {
      ASSERT_EQ(combined.count(seq), 1u) << "kill " << kill << ": " << robot << " combined " << seq
                                         << " lost, watermark " << acked;
    }
  }
  EXPECT_GE(store.DurableWatermark(robot), acked);
}

// Flips a byte in the middle of the newest snapshot, so that the next recovery must fall back to
// the previous snapshot (or the whole log) and the segments after it. Only where such a fallback
// exists: damaging the fallback too (before a new snapshot was taken) would be a second fault,
// which no store survives.
bool DamageNewestSnapshot(const std::string& dir) {
  std::string newest;
  uint64_t number = 0;
  int snapshots = 0;
  bool whole_log = false;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const DbFileName f = ParseDbFileName(e.path().filename().string());
    if (f.type == DbFileType::kWalSegment && f.number == 1) whole_log = true;
    if (f.type != DbFileType::kSnapshot) continue;
    ++snapshots;
    if (f.number >= number) {
      number = f.number;
      newest = e.path().string();
    }
  }
  if (newest.empty() || (snapshots < 2 && !whole_log)) return false;
  testing::FlipByte(newest, 0.5, 0x5a);
  return true;
}

struct CrashCampaign {
  int kills = 0;
  uint32_t seed = 0;
  // Damage the newest snapshot before every other run, so that kills land during fallback
  // recoveries too.
  bool damage_snapshots = false;
};

void RunCrashCampaign(const CrashCampaign& campaign) {
  ASSERT_TRUE(std::filesystem::exists(WriterPath())) << WriterPath();
  // A process crash keeps the page cache, so tmpfs shows the same recovery behaviour as a disk;
  // without the disk's fsync latency (milliseconds to a tenth of a second here) the kills spread
  // over the writing rather than piling up inside the child's open.
  testing::TempDir dir(std::filesystem::is_directory("/dev/shm") ? "/dev/shm" : "");
  ASSERT_FALSE(dir.path().empty());
  std::mt19937 rng(campaign.seed);
  std::map<std::string, uint64_t> acked;    // Over all runs.
  std::map<std::string, uint64_t> checked;  // Contents verified up to here.
  int kills = 0;
  int killed_before_ready = 0;
  int killed_in_snapshot = 0;
  int snapshots = 0;
  int damaged = 0;
  int fallbacks = 0;
  uint64_t probe_seq = 0;
  for (int i = 0; i < campaign.kills; ++i) {
    if (campaign.damage_snapshots && i % 2 == 1 && DamageNewestSnapshot(dir.path())) ++damaged;
    // Mostly while writing (0-80 ms after READY); every sixth kill 0-20 ms after the start,
    // inside the child's recovery (with a damaged snapshot: its fallback).
    const bool in_recovery = i % 6 == 5 || (campaign.damage_snapshots && i % 4 == 1);
    // Every tenth kill waits for a finished snapshot first, so that recovery from a snapshot
    // plus log is exercised however slowly a loaded machine runs the writer.
    const bool after_snapshot = i % 10 == 3;
    const auto delay = std::chrono::microseconds(rng() % (in_recovery ? 20000 : 80000));
    const ChildRun run =
        RunAndKill(dir.path(), static_cast<uint32_t>(rng()), delay, in_recovery, after_snapshot);
    ++kills;
    if (!run.ready) ++killed_before_ready;
    if (run.killed_in_snapshot) ++killed_in_snapshot;
    snapshots += run.snapshots_finished;
    for (const std::string& e : run.errors) ADD_FAILURE() << "kill " << i << ": " << e;
    for (const auto& [robot, seq] : run.acked) acked[robot] = std::max(acked[robot], seq);

    StoreOptions options;
    options.sync_interval_s = 0.0;
    auto store = FingerprintStore::Open(dir.path(), options);
    if (!store.ok()) {
      std::string listing;
      for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
        listing += " " + e.path().filename().string();
      }
      FAIL() << "kill " << i << ": " << store.status().ToString() << "; files:" << listing;
    }
    EXPECT_EQ((*store)->recovery_report().duplicate_records, 0u);
    if ((*store)->recovery_report().snapshot_fallback) ++fallbacks;
    // Contents: everything every tenth kill and at the end, otherwise what is new since the
    // previous check (older records are covered by checksums and by the periodic full check).
    const bool full = i % 10 == 0 || i + 1 == campaign.kills;
    for (const auto& [robot, seq] : acked) {
      ExpectAcknowledgedPresent(**store, robot, seq, full ? 1 : checked[robot] + 1, i);
      if (::testing::Test::HasFatalFailure()) return;
      checked[robot] = seq;
    }
    // The store accepts new writes after every crash.
    ++probe_seq;
    StatusOr<PutOutcome> put =
        (*store)->PutOdometry(probe_seq, testing::OdometryFor("probe", probe_seq));
    ASSERT_TRUE(put.ok()) << put.status().ToString();
    EXPECT_EQ(*put, PutOutcome::kInserted);
    ASSERT_TRUE((*store)->Sync().ok());
    EXPECT_EQ((*store)->DurableWatermark("probe"), probe_seq);
    ASSERT_TRUE((*store)->Close().ok());
  }
  EXPECT_EQ(kills, campaign.kills);
  // The run must have made real progress for the checks to mean anything.
  ASSERT_EQ(acked.size(), 3u);
  for (const auto& [robot, seq] : acked) EXPECT_GT(seq, 2000u) << robot;
  EXPECT_GT(snapshots, 0);
  if (campaign.damage_snapshots) {
    EXPECT_GT(damaged, 0);
  }
  std::printf(
      "crash test: %d SIGKILLs (%d during recovery, %d during a snapshot or its verification), "
      "%d snapshots completed, %d damaged before a run, %d fallbacks left to the test's open, "
      "acknowledged watermarks:",
      kills, killed_before_ready, killed_in_snapshot, snapshots, damaged, fallbacks);
  for (const auto& [robot, seq] : acked) {
    std::printf(" %s=%llu", robot.c_str(), static_cast<unsigned long long>(seq));
  }
  std::printf("\n");
}

TEST(CrashRecoveryTest, AcknowledgedRecordsSurviveRepeatedSigkill) {
  RunCrashCampaign({.kills = 120, .seed = 20240611});
}

// Kills while recovery falls back from a damaged newest snapshot (and renames it aside), and
// while the writer writes and verifies the snapshots that follow.
TEST(CrashRecoveryTest, AcknowledgedRecordsSurviveSigkillDuringSnapshotFallback) {
  RunCrashCampaign({.kills = 80, .seed = 20261218, .damage_snapshots = true});
}

}  // namespace
}  // namespace tagfleet::db
