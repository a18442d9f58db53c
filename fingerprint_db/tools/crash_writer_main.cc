// Child process of the crash-recovery test (crash_recovery_test.cc). Opens (recovers) the store,
// then writes the deterministic workload of testing/deterministic_records.h for a few robots as
// an agent would after a reconnect: everything above each robot's durable watermark, some
// messages out of order, some resent. Prints one line per event on stdout, unbuffered:
//   READY                 the store is open
//   D <robot> <seq>       <robot>'s durable watermark reached <seq> (what a mapper would ack)
//   SNAPSHOT-BEGIN/-END   around each snapshot, so the test can tell kills inside one
//   ERROR <text>          a check failed; exits with status 2
// It never exits on its own: the test kills it with SIGKILL.
//
// Usage: fingerprint_db_crash_writer <dir> <seed> [robots] [max_msgs_per_s]

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "fingerprint_db/fingerprint_store.h"
#include "fingerprint_db/testing/deterministic_records.h"

namespace {

using tagfleet::db::FingerprintStore;
using tagfleet::db::PutOutcome;
using tagfleet::db::RobotWatermark;
using tagfleet::db::StoreOptions;
namespace testing = tagfleet::db::testing;

constexpr uint32_t kTags = 30;

void Emit(const std::string& line) {
  const std::string l = line + "\n";
  // One write(2) per line: atomic on a pipe (< PIPE_BUF), and nothing waits in a stdio buffer
  // when the process is killed.
  ssize_t n = ::write(STDOUT_FILENO, l.data(), l.size());
  (void)n;
}

[[noreturn]] void Fail(const std::string& what) {
  Emit("ERROR " + what);
  std::_Exit(2);
}

class Writer {
 public:
  Writer(FingerprintStore& store, std::string robot, uint64_t watermark)
      : store_(store), robot_(std::move(robot)), next_(watermark + 1) {
    // Combined fingerprints are the mapper's, not covered by the robot's watermark: a crash can
    // take the newest ones. Re-form those of the last acknowledged inquiries, as the pipeline
    // does on restart (a duplicate is fine).
    for (uint64_t seq = watermark > 1 ? watermark - 1 : 1; seq <= watermark; ++seq) {
      PutCombinedIfDue(seq);
    }
  }

  // Puts message `seq` and, for a window-closing inquiry, its combined fingerprint. A seq above
  // the recovered watermark may already be stored (it survived out of order), so either outcome
  // is fine for a first put; `must_be_duplicate` is for resends within this process.
  void Put(uint64_t seq, bool must_be_duplicate) {
    tagfleet::StatusOr<PutOutcome> put =
        testing::IsInquirySeq(seq) ? store_.PutInquiry(seq, testing::InquiryFor(robot_, seq, kTags))
                                   : store_.PutOdometry(seq, testing::OdometryFor(robot_, seq));
    if (!put.ok()) Fail(robot_ + " seq " + std::to_string(seq) + ": " + put.status().ToString());
    if (must_be_duplicate && *put != PutOutcome::kDuplicate) {
      Fail(robot_ + " seq " + std::to_string(seq) + " resent but stored again");
    }
  }

  void PutCombinedIfDue(uint64_t seq) {
    if (!testing::ClosesWindow(seq)) return;
    tagfleet::StatusOr<PutOutcome> put =
        store_.PutCombined(robot_, testing::CombinedFor(robot_, seq, kTags));
    if (!put.ok())
      Fail(robot_ + " combined " + std::to_string(seq) + ": " + put.status().ToString());
  }

  // One step: the next message, sometimes swapped with the one after, sometimes a resend.
  void Step(std::mt19937& rng) {
    if (rng() % 8 == 0) {
      // Odometry and inquiries travel on different topics, so they can arrive swapped.
      Put(next_ + 1, false);
      Put(next_, false);
      PutCombinedIfDue(next_);
      PutCombinedIfDue(next_ + 1);
      next_ += 2;
    } else {
      Put(next_, false);
      PutCombinedIfDue(next_);
      ++next_;
    }
    if (next_ > 1 && rng() % 16 == 0) Put(1 + rng() % (next_ - 1), true);
  }

 private:
  FingerprintStore& store_;
  std::string robot_;
  uint64_t next_;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s <dir> <seed> [robots] [max_msgs_per_s]\n", argv[0]);
    return 1;
  }
  const std::string dir = argv[1];
  const auto seed = static_cast<uint32_t>(std::strtoul(argv[2], nullptr, 10));
  const int robots = argc > 3 ? std::atoi(argv[3]) : 3;
  const double max_rate = argc > 4 ? std::atof(argv[4]) : 20000.0;

  StoreOptions options;
  options.sync_interval_s = 0.002;
  options.segment_bytes = 16 << 10;  // Rotate often, so kills land around rotations too.
  options.on_durable = [](const std::vector<RobotWatermark>& advanced) {
    for (const RobotWatermark& w : advanced) Emit("D " + w.robot + " " + std::to_string(w.seq));
  };
  auto store = FingerprintStore::Open(dir, options);
  if (!store.ok()) Fail("open: " + store.status().ToString());
  for (uint32_t t = 0; t < kTags; ++t) {
    if (!(*store)->InternTag(testing::EpcFor(t)).ok()) Fail("intern");
  }
  Emit("READY");

  std::vector<Writer> writers;
  for (int r = 0; r < robots; ++r) {
    const std::string id = "agv-" + std::to_string(r + 1);
    writers.emplace_back(**store, id, (*store)->DurableWatermark(id));
  }
  std::mt19937 rng(seed);
  const auto start = std::chrono::steady_clock::now();
  for (uint64_t step = 1;; ++step) {
    writers[rng() % writers.size()].Step(rng);
    if (step % 97 == 0) {
      const tagfleet::Status s = (*store)->Sync();
      if (!s.ok()) Fail("sync: " + s.ToString());
    }
    if (step % 250 == 0) {
      Emit("SNAPSHOT-BEGIN");
      const tagfleet::Status s = (*store)->Snapshot();
      if (!s.ok()) Fail("snapshot: " + s.ToString());
      Emit("SNAPSHOT-END");
    }
    // Pace the writer so the test's database stays small however long the child lives.
    const auto due = start + std::chrono::duration<double>(static_cast<double>(step) / max_rate);
    std::this_thread::sleep_until(due);
  }
}
