#include "transport/qos_profiles.h"

#include <gtest/gtest.h>

#include <string>

#include "transport/codecs.h"
#include "transport/test_support.h"
#include "transport/topics.h"
#include "transport/typed_reader.h"
#include "transport/typed_writer.h"

namespace tagfleet::transport {
namespace {

// The policies that decide matching and delivery, as Cyclone reports them for an entity.
struct EffectiveQos {
  dds_reliability_kind_t reliability{};
  dds_durability_kind_t durability{};
  dds_history_kind_t history{};
  int32_t depth = 0;
  int32_t max_samples = 0, max_instances = 0, max_samples_per_instance = 0;
  std::string partition;
  bool operator==(const EffectiveQos&) const = default;
};

EffectiveQos Read(const dds_qos_t* qos) {
  EffectiveQos q;
  dds_duration_t blocking = 0;
  EXPECT_TRUE(dds_qget_reliability(qos, &q.reliability, &blocking));
  EXPECT_TRUE(dds_qget_durability(qos, &q.durability));
  EXPECT_TRUE(dds_qget_history(qos, &q.history, &q.depth));
  EXPECT_TRUE(
      dds_qget_resource_limits(qos, &q.max_samples, &q.max_instances, &q.max_samples_per_instance));
  uint32_t n = 0;
  char** names = nullptr;
  if (dds_qget_partition(qos, &n, &names)) {
    if (n > 0) q.partition = names[0];
    for (uint32_t i = 0; i < n; ++i) dds_free(names[i]);
    dds_free(names);
  }
  return q;
}

EffectiveQos Effective(dds_entity_t entity) {
  QosPtr qos(dds_create_qos());
  EXPECT_EQ(dds_get_qos(entity, qos.get()), DDS_RETCODE_OK);
  return Read(qos.get());
}

template <typename Msg>
void ExpectSameQosOnBothSides(const Participant& participant) {
  using C = Codec<Msg>;
  const std::string partition = testing::TestPartition();
  auto writer =
      WriterEndpoint::Create(participant, C::Descriptor(), C::kTopic, C::Qos(), partition);
  auto reader =
      ReaderEndpoint::Create(participant, C::Descriptor(), C::kTopic, C::Qos(), partition);
  ASSERT_TRUE(writer.ok()) << writer.status().ToString();
  ASSERT_TRUE(reader.ok()) << reader.status().ToString();
  const EffectiveQos w = Effective(writer->writer());
  const EffectiveQos r = Effective(reader->reader());
  EXPECT_EQ(w, r) << C::kTopic;
  EXPECT_EQ(w.reliability, DDS_RELIABILITY_RELIABLE) << C::kTopic;
  EXPECT_EQ(w.partition, partition);
  const QosProfile p = C::Qos();
  EXPECT_EQ(w.durability, p.durability == Durability::kTransientLocal
                              ? DDS_DURABILITY_TRANSIENT_LOCAL
                              : DDS_DURABILITY_VOLATILE)
      << C::kTopic;
  EXPECT_EQ(w.history,
            p.history == History::kKeepAll ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST)
      << C::kTopic;
  if (p.history == History::kKeepLast) {
    EXPECT_EQ(w.depth, p.depth) << C::kTopic;
  }
  EXPECT_EQ(w.max_samples_per_instance, p.max_samples_per_instance) << C::kTopic;
  // And the two ends match each other.
  EXPECT_TRUE(writer->WaitForReaders(1, std::chrono::seconds(5)).ok()) << C::kTopic;
}

TEST(QosProfilesTest, ReaderAndWriterOfEveryTopicGetTheSamePolicies) {
  Participant participant = testing::MakeParticipant();
  ExpectSameQosOnBothSides<InquiryMsg>(participant);
  ExpectSameQosOnBothSides<OdometryMsg>(participant);
  ExpectSameQosOnBothSides<AckMsg>(participant);
  ExpectSameQosOnBothSides<TrajectoryMsg>(participant);
  ExpectSameQosOnBothSides<TagMapEntryMsg>(participant);
  ExpectSameQosOnBothSides<TagChangeMsg>(participant);
  ExpectSameQosOnBothSides<InventoryRequestMsg>(participant);
  ExpectSameQosOnBothSides<InventoryReplyMsg>(participant);
  ExpectSameQosOnBothSides<StatusMsg>(participant);
}

TEST(QosProfilesTest, ProfilesFollowTheArchitecture) {
  EXPECT_EQ(InquiryQos().history, History::kKeepAll);
  EXPECT_GT(InquiryQos().max_samples_per_instance, 0);
  EXPECT_EQ(OdometryQos().history, History::kKeepLast);
  EXPECT_GE(OdometryQos().depth, 1000);
  for (const QosProfile& p : {AckQos(), TrajectoryQos(), TagMapQos(), StatusQos()}) {
    EXPECT_EQ(p.durability, Durability::kTransientLocal);
    EXPECT_EQ(p.history, History::kKeepLast);
    EXPECT_EQ(p.depth, 1);
  }
  EXPECT_EQ(TagChangeQos().durability, Durability::kTransientLocal);
  EXPECT_EQ(TagChangeQos().history, History::kKeepLast);
  EXPECT_EQ(TagChangeQos().depth, kTagChangeHistoryDepth);
  EXPECT_EQ(InventoryRequestQos().durability, Durability::kVolatile);
  EXPECT_EQ(InventoryReplyQos().durability, Durability::kVolatile);
}

TEST(QosProfilesTest, ALateJoinerGetsTheWholeKeepLastHistory) {
  // Cyclone sizes what a transient-local writer keeps for late joiners by the durability
  // service history (default depth 1), so the profile sets it to the history's depth.
  QosPtr qos = MakeQos(TagChangeQos());
  dds_duration_t cleanup = 0;
  dds_history_kind_t kind = DDS_HISTORY_KEEP_ALL;
  int32_t depth = 0, max_samples = 0, max_instances = 0, max_per_instance = 0;
  ASSERT_TRUE(dds_qget_durability_service(qos.get(), &cleanup, &kind, &depth, &max_samples,
                                          &max_instances, &max_per_instance));
  EXPECT_EQ(kind, DDS_HISTORY_KEEP_LAST);
  EXPECT_EQ(depth, kTagChangeHistoryDepth);
}

TEST(QosProfilesTest, TopicNamesAreDistinctAndNamespaced) {
  const std::vector<std::string_view> names = {
      kInquiryTopic,          kOdometryTopic,       kAckTopic,
      kTrajectoryTopic,       kTagMapTopic,         kTagChangeTopic,
      kInventoryRequestTopic, kInventoryReplyTopic, kStatusTopic};
  for (size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(names[i].rfind("tagfleet/", 0), 0u) << names[i];
    for (size_t j = i + 1; j < names.size(); ++j) EXPECT_NE(names[i], names[j]);
  }
}

}  // namespace
}  // namespace tagfleet::transport
