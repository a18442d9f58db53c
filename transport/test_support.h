#ifndef TAGFLEET_TRANSPORT_TEST_SUPPORT_H_
#define TAGFLEET_TRANSPORT_TEST_SUPPORT_H_

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "transport/participant.h"
#include "transport/subscriber.h"

// Helpers for transport tests. CTest runs every test in its own process, possibly in parallel
// with other test binaries that use the same topics, so each process takes a domain from its
// pid and each test a partition of its own.
namespace tagfleet::transport::testing {

inline Domain TestDomain() { return Domain::FromFlag(1 + getpid() % 200); }

inline std::string TestPartition() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return "test-" + std::to_string(getpid()) + "-" + info->test_suite_name() + "-" + info->name();
}

inline Participant MakeParticipant() {
  StatusOr<Participant> p = Participant::Create(TestDomain());
  EXPECT_TRUE(p.ok()) << p.status().ToString();
  return std::move(*p);
}

// Polls until `done` holds or the timeout passes.
inline bool Eventually(const std::function<bool()>& done,
                       std::chrono::milliseconds timeout = std::chrono::seconds(5)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

// Takes until at least `n` valid messages arrived or the timeout passed.
template <typename Msg>
std::vector<Msg> TakeAtLeast(Subscriber<Msg>& sub, size_t n,
                             std::chrono::milliseconds timeout = std::chrono::seconds(5)) {
  std::vector<Msg> all;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (all.size() < n && std::chrono::steady_clock::now() < deadline) {
    StatusOr<bool> ready = sub.WaitForData(std::chrono::milliseconds(50));
    EXPECT_TRUE(ready.ok()) << ready.status().ToString();
    StatusOr<std::vector<Msg>> batch = sub.Take();
    EXPECT_TRUE(batch.ok()) << batch.status().ToString();
    if (batch.ok()) {
      for (Msg& m : *batch) all.push_back(std::move(m));
    }
  }
  return all;
}

// Takes until `n` samples were accepted or rejected in all, or the timeout passed.
template <typename Msg>
std::vector<Msg> TakeUntilHandled(Subscriber<Msg>& sub, uint64_t n,
                                  std::chrono::milliseconds timeout = std::chrono::seconds(5)) {
  std::vector<Msg> all;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (sub.accepted() + sub.rejects().total() < n &&
         std::chrono::steady_clock::now() < deadline) {
    (void)sub.WaitForData(std::chrono::milliseconds(50));
    StatusOr<std::vector<Msg>> batch = sub.Take();
    EXPECT_TRUE(batch.ok()) << batch.status().ToString();
    if (batch.ok()) {
      for (Msg& m : *batch) all.push_back(std::move(m));
    }
  }
  return all;
}

}  // namespace tagfleet::transport::testing

#endif  // TAGFLEET_TRANSPORT_TEST_SUPPORT_H_
