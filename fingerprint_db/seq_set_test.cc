#include "fingerprint_db/seq_set.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

namespace tagfleet::db {
namespace {

TEST(SeqSetTest, PrefixGrowsOnlyWhenContiguous) {
  SeqSet s;
  EXPECT_EQ(s.prefix(), 0u);
  EXPECT_TRUE(s.Insert(2));
  EXPECT_EQ(s.prefix(), 0u);
  EXPECT_TRUE(s.Insert(1));
  EXPECT_EQ(s.prefix(), 2u);
  EXPECT_FALSE(s.Insert(1));
  EXPECT_FALSE(s.Insert(2));
  EXPECT_TRUE(s.Insert(5));
  EXPECT_TRUE(s.Insert(4));
  EXPECT_EQ(s.prefix(), 2u);
  EXPECT_EQ(s.num_intervals(), 1u);
  EXPECT_TRUE(s.Insert(3));
  EXPECT_EQ(s.prefix(), 5u);
  EXPECT_EQ(s.num_intervals(), 0u);
  EXPECT_EQ(s.size(), 5u);
}

// Against std::set as the reference, over random permutations with duplicates.
TEST(SeqSetTest, AgreesWithReferenceSet) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<uint64_t> seqs;
    const int n = 1 + static_cast<int>(rng() % 300);
    for (int i = 1; i <= n; ++i) seqs.push_back(i);
    for (int i = 0; i < n / 3; ++i) seqs.push_back(1 + rng() % n);  // Resends.
    // Nearly in order: local shuffles, as after a reconnect.
    for (size_t i = 0; i + 1 < seqs.size(); ++i) {
      if (rng() % 4 == 0) std::swap(seqs[i], seqs[std::min(seqs.size() - 1, i + rng() % 7)]);
    }
    std::set<uint64_t> ref;
    SeqSet s;
    for (uint64_t q : seqs) {
      EXPECT_EQ(s.Insert(q), ref.insert(q).second);
      uint64_t p = 0;
      while (ref.count(p + 1)) ++p;
      ASSERT_EQ(s.prefix(), p);
      ASSERT_EQ(s.size(), ref.size());
    }
    for (uint64_t q = 0; q <= static_cast<uint64_t>(n) + 2; ++q) {
      EXPECT_EQ(s.Contains(q), ref.count(q) == 1) << q;
    }
  }
}

}  // namespace
}  // namespace tagfleet::db
