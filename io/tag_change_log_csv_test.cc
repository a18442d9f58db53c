#include "io/tag_change_log_csv.h"

#include <gtest/gtest.h>

namespace tagfleet::io {
namespace {

TEST(TagChangeLogCsvTest, WritesEachKindWithOnlyItsPositions) {
  const slam::Epc epc = *slam::Epc::Parse("300833B2DDD9014000000001");
  std::vector<TagChangeLogRow> rows(3);
  for (auto& r : rows) r.epc = epc;
  rows[0].change = {1, 0, slam::TagChangeKind::kMissing, 120.5, 100.0, 1.5, -2.0, 9.0, 9.0};
  rows[1].change = {2, 0, slam::TagChangeKind::kMoved, 300.0, 250.25, 1.5, -2.0, 10.0, 4.0};
  rows[2].change = {3, 0, slam::TagChangeKind::kAppeared, 400.0, 390.0, 7.0, 7.0, 3.0, 2.5};
  EXPECT_EQ(FormatTagChangeLogCsv(rows),
            "seq,detected_s,change_s,epc,change,old_x,old_y,new_x,new_y\n"
            "1,120.5,100,300833B2DDD9014000000001,missing,1.5,-2,,\n"
            "2,300,250.25,300833B2DDD9014000000001,moved,1.5,-2,10,4\n"
            "3,400,390,300833B2DDD9014000000001,appeared,,,3,2.5\n");
}

}  // namespace
}  // namespace tagfleet::io
