#include "transport/writer_binding.h"

#include <gtest/gtest.h>

#include <map>

namespace tagfleet::transport {
namespace {

class WriterBindingTest : public ::testing::Test {
 protected:
  WriterBinding::LookupFn Lookup() {
    return [this](uint64_t writer) -> StatusOr<MatchedWriter> {
      ++lookups_;
      auto it = writers_.find(writer);
      if (it == writers_.end()) return NotFoundError("not matched");
      return MatchedWriter{it->second, 100 + writer};
    };
  }
  std::map<uint64_t, std::vector<std::string>> writers_ = {
      {1, {"site/robot/r1"}}, {2, {"site/robot/r2"}}, {3, {"site"}}, {4, {"site/robot/r3"}}};
  int lookups_ = 0;
};

TEST_F(WriterBindingTest, AcceptsARobotOnlyFromItsOwnPartition) {
  WriterBinding binding("site", 16);
  EXPECT_EQ(binding.Check(1, "r1", Lookup()), std::nullopt);
  EXPECT_EQ(binding.Check(2, "r2", Lookup()), std::nullopt);
  const CheckResult forged = binding.Check(1, "r2", Lookup());
  ASSERT_TRUE(forged.has_value());
  EXPECT_EQ(forged->reason, RejectReason::kRobotMismatch);
  EXPECT_NE(forged->detail.find("site/robot/r1"), std::string::npos) << forged->detail;
  const CheckResult unbound = binding.Check(3, "r1", Lookup());
  ASSERT_TRUE(unbound.has_value()) << "a writer in the base partition speaks for nobody";
  EXPECT_EQ(unbound->reason, RejectReason::kRobotMismatch);
}

TEST_F(WriterBindingTest, BindsHeartbeatsToTheirWritersPartitions) {
  WriterBinding binding("site", 16);
  EXPECT_EQ(binding.CheckHeartbeat(1, "agent-r1", true, Lookup()), std::nullopt);
  EXPECT_EQ(binding.CheckHeartbeat(3, "mapper", false, Lookup()), std::nullopt);
  const CheckResult as_r2 = binding.CheckHeartbeat(1, "agent-r2", true, Lookup());
  ASSERT_TRUE(as_r2.has_value());
  EXPECT_EQ(as_r2->reason, RejectReason::kRobotMismatch);
  EXPECT_NE(as_r2->detail.find("site/robot/r1"), std::string::npos) << as_r2->detail;
  const CheckResult unbound = binding.CheckHeartbeat(3, "agent-r1", true, Lookup());
  ASSERT_TRUE(unbound.has_value()) << "an agent's heartbeat from the plain partition";
  EXPECT_EQ(unbound->reason, RejectReason::kRobotMismatch);
  const CheckResult service = binding.CheckHeartbeat(1, "mapper", false, Lookup());
  ASSERT_TRUE(service.has_value()) << "a service's heartbeat from a robot's partition";
  EXPECT_EQ(service->reason, RejectReason::kRobotMismatch);
  const CheckResult gone = binding.CheckHeartbeat(9, "mapper", false, Lookup());
  ASSERT_TRUE(gone.has_value()) << "a writer that is gone cannot be attributed";
  EXPECT_EQ(lookups_, 3) << "writers 1 and 3 looked up once each, 9 every time";
}

TEST_F(WriterBindingTest, LooksEachWriterUpOnce) {
  WriterBinding binding("site", 16);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(binding.Check(1, "r1", Lookup()), std::nullopt);
    EXPECT_TRUE(binding.Check(1, "r2", Lookup()).has_value());
  }
  EXPECT_EQ(lookups_, 1);
}

TEST_F(WriterBindingTest, AWriterThatIsGoneIsRefusedAndNotRemembered) {
  WriterBinding binding("site", 16);
  const CheckResult gone = binding.Check(9, "r1", Lookup());
  ASSERT_TRUE(gone.has_value());
  EXPECT_EQ(gone->reason, RejectReason::kRobotMismatch);
  EXPECT_EQ(binding.remembered(), 0u);
  writers_[9] = {"site/robot/r1"};  // a handle that matches later is looked up again
  EXPECT_EQ(binding.Check(9, "r1", Lookup()), std::nullopt);
}

TEST_F(WriterBindingTest, NamesTheParticipantOfAWriterFromTheSameLookup) {
  WriterBinding binding("site", 16);
  EXPECT_EQ(binding.ParticipantOf(2, Lookup()), 102u);
  EXPECT_EQ(binding.Check(2, "r2", Lookup()), std::nullopt);
  EXPECT_EQ(lookups_, 1);
  EXPECT_EQ(binding.ParticipantOf(9, Lookup()), 0u) << "a writer that is gone";
}

TEST_F(WriterBindingTest, MemoryIsBounded) {
  WriterBinding binding("site", 2);
  EXPECT_EQ(binding.Check(1, "r1", Lookup()), std::nullopt);
  EXPECT_EQ(binding.Check(2, "r2", Lookup()), std::nullopt);
  EXPECT_EQ(binding.Check(4, "r3", Lookup()), std::nullopt);
  EXPECT_LE(binding.remembered(), 2u);
  EXPECT_EQ(binding.Check(1, "r1", Lookup()), std::nullopt) << "forgotten writers are looked up";
}

}  // namespace
}  // namespace tagfleet::transport
