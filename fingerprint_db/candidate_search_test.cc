#include "fingerprint_db/candidate_search.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "fingerprint_db/fingerprint_store.h"
#include "fingerprint_db/fingerprint_tables.h"
#include "fingerprint_db/record_apply.h"
#include "fingerprint_db/testing/synthetic_warehouse.h"
#include "fingerprint_db/testing/temp_dir.h"
#include "slam/similarity/combined_fingerprint.h"
#include "slam/similarity/combined_fingerprint_builder.h"
#include "slam/similarity/seq_similarity.h"
#include "slam/similarity/single_similarity.h"
#include "slam/similarity/term_similarity.h"
#include "slam/similarity/test_fingerprints.h"

namespace tagfleet::db {
namespace {

using slam::SimilarityMeasure;

// One robot's stored data before it goes into tables: inquiries by seq and combined windows.
struct RobotData {
  std::string id;
  std::vector<uint64_t> seqs;
  std::vector<slam::Fingerprint> inquiries;
  struct Window {
    size_t first = 0;  // Index into inquiries.
    size_t last = 0;
    // Members when not every inquiry in [first, last] is one (the builder skips inquiries taken
    // while not moving); empty means all of them.
    std::vector<size_t> members;
  };
  std::vector<size_t> Members(const Window& w) const {
    if (!w.members.empty()) return w.members;
    std::vector<size_t> all;
    for (size_t i = w.first; i <= w.last; ++i) all.push_back(i);
    return all;
  }
  std::vector<Window> windows;
};

slam::CombinedFingerprint CombinedOf(const RobotData& r, const RobotData::Window& w) {
  std::vector<const slam::Fingerprint*> window;
  for (size_t i : r.Members(w)) window.push_back(&r.inquiries[i]);
  return slam::CombineWindow(window, r.seqs[w.first], r.seqs[w.last]);
}

// Adds the robots' inquiries and combined fingerprints to tables, interleaving robots at random
// (as messages arrive at the mapper).
void Fill(FingerprintTables& tables, const std::vector<RobotData>& robots, std::mt19937& rng) {
  std::vector<uint32_t> index;
  std::vector<size_t> next_inquiry(robots.size(), 0);
  std::vector<size_t> next_window(robots.size(), 0);
  for (const RobotData& r : robots) index.push_back(tables.AddRobot(r.id));
  std::vector<uint32_t> ids;
  WindowTagChecker checker;
  while (true) {
    std::vector<size_t> open;
    for (size_t k = 0; k < robots.size(); ++k) {
      if (next_inquiry[k] < robots[k].inquiries.size()) open.push_back(k);
    }
    if (open.empty()) break;
    const size_t k = open[rng() % open.size()];
    const RobotData& r = robots[k];
    const size_t i = next_inquiry[k]++;
    tables.AddInquiry(index[k], r.seqs[i], static_cast<double>(i), r.inquiries[i]);
    while (next_window[k] < r.windows.size() && r.windows[next_window[k]].last == i) {
      const RobotData::Window& w = r.windows[next_window[k]++];
      const slam::CombinedFingerprint c = CombinedOf(r, w);
      std::vector<uint64_t> seqs;
      for (size_t m : r.Members(w)) seqs.push_back(r.seqs[m]);
      ASSERT_TRUE(ResolveWindow(tables, index[k], seqs, ids).ok());
      ASSERT_TRUE(checker.Check(tables, ids, c).ok());
      tables.AddCombined(index[k], c, ids);
    }
  }
}

// How often each search path ran, so the tests can insist that all of them were exercised.
struct PathCounts {
  int threshold_only = 0;  // Answered by pruned searches alone.
  int exhaustive = 0;
  int pruned_by_bound = 0;  // Queries in which some reached candidate was dropped by its bound.
};

void ExpectSameAsBruteForce(CandidateSearch& search, const FingerprintTables& tables,
                            const QueryRequest& request, const std::string& what,
                            PathCounts* paths = nullptr) {
  StatusOr<std::vector<QueryMatch>> indexed = search.Query(tables, request);
  StatusOr<std::vector<QueryMatch>> brute = BruteForceQuery(tables, request);
  ASSERT_TRUE(indexed.ok()) << indexed.status().ToString();
  ASSERT_TRUE(brute.ok()) << brute.status().ToString();
  ASSERT_EQ(indexed->size(), brute->size()) << what;
  for (size_t i = 0; i < brute->size(); ++i) {
    EXPECT_EQ((*indexed)[i], (*brute)[i])
        << what << " rank " << i << ": index " << (*indexed)[i].robot << "/" << (*indexed)[i].seq
        << " " << (*indexed)[i].similarity << " brute " << (*brute)[i].robot << "/"
        << (*brute)[i].seq << " " << (*brute)[i].similarity;
  }
  for (const QueryMatch& m : *brute) EXPECT_GT(m.similarity, request.min_similarity);
  if (paths) {
    const QueryStats& st = search.last_stats();
    (st.exhaustive ? paths->exhaustive : paths->threshold_only) += 1;
    if (!st.exhaustive && st.scored < st.candidates) ++paths->pruned_by_bound;
  }
}

std::vector<RobotData> RandomRobots(std::mt19937& rng, int num_robots, int inquiries,
                                    slam::TagIndex universe) {
  std::vector<RobotData> robots;
  for (int k = 0; k < num_robots; ++k) {
    RobotData r;
    r.id = "robot-" + std::string(1, static_cast<char>('a' + (num_robots - k)));  // Not id order.
    uint64_t seq = 0;
    for (int i = 0; i < inquiries; ++i) {
      seq += 1 + rng() % 3;  // Odometry messages take the seqs in between.
      r.seqs.push_back(seq);
      r.inquiries.push_back(slam::testing::RandomFingerprint(rng, 2, universe, 0.08, 6, 4));
      const size_t len = 1 + rng() % 5;
      if (static_cast<size_t>(i) + 1 >= len && rng() % 5 != 0) {
        r.windows.push_back({static_cast<size_t>(i) + 1 - len, static_cast<size_t>(i), {}});
      }
    }
    robots.push_back(std::move(r));
  }
  return robots;
}

TEST(CandidateSearchTest, EqualsBruteForceOnRandomData) {
  std::mt19937 rng(2024);
  int queries = 0;
  std::map<SimilarityMeasure, PathCounts> paths;
  for (int trial = 0; trial < 6; ++trial) {
    FingerprintTables tables;
    for (slam::TagIndex t = 0; t < 64; ++t) {
      char hex[25];
      std::snprintf(hex, sizeof(hex), "%024X", t + 1);
      tables.tags().Intern(*slam::Epc::Parse(hex));
    }
    // A small universe makes equal fingerprints, hence exact ties, common.
    const slam::TagIndex universe = trial % 2 == 0 ? 12 : 48;
    const std::vector<RobotData> robots = RandomRobots(rng, 3, 120, universe);
    Fill(tables, robots, rng);
    CandidateSearch search;
    for (int q = 0; q < 60; ++q) {
      // Half the queries are stored windows, half are fresh ones.
      const RobotData& r = robots[rng() % robots.size()];
      RobotData fresh = RandomRobots(rng, 1, 6, universe)[0];
      fresh.windows = {{0, 1 + rng() % 5, {}}};
      const bool stored = q % 2 == 0 && !r.windows.empty();
      const RobotData& source = stored ? r : fresh;
      const RobotData::Window w =
          stored ? r.windows[rng() % r.windows.size()] : fresh.windows.front();
      const slam::CombinedFingerprint combined = CombinedOf(source, w);
      QueryRequest request;
      request.inquiry = &source.inquiries[w.last];
      request.combined = &combined;
      const size_t ks[] = {1, 3, 10, 100000};
      request.top_k = ks[rng() % 4];
      // Every branch of the threshold schedule: none, below 0.3, between 0.3 and 0.5, above.
      const double mins[] = {0.0, 0.0, 0.05, 0.2, 0.35, 0.5, 0.7};
      request.min_similarity = mins[rng() % 7];
      if (stored) request.exclude_recent.push_back({r.id, r.seqs[w.last] - 20});
      if (q % 7 == 3) {
        request.accept = [](std::string_view, uint64_t seq) { return seq % 3 != 0; };
      }
      for (SimilarityMeasure m : slam::kAllSimilarityMeasures) {
        request.measure = m;
        ExpectSameAsBruteForce(search, tables, request,
                               "trial " + std::to_string(trial) + " query " + std::to_string(q) +
                                   " " + std::string(slam::SimilarityMeasureName(m)),
                               &paths[m]);
        ++queries;
      }
    }
  }
  EXPECT_EQ(queries, 6 * 60 * 3);
  for (const auto& [m, p] : paths) {
    EXPECT_GT(p.threshold_only, 20) << slam::SimilarityMeasureName(m);
    EXPECT_GT(p.exhaustive, 20) << slam::SimilarityMeasureName(m);
    EXPECT_GT(p.pruned_by_bound, 5) << slam::SimilarityMeasureName(m);
  }
}

TEST(CandidateSearchTest, EqualsBruteForceOnSimulatedWarehouseData) {
  testing::WarehouseOptions o;
  o.aisles = 4;
  o.aisle_length_m = 15.0;
  testing::SyntheticWarehouse warehouse(o, 7);
  FingerprintTables tables;
  for (uint32_t t = 0; t < warehouse.num_tags(); ++t) {
    tables.tags().Intern(testing::SyntheticWarehouse::EpcOf(t));
  }
  std::vector<RobotData> robots;
  for (int k = 0; k < 3; ++k) {
    RobotData r;
    r.id = "agv-" + std::to_string(k);
    StatusOr<slam::CombinedFingerprintBuilder> builder =
        slam::CombinedFingerprintBuilder::Create(slam::CombinedFingerprintOptions{});
    ASSERT_TRUE(builder.ok());
    std::vector<size_t> moving;
    for (const testing::WarehouseStep& s : warehouse.Drive(500)) {
      const slam::Inquiry inquiry{r.id, s.stamp_s, s.fingerprint};
      StatusOr<slam::CombinedFingerprintBuilder::Step> step =
          builder->Add(s.inquiry_seq, inquiry, s.odom_pose);
      ASSERT_TRUE(step.ok()) << step.status().ToString();
      r.seqs.push_back(s.inquiry_seq);
      r.inquiries.push_back(s.fingerprint);
      if (step->moving()) moving.push_back(r.inquiries.size() - 1);
      if (step->combined) {
        // The window: the last n moving inquiries.
        RobotData::Window w;
        w.members.assign(moving.end() - step->combined->n, moving.end());
        w.first = w.members.front();
        w.last = w.members.back();
        r.windows.push_back(w);
        // Same window as the builder's (CombineWindow leaves the path length to the builder).
        slam::CombinedFingerprint mine = CombinedOf(r, r.windows.back());
        mine.path_length_m = step->combined->path_length_m;
        ASSERT_EQ(mine, *step->combined);
      }
    }
    robots.push_back(std::move(r));
  }
  std::mt19937 rng(3);
  Fill(tables, robots, rng);
  ASSERT_GT(tables.num_combined(), 1000u);
  CandidateSearch search;
  size_t nonempty = 0;
  std::map<SimilarityMeasure, PathCounts> paths;
  for (const RobotData& r : robots) {
    for (size_t w = 0; w < r.windows.size(); w += 37) {
      const slam::CombinedFingerprint combined = CombinedOf(r, r.windows[w]);
      QueryRequest request;
      request.inquiry = &r.inquiries[r.windows[w].last];
      request.combined = &combined;
      request.top_k = 5;
      request.min_similarity = 0.05;
      // The pipeline's same-robot exclusion, as a seq bound: ~10 m of path at 10 inquiries/m.
      const uint64_t newest = r.seqs[r.windows[w].last];
      request.exclude_recent.push_back({r.id, newest > 200 ? newest - 200 : 0});
      for (SimilarityMeasure m : slam::kAllSimilarityMeasures) {
        request.measure = m;
        ExpectSameAsBruteForce(search, tables, request,
                               r.id + " window " + std::to_string(w) + " " +
                                   std::string(slam::SimilarityMeasureName(m)),
                               &paths[m]);
        StatusOr<std::vector<QueryMatch>> result = search.Query(tables, request);
        if (result.ok() && !result->empty()) ++nonempty;
        // Exact scoring is confined to the few candidates that can reach the top k.
        EXPECT_LE(search.last_stats().rescored, search.last_stats().candidates);
      }
    }
  }
  EXPECT_GT(nonempty, 30u) << "revisits should produce matches";
  for (const auto& [m, p] : paths) {
    EXPECT_GT(p.threshold_only, 5) << slam::SimilarityMeasureName(m);
    EXPECT_GT(p.pruned_by_bound, 5) << slam::SimilarityMeasureName(m);
  }
}

// The lemma the index rests on: a candidate that shares no tag with the query on some antenna
// scores 0 under all three measures, so skipping it loses nothing above a threshold >= 0.
TEST(CandidateSearchTest, NoSharedTagOnSomeAntennaMeansSimilarityZero) {
  std::mt19937 rng(99);
  int checked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<slam::Fingerprint> q, c;
    for (int i = 0; i < 3; ++i) q.push_back(slam::testing::RandomFingerprint(rng, 2, 20, 0.1));
    for (int i = 0; i < 3; ++i) c.push_back(slam::testing::RandomFingerprint(rng, 2, 20, 0.1));
    const size_t a = rng() % 2;
    // Remove from the candidate every tag the query window saw on antenna a.
    const slam::CombinedFingerprint qc = slam::CombineWindow(slam::WindowOf(q), 1, 3);
    if (qc.antennas.empty()) continue;
    for (slam::Fingerprint& f : c) {
      std::erase_if(f.antennas[a], [&](const slam::TagCount& t) {
        return std::any_of(qc.antennas[a].sums.begin(), qc.antennas[a].sums.end(),
                           [&](const slam::TagCount& s) { return s.tag == t.tag; });
      });
    }
    const slam::CombinedFingerprint cc = slam::CombineWindow(slam::WindowOf(c), 1, 3);
    EXPECT_EQ(slam::SeqSimilarity(qc, cc), 0.0);
    EXPECT_EQ(slam::TermSimilarity(qc, slam::WindowOf(c)), 0.0);
    EXPECT_EQ(slam::SingleSimilarity(q.back(), c.back()), 0.0);
    ++checked;
  }
  EXPECT_GT(checked, 1900);
}

TEST(CandidateSearchTest, RejectsMalformedQueries) {
  FingerprintTables tables;
  CandidateSearch search;
  QueryRequest request;
  request.measure = SimilarityMeasure::kSeq;
  EXPECT_EQ(search.Query(tables, request).status().code(), StatusCode::kInvalidArgument);
  request.measure = SimilarityMeasure::kSingle;
  EXPECT_EQ(search.Query(tables, request).status().code(), StatusCode::kInvalidArgument);
  slam::Fingerprint f;
  f.antennas = {{{3, 1}, {1, 1}}};  // Not canonical.
  request.inquiry = &f;
  EXPECT_EQ(search.Query(tables, request).status().code(), StatusCode::kInvalidArgument);
  f.antennas = {{{1, 1}}};
  request.min_similarity = -0.1;
  EXPECT_EQ(search.Query(tables, request).status().code(), StatusCode::kInvalidArgument);
  request.min_similarity = 0.0;
  StatusOr<std::vector<QueryMatch>> empty = search.Query(tables, request);
  ASSERT_TRUE(empty.ok());
  EXPECT_TRUE(empty->empty());
}

// Through the store: the index rebuilt by recovery (snapshot + WAL replay) answers as before.
TEST(CandidateSearchTest, StoreQueriesSurviveReopen) {
  testing::TempDir dir;
  testing::WarehouseOptions o;
  o.aisles = 3;
  o.aisle_length_m = 10.0;
  testing::SyntheticWarehouse warehouse(o, 11);
  std::vector<slam::CombinedFingerprint> queries;
  std::vector<std::vector<QueryMatch>> before;
  StoreOptions options;
  options.sync_interval_s = 0.0;
  auto run_queries = [&](FingerprintStore& store) {
    std::vector<std::vector<QueryMatch>> out;
    for (const slam::CombinedFingerprint& c : queries) {
      QueryRequest request;
      request.measure = SimilarityMeasure::kTerm;
      request.combined = &c;
      request.top_k = 4;
      StatusOr<std::vector<QueryMatch>> indexed = store.Query(request);
      StatusOr<std::vector<QueryMatch>> brute = store.BruteForceQuery(request);
      EXPECT_TRUE(indexed.ok() && brute.ok());
      EXPECT_EQ(*indexed, *brute);
      out.push_back(*indexed);
    }
    return out;
  };
  {
    auto store = FingerprintStore::Open(dir.path(), options);
    ASSERT_TRUE(store.ok());
    for (uint32_t t = 0; t < warehouse.num_tags(); ++t) {
      ASSERT_TRUE((*store)->InternTag(testing::SyntheticWarehouse::EpcOf(t)).ok());
    }
    for (int k = 0; k < 2; ++k) {
      const std::string robot = "agv-" + std::to_string(k);
      auto builder = slam::CombinedFingerprintBuilder::Create(slam::CombinedFingerprintOptions{});
      ASSERT_TRUE(builder.ok());
      std::vector<uint64_t> moving;
      int i = 0;
      for (const testing::WarehouseStep& s : warehouse.Drive(300)) {
        ASSERT_TRUE((*store)->PutOdometry(s.odometry_seq, {robot, s.stamp_s, s.odom_pose}).ok());
        const slam::Inquiry inquiry{robot, s.stamp_s, s.fingerprint};
        ASSERT_TRUE((*store)->PutInquiry(s.inquiry_seq, inquiry).ok());
        auto step = builder->Add(s.inquiry_seq, inquiry, s.odom_pose);
        ASSERT_TRUE(step.ok());
        if (step->moving()) moving.push_back(s.inquiry_seq);
        if (step->combined) {
          const std::vector<uint64_t> window(moving.end() - step->combined->n, moving.end());
          StatusOr<PutOutcome> put = (*store)->PutCombined(robot, *step->combined, window);
          ASSERT_TRUE(put.ok()) << put.status().ToString();
          if (++i % 40 == 0) queries.push_back(*step->combined);
        }
      }
      if (k == 0) {
        ASSERT_TRUE((*store)->Snapshot().ok());
      }
    }
    before = run_queries(**store);
  }
  auto store = FingerprintStore::Open(dir.path(), options);
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  EXPECT_GT((*store)->recovery_report().snapshot_number, 0u);
  EXPECT_EQ(run_queries(**store), before);
  EXPECT_FALSE(before.empty());
}

}  // namespace
}  // namespace tagfleet::db
