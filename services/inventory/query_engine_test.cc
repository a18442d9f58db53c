#include "services/inventory/query_engine.h"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "services/inventory/tag_store.h"

namespace tagfleet::inventory {
namespace {

using ::testing::HasSubstr;
using transport::InventoryReplyMsg;
using transport::InventoryRequestMsg;
using transport::QueryKind;
using transport::ReplyStatus;
using transport::TagMapEntryMsg;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

slam::Epc EpcOf(uint64_t n) { return *slam::Epc::Parse(fmt::format("3034F87DE4{:014X}", n)); }

TagMapEntryMsg Entry(uint64_t n, double x, double y, double var = 0.04) {
  TagMapEntryMsg e;
  e.epc = EpcOf(n);
  e.x_m = x;
  e.y_m = y;
  e.cov_xx_m2 = var;
  e.cov_xy_m2 = 0.0;
  e.cov_yy_m2 = var;
  e.n_reads = 3;
  e.last_seen_s = 100.0 + static_cast<double>(n);
  e.last_robot = "r1";
  e.map_version = 7;
  return e;
}

InventoryRequestMsg Where(const slam::Epc& epc) {
  InventoryRequestMsg r;
  r.client_id = "c1";
  r.request_id = 42;
  r.kind = QueryKind::kWhere;
  r.epc = epc;
  return r;
}

InventoryRequestMsg Near(double x, double y, double radius, uint32_t limit = 100) {
  InventoryRequestMsg r;
  r.client_id = "c1";
  r.request_id = 43;
  r.kind = QueryKind::kNear;
  r.x_m = x;
  r.y_m = y;
  r.radius_m = radius;
  r.limit = limit;
  return r;
}

InventoryRequestMsg Box(double x0, double y0, double x1, double y1, uint32_t limit = 100) {
  InventoryRequestMsg r;
  r.client_id = "c1";
  r.request_id = 44;
  r.kind = QueryKind::kBox;
  r.x0_m = x0;
  r.y0_m = y0;
  r.x1_m = x1;
  r.y1_m = y1;
  r.limit = limit;
  return r;
}

std::vector<slam::Epc> Epcs(const InventoryReplyMsg& reply) {
  std::vector<slam::Epc> out;
  for (const TagMapEntryMsg& e : reply.results) out.push_back(e.epc);
  return out;
}

// ---- uncertainty ----

TEST(Radius95Test, IsTheRadiusOfTheCircleAroundThe95PercentEllipse) {
  EXPECT_DOUBLE_EQ(Radius95M(0.0, 0.0, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(Radius95M(1.0, 0.0, 1.0), std::sqrt(5.991464547107979));
  EXPECT_DOUBLE_EQ(Radius95M(4.0, 0.0, 1.0), std::sqrt(5.991464547107979 * 4.0));
  EXPECT_DOUBLE_EQ(Radius95M(1.0, 0.0, 4.0), std::sqrt(5.991464547107979 * 4.0));
  // The same ellipse turned by 30°: R diag(4, 1) Rᵀ.
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  EXPECT_NEAR(Radius95M(4 * c * c + s * s, 3 * c * s, 4 * s * s + c * c),
              std::sqrt(5.991464547107979 * 4.0), 1e-12);
}

// ---- validation ----

TEST(ParseEpcTextTest, AcceptsEitherCaseAndSaysWhatIsWrongOtherwise) {
  StatusOr<slam::Epc> ok = ParseEpcText("3034f87de40000000000000a");
  ASSERT_TRUE(ok.ok());
  EXPECT_EQ(ok->ToString(), "3034F87DE40000000000000A");

  StatusOr<slam::Epc> short_epc = ParseEpcText("3034F");
  EXPECT_EQ(short_epc.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(short_epc.status().message(),
            "malformed EPC '3034F': expected 24 hexadecimal digits, got 5 characters");

  StatusOr<slam::Epc> bad_digit = ParseEpcText("30G4F87DE40000000000000A");
  EXPECT_EQ(bad_digit.status().message(),
            "malformed EPC '30G4F87DE40000000000000A': character 3 ('G') is not a hexadecimal "
            "digit");

  EXPECT_THAT(ParseEpcText("").status().message(), HasSubstr("got 0 characters"));
  // A control character is not echoed into the message.
  EXPECT_THAT(ParseEpcText("30\n4F87DE40000000000000A0").status().message(),
              HasSubstr("'30?4F87DE40000000000000A0'"));
}

struct BadQuery {
  const char* name;
  InventoryRequestMsg request;
  const char* message_part;
};

TEST(ValidateRequestTest, RefusesBadQueriesWithMessagesThatNameTheProblem) {
  const BadQuery cases[] = {
      {"negative radius", Near(0, 0, -1), "near: radius -1 m is negative"},
      {"radius above the limit", Near(0, 0, 1000.5), "radius 1000.5 m exceeds the limit of 1000 m"},
      {"nan radius", Near(0, 0, kNaN), "radius nan is not a finite number"},
      {"infinite centre", Near(kInf, 0, 1), "near: centre (inf, 0) is not a finite point"},
      {"far centre", Near(2e6, 0, 1), "lies outside ±1000000 m of the map origin"},
      {"inverted x", Box(5, 0, 1, 1), "box: inverted box, x0 5 > x1 1"},
      {"inverted y", Box(0, 3, 1, 2), "box: inverted box, y0 3 > y1 2"},
      {"enormous box", Box(-1e6, -1e6, 1e6, 1e6),
       "box: area 4e+12 m² exceeds the limit of 1e+06 m²"},
      {"box just too big", Box(0, 0, 1000, 1000.001), "exceeds the limit of 1e+06 m²"},
      {"nan corner", Box(0, kNaN, 1, 1), "box: corner (x0, y0) (0, nan) is not a finite point"},
      {"limit 0", Near(0, 0, 1, 0), "near: result limit 0 is not in 1..10000"},
      {"limit too large", Box(0, 0, 1, 1, 10001), "box: result limit 10001 is not in 1..10000"},
  };
  for (const BadQuery& c : cases) {
    const Status s = ValidateRequest(c.request);
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << c.name;
    EXPECT_THAT(s.message(), HasSubstr(c.message_part)) << c.name;
  }
}

TEST(ValidateRequestTest, AcceptsTheLimitsThemselves) {
  EXPECT_TRUE(ValidateRequest(Near(0, 0, 0)).ok());
  EXPECT_TRUE(ValidateRequest(Near(-1e6, 1e6, 1000)).ok());
  EXPECT_TRUE(ValidateRequest(Box(0, 0, 1000, 1000, 10000)).ok());
  EXPECT_TRUE(ValidateRequest(Box(3, 3, 3, 3, 1)).ok());  // A point is a box.
  EXPECT_TRUE(ValidateRequest(Where(EpcOf(1))).ok());
}

TEST(ValidateRequestTest, TransportLimitsLeaveRadiusAndAreaToTheService) {
  const QueryLimits wire = TransportQueryLimits();
  EXPECT_TRUE(ValidateRequest(Near(0, 0, 5000), wire).ok());
  EXPECT_TRUE(ValidateRequest(Box(-1e6, -1e6, 1e6, 1e6), wire).ok());
  EXPECT_FALSE(ValidateRequest(Near(0, 0, -1), wire).ok());
  EXPECT_FALSE(ValidateRequest(Box(1, 0, 0, 1), wire).ok());
  EXPECT_FALSE(ValidateRequest(Near(0, 0, 1, 0), wire).ok());
}

// ---- answers ----

class AnswerTest : public ::testing::Test {
 protected:
  void Add(const TagMapEntryMsg& e) { ASSERT_TRUE(store_.Upsert(e).ok()); }
  TagStore store_{2.0};
};

TEST_F(AnswerTest, EmptyStoreIsUnavailableNotNotFound) {
  const InventoryReplyMsg reply = Answer(store_, Where(EpcOf(1)));
  EXPECT_EQ(reply.status, ReplyStatus::kUnavailable);
  EXPECT_EQ(reply.message, "no tag map received yet; retry later");
  EXPECT_EQ(Answer(store_, Near(0, 0, 5)).status, ReplyStatus::kUnavailable);
}

TEST_F(AnswerTest, WhereGivesTheEntryOrNotSeen) {
  Add(Entry(1, 3.0, 4.0));
  const InventoryReplyMsg found = Answer(store_, Where(EpcOf(1)));
  EXPECT_EQ(found.status, ReplyStatus::kOk);
  EXPECT_EQ(found.client_id, "c1");
  EXPECT_EQ(found.request_id, 42u);
  EXPECT_EQ(found.map_version, 7u);
  EXPECT_TRUE(found.message.empty());
  ASSERT_EQ(found.results.size(), 1u);
  EXPECT_EQ(found.results[0], Entry(1, 3.0, 4.0));

  const InventoryReplyMsg missing = Answer(store_, Where(EpcOf(2)));
  EXPECT_EQ(missing.status, ReplyStatus::kNotFound);
  EXPECT_EQ(missing.message, "tag 3034F87DE400000000000002 not seen");
  EXPECT_TRUE(missing.results.empty());
}

TEST_F(AnswerTest, InvalidQueriesAreAnsweredWithTheValidationMessage) {
  Add(Entry(1, 3.0, 4.0));
  const InventoryReplyMsg reply = Answer(store_, Near(0, 0, 5000));
  EXPECT_EQ(reply.status, ReplyStatus::kInvalidArgument);
  EXPECT_THAT(reply.message, HasSubstr("exceeds the limit of 1000 m"));
  EXPECT_EQ(reply.request_id, 43u);
}

TEST_F(AnswerTest, NearIsNearestFirstWithTiesByEpc) {
  Add(Entry(5, 1.0, 0.0));   // distance 1
  Add(Entry(3, 0.0, -1.0));  // distance 1, smaller EPC: before 5
  Add(Entry(9, 0.5, 0.0));   // distance 0.5
  Add(Entry(4, 2.0, 0.0));   // distance 2: on the circle, included
  Add(Entry(8, 2.0, 0.1));   // outside
  const InventoryReplyMsg reply = Answer(store_, Near(0, 0, 2));
  EXPECT_EQ(reply.status, ReplyStatus::kOk);
  EXPECT_EQ(Epcs(reply), (std::vector<slam::Epc>{EpcOf(9), EpcOf(3), EpcOf(5), EpcOf(4)}));
}

TEST_F(AnswerTest, LimitKeepsTheNearestAndSaysHowManyMatched) {
  for (uint64_t n = 1; n <= 10; ++n) Add(Entry(n, static_cast<double>(n), 0.0));
  const InventoryReplyMsg reply = Answer(store_, Near(0, 0, 100, 3));
  EXPECT_EQ(reply.status, ReplyStatus::kOk);
  EXPECT_EQ(Epcs(reply), (std::vector<slam::Epc>{EpcOf(1), EpcOf(2), EpcOf(3)}));
  EXPECT_EQ(reply.message, "10 tags matched; the 3 nearest to the centre are returned (limit 3)");
}

TEST_F(AnswerTest, PagesAreSlicesOfOneOrderingAndSayWhichRanks) {
  // Ties (equal distances) across page boundaries: ordered by EPC on every page alike.
  for (uint64_t n = 1; n <= 10; ++n) Add(Entry(n, static_cast<double>((n + 1) / 2), 0.0));
  const InventoryReplyMsg all = Answer(store_, Near(0, 0, 100, 100));
  ASSERT_EQ(all.results.size(), 10u);
  std::vector<TagMapEntryMsg> paged;
  for (size_t offset = 0; offset < 10; offset += 3) {
    size_t matched = 0;
    const InventoryReplyMsg page = AnswerPage(store_, Near(0, 0, 100, 3), {}, offset, &matched);
    EXPECT_EQ(page.status, ReplyStatus::kOk);
    EXPECT_EQ(matched, 10u);
    paged.insert(paged.end(), page.results.begin(), page.results.end());
    if (offset == 3) {
      EXPECT_EQ(page.message,
                "10 tags matched; those ranked 4 to 6 nearest to the centre are "
                "returned");
    }
  }
  EXPECT_EQ(paged, all.results);
  size_t matched = 0;
  const InventoryReplyMsg past = AnswerPage(store_, Near(0, 0, 100, 3), {}, 50, &matched);
  EXPECT_TRUE(past.results.empty());
  EXPECT_EQ(past.message, "10 tags matched; none is ranked beyond 10");
  EXPECT_EQ(AnswerPage(store_, Where(EpcOf(4)), {}, 0, &matched).results.size(), 1u);
  EXPECT_EQ(matched, 1u);
}

TEST_F(AnswerTest, BoxIsClosedAndOrderedFromItsCentre) {
  Add(Entry(1, 0.0, 0.0));   // corner: included, distance √2·2
  Add(Entry(2, 2.0, 2.0));   // the centre
  Add(Entry(3, 4.0, 1.0));   // edge: included
  Add(Entry(4, 4.01, 1.0));  // outside
  Add(Entry(5, 2.0, 3.0));   // distance 1
  const InventoryReplyMsg reply = Answer(store_, Box(0, 0, 4, 4));
  EXPECT_EQ(reply.status, ReplyStatus::kOk);
  EXPECT_EQ(Epcs(reply), (std::vector<slam::Epc>{EpcOf(2), EpcOf(5), EpcOf(3), EpcOf(1)}));
  EXPECT_TRUE(Answer(store_, Box(10, 10, 11, 11)).results.empty());
}

TEST_F(AnswerTest, WhereReturnsTheStateTheMapperSet) {
  TagMapEntryMsg unplaced = Entry(1, 3.0, 4.0);
  unplaced.state = slam::TagState::kUnplaced;
  Add(unplaced);
  Add(Entry(2, 5.0, 4.0));
  const InventoryReplyMsg one = Answer(store_, Where(EpcOf(1)));
  ASSERT_EQ(one.results.size(), 1u);
  EXPECT_EQ(one.results[0].state, slam::TagState::kUnplaced);
  const InventoryReplyMsg two = Answer(store_, Where(EpcOf(2)));
  ASSERT_EQ(two.results.size(), 1u);
  EXPECT_EQ(two.results[0].state, slam::TagState::kPresent);
  // A later entry with a new state replaces the old one.
  unplaced.state = slam::TagState::kPresent;
  unplaced.n_reads = 9;
  Add(unplaced);
  EXPECT_EQ(Answer(store_, Where(EpcOf(1))).results.at(0).state, slam::TagState::kPresent);
}

TEST_F(AnswerTest, StateFilterKeepsOnlyTagsOfTheChosenStatesInNearAndBox) {
  // Odd tags unplaced, every third one missing (a reserved state still filters).
  for (uint64_t n = 1; n <= 12; ++n) {
    TagMapEntryMsg e = Entry(n, static_cast<double>(n), 0.0);
    e.state = n % 3 == 0   ? slam::TagState::kMissing
              : n % 2 == 1 ? slam::TagState::kUnplaced
                           : slam::TagState::kPresent;
    Add(e);
  }
  InventoryRequestMsg near = Near(0, 0, 100);
  near.state_mask = slam::TagStateBit(slam::TagState::kUnplaced);
  EXPECT_EQ(Epcs(Answer(store_, near)),
            (std::vector<slam::Epc>{EpcOf(1), EpcOf(5), EpcOf(7), EpcOf(11)}));
  InventoryRequestMsg box = Box(0, -1, 100, 1, 2);
  box.state_mask =
      slam::TagStateBit(slam::TagState::kPresent) | slam::TagStateBit(slam::TagState::kMissing);
  size_t matched = 0;
  const InventoryReplyMsg page = AnswerPage(store_, box, {}, 0, &matched);
  EXPECT_EQ(matched, 8u);  // 2 3 4 6 8 9 10 12
  ASSERT_EQ(page.results.size(), 2u);
  for (const TagMapEntryMsg& e : page.results) EXPECT_NE(e.state, slam::TagState::kUnplaced);
  EXPECT_EQ(page.message, "8 tags matched; the 2 nearest to the box centre are returned (limit 2)");
  near.state_mask = slam::TagStateBit(slam::TagState::kMoved);
  const InventoryReplyMsg none = Answer(store_, near);
  EXPECT_EQ(none.status, ReplyStatus::kOk);
  EXPECT_TRUE(none.results.empty());
  near.state_mask = 0;  // No filter: every state.
  EXPECT_EQ(Answer(store_, near).results.size(), 12u);
}

TEST(StateFilterTest, ParsesNamesSeparatedByCommasAndSaysWhatIsWrong) {
  EXPECT_EQ(ParseStateFilter("unplaced").value(), slam::TagStateBit(slam::TagState::kUnplaced));
  EXPECT_EQ(
      ParseStateFilter("missing,moved,missing").value(),
      slam::TagStateBit(slam::TagState::kMissing) | slam::TagStateBit(slam::TagState::kMoved));
  EXPECT_EQ(StateFilterText(ParseStateFilter("unplaced,present").value()), "present,unplaced");
  EXPECT_EQ(StateFilterText(0), "");
  for (const char* bad : {"", "gone", "present,", ",present", "Present", "present unplaced"}) {
    StatusOr<uint32_t> mask = ParseStateFilter(bad);
    ASSERT_FALSE(mask.ok()) << bad;
    EXPECT_EQ(mask.status().code(), StatusCode::kInvalidArgument);
    EXPECT_THAT(mask.status().message(), HasSubstr("present, moved, missing or unplaced")) << bad;
  }
  EXPECT_THAT(ParseStateFilter("present,gone").status().message(),
              HasSubstr("'gone' is not a tag state"));
  // Control characters never reach a message (replies carry no control characters).
  EXPECT_THAT(ParseStateFilter("pre\nsent").status().message(),
              HasSubstr("state filter 'pre?sent': 'pre?sent' is not"));
}

TEST(ValidateRequestTest, StateFilterIsForNearAndBoxAndNamesKnownStatesOnly) {
  InventoryRequestMsg where = Where(EpcOf(1));
  where.state_mask = slam::TagStateBit(slam::TagState::kPresent);
  EXPECT_THAT(ValidateRequest(where).message(), HasSubstr("applies to near and box"));
  InventoryRequestMsg box = Box(0, 0, 1, 1);
  box.state_mask = slam::kAllTagStatesMask;
  EXPECT_TRUE(ValidateRequest(box).ok());
  box.state_mask = 1u << 7;
  EXPECT_THAT(ValidateRequest(box).message(), HasSubstr("unknown tag state"));
}

TEST_F(AnswerTest, NearAndBoxEqualSortedBruteForceOnRandomMaps) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coord(-60.0, 60.0);
  std::vector<TagMapEntryMsg> all;
  for (uint64_t n = 0; n < 3000; ++n) {
    // Coarse positions make equal distances, so the EPC tie-break is exercised.
    all.push_back(Entry(n, std::round(coord(rng)), std::round(coord(rng))));
    Add(all.back());
  }
  for (int q = 0; q < 200; ++q) {
    const double cx = std::round(coord(rng)), cy = std::round(coord(rng));
    const double r = std::uniform_real_distribution<double>(0.0, 25.0)(rng);
    const uint32_t limit = std::uniform_int_distribution<uint32_t>(1, 300)(rng);
    const bool box = q % 2 == 1;
    const double x0 = cx - r, x1 = cx + 0.5 * r, y0 = cy - 0.7 * r, y1 = cy + r;
    std::vector<std::tuple<double, slam::Epc>> expected;
    for (const TagMapEntryMsg& e : all) {
      if (box ? (e.x_m >= x0 && e.x_m <= x1 && e.y_m >= y0 && e.y_m <= y1)
              : (e.x_m - cx) * (e.x_m - cx) + (e.y_m - cy) * (e.y_m - cy) <= r * r) {
        const double ox = box ? 0.5 * (x0 + x1) : cx, oy = box ? 0.5 * (y0 + y1) : cy;
        expected.emplace_back(std::hypot(e.x_m - ox, e.y_m - oy), e.epc);
      }
    }
    std::sort(expected.begin(), expected.end());
    if (expected.size() > limit) expected.resize(limit);
    const InventoryReplyMsg reply =
        Answer(store_, box ? Box(x0, y0, x1, y1, limit) : Near(cx, cy, r, limit));
    ASSERT_EQ(reply.status, ReplyStatus::kOk);
    std::vector<slam::Epc> want;
    for (const auto& [d, epc] : expected) want.push_back(epc);
    ASSERT_EQ(Epcs(reply), want) << "query " << q;
  }
}

// ---- store ----

TEST(TagStoreTest, ReplacingAnEntryMovesItInTheIndex) {
  TagStore store(1.0);
  ASSERT_TRUE(store.Upsert(Entry(1, 0.0, 0.0)).ok());
  ASSERT_TRUE(store.Upsert(Entry(1, 0.0, 0.0)).ok());  // Unchanged: not an update.
  EXPECT_EQ(store.updates(), 1u);
  TagMapEntryMsg moved = Entry(1, 50.0, 50.0);
  moved.map_version = 3;  // A restarted mapper counting again: the latest still wins.
  ASSERT_TRUE(store.Upsert(moved).ok());
  EXPECT_EQ(store.size(), 1u);
  EXPECT_EQ(store.updates(), 2u);
  EXPECT_EQ(store.map_version(), 3u);
  EXPECT_EQ(*store.Find(EpcOf(1)), moved);
  int near_old = 0, near_new = 0;
  store.ForEachInDisc(0, 0, 5, [&](const TagMapEntryMsg&) { ++near_old; });
  store.ForEachInDisc(50, 50, 1, [&](const TagMapEntryMsg&) { ++near_new; });
  EXPECT_EQ(near_old, 0);
  EXPECT_EQ(near_new, 1);
  EXPECT_EQ(store.Find(EpcOf(2)), nullptr);
}

TEST(TagStoreTest, RefusesEntriesTheIndexCannotHold) {
  TagStore store;
  EXPECT_EQ(store.Upsert(Entry(1, kNaN, 0.0)).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(store.Upsert(Entry(1, 0.0, 2e6)).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(store.Upsert(Entry(1, 0.0, 0.0, -1.0)).code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(store.empty());
}

}  // namespace
}  // namespace tagfleet::inventory
