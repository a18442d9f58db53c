#include "transport/dds_entity.h"

#include <dds/dds.h>
#include <gtest/gtest.h>

#include <utility>

#include "transport/test_support.h"

namespace tagfleet::transport {
namespace {

// An entity handle is live while dds_get_parent answers for it.
bool Alive(dds_entity_t e) { return dds_get_parent(e) >= 0; }

TEST(DdsEntityTest, DestructorDeletesAndMoveTransfersOwnership) {
  Participant participant = testing::MakeParticipant();
  dds_entity_t raw = 0;
  {
    StatusOr<DdsEntity> ws =
        DdsEntity::FromCreate(dds_create_waitset(participant.handle()), "dds_create_waitset");
    ASSERT_TRUE(ws.ok());
    raw = ws->get();
    EXPECT_TRUE(Alive(raw));
    DdsEntity moved = std::move(*ws);
    EXPECT_FALSE(ws->valid());  // NOLINT(bugprone-use-after-move): the moved-from state is defined
    EXPECT_EQ(moved.get(), raw);
    DdsEntity assigned;
    assigned = std::move(moved);
    EXPECT_TRUE(Alive(raw));
  }
  EXPECT_FALSE(Alive(raw));
}

TEST(DdsEntityTest, NegativeCreateResultIsAnErrorStatus) {
  StatusOr<DdsEntity> bad = DdsEntity::FromCreate(DDS_RETCODE_BAD_PARAMETER, "dds_create_thing");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bad.status().message().find("dds_create_thing"), std::string::npos);
  EXPECT_EQ(DdsError(DDS_RETCODE_TIMEOUT, "w").code(), StatusCode::kUnavailable);
}

TEST(DdsEntityTest, ResetAfterParentDeletionIsHarmless) {
  StatusOr<Participant> participant = Participant::Create(testing::TestDomain());
  ASSERT_TRUE(participant.ok());
  DdsEntity child(dds_create_waitset(participant->handle()));
  ASSERT_TRUE(child.valid());
  ASSERT_EQ(dds_delete(participant->handle()), DDS_RETCODE_OK);
  EXPECT_FALSE(Alive(child.get()));
  child.Reset();  // must neither crash nor throw
  EXPECT_FALSE(child.valid());
}

}  // namespace
}  // namespace tagfleet::transport
