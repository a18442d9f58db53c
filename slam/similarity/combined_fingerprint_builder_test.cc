#include "slam/similarity/combined_fingerprint_builder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "slam/similarity/term_similarity.h"
#include "slam/similarity/test_fingerprints.h"

namespace tagfleet::slam {
namespace {

using Outcome = CombinedFingerprintBuilder::Outcome;
using testing::Fp;

CombinedFingerprintBuilder MakeBuilder(const CombinedFingerprintOptions& options = {}) {
  StatusOr<CombinedFingerprintBuilder> builder = CombinedFingerprintBuilder::Create(options);
  EXPECT_TRUE(builder.ok()) << builder.status().ToString();
  return std::move(builder).value();
}

Inquiry MakeInquiry(double stamp_s, Fingerprint f, const std::string& robot = "r1") {
  Inquiry q;
  q.robot = robot;
  q.stamp_s = stamp_s;
  q.fingerprint = std::move(f);
  return q;
}

// Inquiry number i sees tag i on the left and tag 100 + i on the right, once each, so a window's
// sums show exactly which inquiries it holds.
Fingerprint Numbered(uint32_t i) { return Fp({{{i, 1}}, {{100 + i, 1}}}); }

CombinedFingerprintBuilder::Step AddAt(CombinedFingerprintBuilder& b, uint64_t seq, double x_m,
                                       double y_m, Fingerprint f) {
  StatusOr<CombinedFingerprintBuilder::Step> step =
      b.Add(seq, MakeInquiry(static_cast<double>(seq), std::move(f)), Pose2(x_m, y_m, 0.0));
  EXPECT_TRUE(step.ok()) << step.status().ToString();
  return std::move(step).value();
}

TEST(CombinedFingerprintBuilderTest, WindowByDistanceOnAStraightLine) {
  // ϑ_D = 1 m, 3/m, inquiries every 0.25 m at x = 0.25·seq.
  //   seq 0: the first pose shows no motion -> not moving, only the reference.
  //   seq 1, 2: windows {1}, {1,2} hold 1 and 2 < 3·max(L, 1 m) = 3 inquiries -> too sparse.
  //   seq 3: {1,2,3}, L = 0.5 m, 3 ≥ 3 -> formed.
  //   seq 5: x = 1.25, seq 1 at x = 0.25 is exactly 1.0 m away (≤ ϑ_D) -> {1..5}, L = 1 m.
  //   seq 6: x = 1.5, seq 1 is 1.25 m away -> {2..6}.
  CombinedFingerprintBuilder b = MakeBuilder();
  EXPECT_EQ(AddAt(b, 0, 0.0, 0, Numbered(0)).outcome, Outcome::kNotMoving);
  EXPECT_EQ(AddAt(b, 1, 0.25, 0, Numbered(1)).outcome, Outcome::kTooSparse);
  EXPECT_EQ(AddAt(b, 2, 0.5, 0, Numbered(2)).outcome, Outcome::kTooSparse);
  auto s3 = AddAt(b, 3, 0.75, 0, Numbered(3));
  ASSERT_EQ(s3.outcome, Outcome::kFormed);
  EXPECT_EQ(s3.combined->oldest_seq, 1u);
  EXPECT_EQ(s3.combined->newest_seq, 3u);
  EXPECT_EQ(s3.combined->n, 3u);
  EXPECT_DOUBLE_EQ(s3.combined->path_length_m, 0.5);
  AddAt(b, 4, 1.0, 0, Numbered(4));
  auto s5 = AddAt(b, 5, 1.25, 0, Numbered(5));
  ASSERT_EQ(s5.outcome, Outcome::kFormed);
  EXPECT_EQ(s5.combined->oldest_seq, 1u);
  EXPECT_EQ(s5.combined->n, 5u);
  EXPECT_DOUBLE_EQ(s5.combined->path_length_m, 1.0);
  auto s6 = AddAt(b, 6, 1.5, 0, Numbered(6));
  ASSERT_EQ(s6.outcome, Outcome::kFormed);
  EXPECT_EQ(s6.combined->oldest_seq, 2u);
  EXPECT_EQ(s6.combined->n, 5u);
  EXPECT_EQ(s6.combined->antennas[0].sums, (SparseCounts{{2, 1}, {3, 1}, {4, 1}, {5, 1}, {6, 1}}));
  EXPECT_EQ(s6.combined->antennas[1].sums,
            (SparseCounts{{102, 1}, {103, 1}, {104, 1}, {105, 1}, {106, 1}}));
  // Its scalars and self score are those of CombineWindow over the same five inquiries.
  const std::vector<Fingerprint> members = {Numbered(2), Numbered(3), Numbered(4), Numbered(5),
                                            Numbered(6)};
  CombinedFingerprint expected = CombineWindow(WindowOf(members), 2, 6);
  expected.path_length_m = 1.0;
  EXPECT_EQ(*s6.combined, expected);
}

TEST(CombinedFingerprintBuilderTest, WindowStopsAtTheFirstInquiryOutside) {
  // Out along y = 0 and back along y = 0.5, ϑ_D = 1 m, no density check:
  //   seq 1..6 at x = 0, 0.5, ..., 2.5 (y = 0); seq 7..11 at x = 2.0, 1.5, ..., 0.0 (y = 0.5).
  // At seq 11, (0, 0.5): seq 10 (0.5 m) and seq 9 (1.0 m) are inside, seq 8 (1.5 m) is not, so the
  // window is {9, 10, 11} although seq 1 and 2 (0.5 m and 0.71 m away) lie within ϑ_D again.
  CombinedFingerprintOptions options;
  options.min_inquiries_per_m = 0.0;
  options.max_path_factor = 10.0;
  CombinedFingerprintBuilder b = MakeBuilder(options);
  AddAt(b, 0, -0.5, 0, Numbered(0));
  for (uint32_t i = 1; i <= 6; ++i) AddAt(b, i, 0.5 * (i - 1), 0.0, Numbered(i));
  CombinedFingerprintBuilder::Step last;
  for (uint32_t i = 7; i <= 11; ++i) last = AddAt(b, i, 0.5 * (11 - i), 0.5, Numbered(i));
  ASSERT_EQ(last.outcome, Outcome::kFormed);
  EXPECT_EQ(last.combined->oldest_seq, 9u);
  EXPECT_EQ(last.combined->n, 3u);
  EXPECT_EQ(last.combined->antennas[0].sums, (SparseCounts{{9, 1}, {10, 1}, {11, 1}}));
}

TEST(CombinedFingerprintBuilderTest, StoppedInquiriesJoinNoWindow) {
  // Run 1 drives x = 0, 0.25, ..., 1.5. Run 2 is the same but stands still at x = 0.5 for five
  // extra inquiries that see tag 999, then creeps 5 mm (less than min_step_m = 2 cm). Those six
  // are not moving, and every window afterwards holds the same inquiries as in run 1.
  CombinedFingerprintBuilder run1 = MakeBuilder();
  CombinedFingerprintBuilder run2 = MakeBuilder();
  uint64_t seq2 = 0;
  std::vector<CombinedFingerprint> formed1, formed2;
  for (uint32_t i = 0; i <= 6; ++i) {
    const double x = 0.25 * i;
    auto s1 = AddAt(run1, i, x, 0, Numbered(i));
    if (s1.combined) formed1.push_back(*s1.combined);
    auto s2 = AddAt(run2, seq2++, x, 0, Numbered(i));
    if (s2.combined) formed2.push_back(*s2.combined);
    if (i == 2) {
      for (int k = 0; k < 5; ++k) {
        EXPECT_EQ(AddAt(run2, seq2++, x, 0, Fp({{{999, 3}}, {{999, 3}}})).outcome,
                  Outcome::kNotMoving);
      }
      EXPECT_EQ(AddAt(run2, seq2++, x + 0.005, 0, Fp({{{999, 1}}, {}})).outcome,
                Outcome::kNotMoving);
    }
  }
  ASSERT_EQ(formed1.size(), 4u);  // At seq 3, 4, 5, 6 (see WindowByDistanceOnAStraightLine).
  ASSERT_EQ(formed2.size(), formed1.size());
  for (size_t k = 0; k < formed1.size(); ++k) {
    EXPECT_EQ(formed2[k].n, formed1[k].n);
    EXPECT_EQ(formed2[k].antennas, formed1[k].antennas);
    EXPECT_EQ(formed2[k].term_self_score, formed1[k].term_self_score);
    EXPECT_EQ(formed2[k].newest_seq, formed1[k].newest_seq + 6);  // Six extra inquiries.
  }
}

TEST(CombinedFingerprintBuilderTest, SlowCreepCountsOnceItAddsUpToAStep) {
  // Steps of 1.5 cm from the last moving position: 1.5 cm < 2 cm is not moving, 3 cm is.
  CombinedFingerprintOptions options;
  options.min_inquiries_per_m = 0.0;
  CombinedFingerprintBuilder b = MakeBuilder(options);
  AddAt(b, 0, 0.0, 0, Numbered(0));
  EXPECT_EQ(AddAt(b, 1, 0.015, 0, Numbered(1)).outcome, Outcome::kNotMoving);
  EXPECT_EQ(AddAt(b, 2, 0.030, 0, Numbered(2)).outcome, Outcome::kFormed);
  EXPECT_EQ(AddAt(b, 3, 0.045, 0, Numbered(3)).outcome, Outcome::kNotMoving);
  EXPECT_EQ(AddAt(b, 4, 0.060, 0, Numbered(4)).outcome, Outcome::kFormed);
  EXPECT_EQ(b.history_size(), 2u);
}

TEST(CombinedFingerprintBuilderTest, MinimumDensityRejectsSparseWindows) {
  // ϑ_D = 1 m, 3/m. Spacing 0.5 m: the window at x holds x, x - 0.5, x - 1.0, n = 3, L = 1 m,
  // 3 ≥ 3·1 -> formed. Spacing 0.6 m: x, x - 0.6 (x - 1.2 is outside), n = 2 < 3 -> never formed.
  for (const auto& [spacing_m, expect_formed] : {std::pair{0.5, true}, std::pair{0.6, false}}) {
    CombinedFingerprintBuilder b = MakeBuilder();
    int formed = 0;
    for (uint32_t i = 0; i < 20; ++i) {
      auto step = AddAt(b, i, spacing_m * i, 0, Numbered(i));
      if (i > 0) {
        EXPECT_TRUE(step.moving());
      }
      if (step.combined) {
        ++formed;
        EXPECT_EQ(step.combined->n, 3u);
      }
    }
    EXPECT_EQ(formed > 0, expect_formed) << "spacing " << spacing_m;
  }
}

TEST(CombinedFingerprintBuilderTest, DensityIsMeasuredAlongTheTravelledPath) {
  // A U-turn: seq 1..5 at x = 0.5, 1.0, 1.5, 1.0, 0.5. At seq 5 all five lie within 1 m of
  // x = 0.5, but the window travelled L = 4·0.5 = 2 m and needs 3·2 = 6 > 5 inquiries: too sparse.
  // At seq 6 (x = 0) the window is {4, 5, 6} (seq 3 is 1.5 m away), L = 1 m, 3 ≥ 3: formed.
  CombinedFingerprintBuilder b = MakeBuilder();
  AddAt(b, 0, 0.0, 0, Numbered(0));
  const double xs[] = {0.5, 1.0, 1.5, 1.0, 0.5};
  for (uint32_t i = 1; i <= 4; ++i) AddAt(b, i, xs[i - 1], 0, Numbered(i));
  EXPECT_EQ(AddAt(b, 5, xs[4], 0, Numbered(5)).outcome, Outcome::kTooSparse);
  auto s6 = AddAt(b, 6, 0.0, 0, Numbered(6));
  ASSERT_EQ(s6.outcome, Outcome::kFormed);
  EXPECT_EQ(s6.combined->oldest_seq, 4u);
  EXPECT_EQ(s6.combined->n, 3u);
}

TEST(CombinedFingerprintBuilderTest, ZeroDensityFormsAtEveryMovingInquiry) {
  CombinedFingerprintOptions options;
  options.min_inquiries_per_m = 0.0;
  CombinedFingerprintBuilder b = MakeBuilder(options);
  EXPECT_EQ(AddAt(b, 0, 0.0, 0, Numbered(0)).outcome, Outcome::kNotMoving);
  auto s1 = AddAt(b, 1, 0.25, 0, Numbered(1));
  ASSERT_EQ(s1.outcome, Outcome::kFormed);
  EXPECT_EQ(s1.combined->n, 1u);
}

TEST(CombinedFingerprintBuilderTest, PathCapBoundsWindowAndHistory) {
  // Shuttling between x = 0 and x = 0.5 in 0.25 m steps never leaves ϑ_D = 1 m. The cap of
  // 3·1 m of path keeps inquiries 0, 0.25, ..., 3.0 m of path behind the newest: 13 of them.
  CombinedFingerprintBuilder b = MakeBuilder();
  const double xs[] = {0.0, 0.25, 0.5, 0.25};
  CombinedFingerprintBuilder::Step last;
  for (uint32_t i = 0; i < 10000; ++i) {
    last = AddAt(b, i, xs[i % 4], 0, Fp({{{i % 7, 1}}, {{i % 5, 1}}}));
    EXPECT_LE(b.history_size(), 13u);
  }
  ASSERT_EQ(last.outcome, Outcome::kFormed);
  EXPECT_EQ(last.combined->n, 13u);
  EXPECT_DOUBLE_EQ(last.combined->path_length_m, 3.0);
  EXPECT_EQ(b.history_size(), 13u);
}

TEST(CombinedFingerprintBuilderTest, HistoryStaysBoundedOnALongStraightRun) {
  // 0.1 m spacing over 2 km: the window holds ~11 inquiries and the history ~31 (3 m of path),
  // independent of how long the robot has been driving.
  CombinedFingerprintBuilder b = MakeBuilder();
  size_t max_history = 0;
  for (uint32_t i = 0; i < 20000; ++i) {
    auto step = AddAt(b, i, 0.1 * i, 0, Numbered(i % 50));
    max_history = std::max(max_history, b.history_size());
    if (i > 20) {
      ASSERT_EQ(step.outcome, Outcome::kFormed);
      EXPECT_GE(step.combined->n, 10u);
      EXPECT_LE(step.combined->n, 11u);
    }
  }
  EXPECT_LE(max_history, 32u);
}

TEST(CombinedFingerprintBuilderTest, RejectsBadInputWithoutChangingState) {
  CombinedFingerprintBuilder b = MakeBuilder();
  AddAt(b, 5, 0.0, 0, Numbered(0));
  auto bad = [&](uint64_t seq, double stamp_s, Fingerprint f, const std::string& robot) {
    StatusOr<CombinedFingerprintBuilder::Step> s =
        b.Add(seq, MakeInquiry(stamp_s, std::move(f), robot), Pose2(0.5, 0, 0));
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.status().code(), StatusCode::kInvalidArgument);
  };
  bad(5, 6.0, Numbered(1), "r1");                 // seq does not increase
  bad(6, 4.0, Numbered(1), "r1");                 // stamp goes back (previous: 5.0)
  bad(6, 6.0, Numbered(1), "r2");                 // another robot
  bad(6, 6.0, Fp({{{1, 1}}}), "r1");              // one antenna instead of two
  bad(6, 6.0, Fp({{{2, 1}, {1, 1}}, {}}), "r1");  // unsorted
  bad(6, 6.0, Fp({{{1, 0}}, {}}), "r1");          // zero count
  EXPECT_EQ(b.history_size(), 0u);
  EXPECT_TRUE(AddAt(b, 6, 0.5, 0, Numbered(1)).moving());
  EXPECT_EQ(b.history_size(), 1u);
}

TEST(CombinedFingerprintOptionsTest, Validate) {
  EXPECT_TRUE(CombinedFingerprintOptions{}.Validate().ok());
  auto invalid = [](auto mutate) {
    CombinedFingerprintOptions o;
    mutate(o);
    EXPECT_EQ(CombinedFingerprintBuilder::Create(o).status().code(), StatusCode::kInvalidArgument);
  };
  invalid([](auto& o) { o.window_distance_m = 0.0; });
  invalid([](auto& o) { o.window_distance_m = NAN; });
  invalid([](auto& o) { o.min_inquiries_per_m = -1.0; });
  invalid([](auto& o) { o.min_step_m = 0.0; });
  invalid([](auto& o) { o.max_path_factor = 0.5; });
  invalid([](auto& o) { o.max_path_factor = INFINITY; });
}

// An independent, deliberately naive statement of the same rules: every moving inquiry is kept,
// and each window is found and summed from scratch.
struct ReferenceInquiry {
  uint64_t seq;
  double x, y, path_m;
  Fingerprint f;
};

TEST(CombinedFingerprintBuilderTest, MatchesNaiveDefinitionOnRandomRuns) {
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> heading(-M_PI, M_PI);
  std::uniform_real_distribution<double> step_len(0.0, 0.3);
  std::bernoulli_distribution stop(0.1), turn(0.15), gap(0.05);
  CombinedFingerprintOptions options;
  options.window_distance_m = 1.5;
  options.min_inquiries_per_m = 4.0;
  options.max_path_factor = 2.5;
  CombinedFingerprintBuilder b = MakeBuilder(options);
  const double cap_m = options.max_path_factor * options.window_distance_m;
  std::vector<ReferenceInquiry> moving;
  double x = 0, y = 0, theta = 0, ref_x = 0, ref_y = 0, path = 0;
  int formed = 0, sparse = 0, stopped = 0;
  for (uint64_t seq = 0; seq < 3000; ++seq) {
    if (seq > 0 && !stop(rng)) {
      if (turn(rng)) theta = heading(rng);
      const double d = gap(rng) ? 1.0 : step_len(rng);
      x += d * std::cos(theta);
      y += d * std::sin(theta);
    }
    const Fingerprint f = testing::RandomFingerprint(rng, 2, 40, 0.2);
    auto step = AddAt(b, seq, x, y, f);

    // Naive rules.
    Outcome expected = Outcome::kNotMoving;
    const double dist = std::hypot(x - ref_x, y - ref_y);
    if (seq > 0 && dist >= options.min_step_m) {
      path += dist;
      ref_x = x;
      ref_y = y;
      moving.push_back({seq, x, y, path, f});
      size_t first = moving.size() - 1;
      while (first > 0 &&
             std::hypot(x - moving[first - 1].x, y - moving[first - 1].y) <=
                 options.window_distance_m &&
             path - moving[first - 1].path_m <= cap_m) {
        --first;
      }
      const double length = path - moving[first].path_m;
      const size_t n = moving.size() - first;
      expected = static_cast<double>(n) + 1e-9 >=
                         options.min_inquiries_per_m * std::max(length, options.window_distance_m)
                     ? Outcome::kFormed
                     : Outcome::kTooSparse;
      if (expected == Outcome::kFormed) {
        ASSERT_EQ(step.outcome, Outcome::kFormed) << "seq " << seq;
        const CombinedFingerprint& c = *step.combined;
        EXPECT_EQ(c.oldest_seq, moving[first].seq);
        EXPECT_EQ(c.newest_seq, seq);
        EXPECT_EQ(c.n, n);
        EXPECT_NEAR(c.path_length_m, length, 1e-9);
        for (size_t a = 0; a < 2; ++a) {
          std::map<TagIndex, uint32_t> sums;
          for (size_t i = first; i < moving.size(); ++i)
            for (const TagCount& t : moving[i].f.antennas[a]) sums[t.tag] += t.count;
          SparseCounts expected_sums;
          for (auto [tag, count] : sums) expected_sums.push_back({tag, count});
          EXPECT_EQ(c.antennas[a].sums, expected_sums) << "seq " << seq << " antenna " << a;
        }
        std::vector<const Fingerprint*> members;
        for (size_t i = first; i < moving.size(); ++i) members.push_back(&moving[i].f);
        EXPECT_EQ(c.term_self_score, TermWeights(c).MeanScore(members));
      }
    }
    EXPECT_EQ(step.outcome, expected) << "seq " << seq;
    formed += step.outcome == Outcome::kFormed;
    sparse += step.outcome == Outcome::kTooSparse;
    stopped += step.outcome == Outcome::kNotMoving;
  }
  // The random run exercises all three outcomes.
  EXPECT_GT(formed, 100);
  EXPECT_GT(sparse, 10);
  EXPECT_GT(stopped, 100);
}

}  // namespace
}  // namespace tagfleet::slam
