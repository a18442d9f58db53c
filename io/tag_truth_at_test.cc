#include "io/tag_truth_at.h"

#include <gtest/gtest.h>

namespace tagfleet::io {
namespace {

slam::Epc Epc(int serial) {
  char text[32];
  std::snprintf(text, sizeof(text), "E200000000000000%08X", serial);
  return *slam::Epc::Parse(text);
}

Dataset WithChanges() {
  Dataset d;
  d.tag_truth = {{Epc(1), 1.0, 1.0}, {Epc(2), 2.0, 2.0}, {Epc(3), 3.0, 3.0}};
  d.tag_changes = {{10.0, Epc(1), slam::TagChangeKind::kMoved, 11.0, 11.0},
                   {20.0, Epc(4), slam::TagChangeKind::kAppeared, 4.0, 4.0},
                   {20.0, Epc(2), slam::TagChangeKind::kMissing, 2.0, 2.0},
                   {30.0, Epc(1), slam::TagChangeKind::kMoved, 12.0, 12.0},
                   {40.0, Epc(2), slam::TagChangeKind::kAppeared, 5.0, 5.0}};
  return d;
}

TEST(TagTruthAtTest, BeforeTheFirstChangeIsTagsCsv) {
  const Dataset d = WithChanges();
  EXPECT_EQ(TagTruthAt(d, -1e9), d.tag_truth);
  EXPECT_EQ(TagTruthAt(d, 9.999), d.tag_truth);
}

TEST(TagTruthAtTest, ChangesTakeEffectAtTheirStamp) {
  const Dataset d = WithChanges();
  const std::vector<TagTruth> at10 = {{Epc(1), 11.0, 11.0}, {Epc(2), 2.0, 2.0}, {Epc(3), 3.0, 3.0}};
  EXPECT_EQ(TagTruthAt(d, 10.0), at10);
  const std::vector<TagTruth> at20 = {{Epc(1), 11.0, 11.0}, {Epc(3), 3.0, 3.0}, {Epc(4), 4.0, 4.0}};
  EXPECT_EQ(TagTruthAt(d, 20.0), at20);
  const std::vector<TagTruth> at35 = {{Epc(1), 12.0, 12.0}, {Epc(3), 3.0, 3.0}, {Epc(4), 4.0, 4.0}};
  EXPECT_EQ(TagTruthAt(d, 35.0), at35);
  // A tag that comes back keeps its place in the order, at its new position.
  const std::vector<TagTruth> at40 = {
      {Epc(1), 12.0, 12.0}, {Epc(2), 5.0, 5.0}, {Epc(3), 3.0, 3.0}, {Epc(4), 4.0, 4.0}};
  EXPECT_EQ(TagTruthAt(d, 1e9), at40);
}

TEST(TagTruthAtTest, NoChangesIsAlwaysTagsCsv) {
  Dataset d = WithChanges();
  d.tag_changes.clear();
  EXPECT_EQ(TagTruthAt(d, 0.0), d.tag_truth);
  EXPECT_EQ(TagTruthAt(d, 1e6), d.tag_truth);
}

TEST(TagChangeCheckerTest, RejectedChangeLeavesTheStateAlone) {
  const Dataset d = WithChanges();
  TagChangeChecker checker(d.tag_truth);
  EXPECT_FALSE(checker.Apply(d.tag_changes[0]).has_value());
  // Going back in time is refused and does not move the clock back.
  const auto early = checker.Apply({5.0, Epc(2), slam::TagChangeKind::kMoved, 0.0, 0.0});
  ASSERT_TRUE(early.has_value());
  EXPECT_EQ(early->field, "stamp_s");
  // An appearance of a present tag is refused; the tag stays present.
  ASSERT_TRUE(checker.Apply({11.0, Epc(3), slam::TagChangeKind::kAppeared, 0.0, 0.0}));
  EXPECT_FALSE(checker.Apply({12.0, Epc(3), slam::TagChangeKind::kMissing, 3.0, 3.0}));
  const auto gone = checker.Apply({13.0, Epc(3), slam::TagChangeKind::kMoved, 0.0, 0.0});
  ASSERT_TRUE(gone.has_value());
  EXPECT_EQ(gone->field, "epc");
  EXPECT_EQ(gone->message, "EPC " + Epc(3).ToString() + " moved after it went missing at 12");
}

}  // namespace
}  // namespace tagfleet::io
