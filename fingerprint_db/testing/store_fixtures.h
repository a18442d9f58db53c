#ifndef TAGFLEET_FINGERPRINT_DB_TESTING_STORE_FIXTURES_H_
#define TAGFLEET_FINGERPRINT_DB_TESTING_STORE_FIXTURES_H_

// Small deterministic inputs for the store tests.

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "fingerprint_db/fingerprint_store.h"
#include "fingerprint_db/testing/deterministic_records.h"
#include "slam/core/fingerprint.h"
#include "slam/similarity/combined_fingerprint.h"

namespace tagfleet::db::testing {

// Interns tags 0..num_tags-1 with distinct EPCs.
inline void InternTags(FingerprintStore& store, uint32_t num_tags) {
  for (uint32_t t = 0; t < num_tags; ++t) {
    StatusOr<slam::TagIndex> index = store.InternTag(EpcFor(t));
    ASSERT_TRUE(index.ok()) << index.status().ToString();
    ASSERT_EQ(*index, t);
  }
}

}  // namespace tagfleet::db::testing

#endif  // TAGFLEET_FINGERPRINT_DB_TESTING_STORE_FIXTURES_H_
