#ifndef TAGFLEET_FINGERPRINT_DB_CANDIDATE_SEARCH_H_
#define TAGFLEET_FINGERPRINT_DB_CANDIDATE_SEARCH_H_

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"
#include "fingerprint_db/fingerprint_tables.h"
#include "slam/core/fingerprint.h"
#include "slam/similarity/combined_fingerprint.h"
#include "slam/similarity/similarity_measure.h"

namespace tagfleet::db {

// Skip `robot`'s entries with seq > after_seq: the pipeline's "not the same robot's recent past",
// translated from travelled distance into a seq bound.
struct RecentExclusion {
  std::string robot;
  uint64_t after_seq = 0;
};

// "Which stored places look like this one?" The results are stored combined fingerprints, each
// identified by (robot, newest_seq), scored against the query with one of the paper's measures:
//   kSingle  SingleSimilarity(*inquiry, the candidate window's newest raw inquiry)    eqs. 3-4
//   kSeq     SeqSimilarity(*combined, candidate)                                      eqs. 5-6
//   kTerm    TermSimilarity(TermWeights(*combined), candidate window's raw inquiries) eqs. 7-12
struct QueryRequest {
  slam::SimilarityMeasure measure = slam::SimilarityMeasure::kSeq;
  // kSingle: the query window's newest raw inquiry. Unused by the other measures.
  const slam::Fingerprint* inquiry = nullptr;
  // kSeq, kTerm: the query's combined fingerprint. Unused by kSingle.
  const slam::CombinedFingerprint* combined = nullptr;
  // At most this many results, best first.
  size_t top_k = 10;
  // Only results with similarity strictly above this; must be >= 0, because a similarity of 0
  // needs no shared tag and the index finds only candidates that share one.
  double min_similarity = 0.0;
  std::vector<RecentExclusion> exclude_recent;
  // Optional further filter, called only for candidates that passed everything else.
  std::function<bool(std::string_view robot, uint64_t seq)> accept;
};

struct QueryMatch {
  std::string robot;
  uint64_t seq = 0;  // newest_seq of the matching combined fingerprint
  double similarity = 0.0;
  bool operator==(const QueryMatch&) const = default;
};

// Work done by the last query, for benchmarks and tests.
struct QueryStats {
  size_t postings_visited = 0;
  size_t candidates = 0;     // Documents reached through the postings (all rounds).
  size_t scored = 0;         // Candidates whose similarity was computed (not pruned by a bound).
  size_t rescored = 0;       // Candidates scored with the slam/ function itself.
  int threshold_rounds = 0;  // Pruned searches run (see CandidateSearch).
  bool exhaustive = false;   // Whether the unpruned search ran.
};

// InvalidArgument unless the request names the input its measure needs, with the stored antenna
// count, valid tags and min_similarity >= 0.
[[nodiscard]] Status ValidateQuery(const FingerprintTables& tables, const QueryRequest& request);

// Index-backed search (docs/fingerprint-db.md, "Index"). Holds per-document scratch arrays, so one
// object serves query after query; not thread-safe.
//
// A search at threshold θ finds every document with similarity >= θ and may skip the rest: it
// reads only the postings of the query's heaviest tags (a prefix whose leftover cannot lift a
// document that misses the prefix to θ) and drops candidates whose upper bound is below θ. A
// top-k query tries thresholds from 0.5 down; once some θ yields k documents at or above it, no
// skipped document can rank among them. Otherwise (or with top_k beyond what the thresholds find
// and min_similarity 0) the unpruned search runs. Either way the results equal BruteForceQuery.
class CandidateSearch {
 public:
  [[nodiscard]] StatusOr<std::vector<QueryMatch>> Query(const FingerprintTables& tables,
                                                        const QueryRequest& request);
  const QueryStats& last_stats() const { return stats_; }
  // Bytes of scratch held (accumulators per document and antenna, marks, dense query weights).
  size_t MemoryBytes() const;

 private:
  // Per-document accumulators: dot products per antenna, and a query stamp that says whether the
  // slot belongs to the current query, so nothing is cleared between queries.
  struct Accumulator {
    std::vector<uint32_t> stamp;
    // [doc * stride + antenna]: Σ q·c; with squares also [doc * stride + num_antennas + antenna]:
    // Σ c² over the same tags.
    std::vector<uint64_t> dots;
    std::vector<uint32_t> touched;
    uint32_t current = 0;
    size_t stride = 0;
    void Prepare(size_t num_docs, size_t slots_per_doc);
  };
  struct Candidate {
    double similarity;  // Computed like slam/ does; rescored by slam/ near the cut.
    uint32_t doc;
  };
  struct Bounded {
    double bound;  // Upper bound of the similarity (S_term: of the mean score).
    uint32_t id;   // In the searched index.
    uint32_t doc;
  };

  // Accumulates Σ q·c per (doc, antenna) over the postings of `index` for each antenna's counts
  // of the query. Documents missing an antenna's tags are dropped as soon as that antenna is done.
  void Accumulate(const InvertedIndex& index, size_t num_docs,
                  const std::vector<const slam::SparseCounts*>& query, Accumulator& acc,
                  bool squares = false);
  // The unpruned search: every document sharing a tag on every antenna, scored.
  void SearchAll(const FingerprintTables& tables, const QueryRequest& request,
                 std::vector<Candidate>& out);
  // The search at threshold theta > 0: every document with similarity >= theta (and perhaps
  // some below), scored.
  void SearchAbove(const FingerprintTables& tables, const QueryRequest& request, double theta,
                   std::vector<Candidate>& out);
  bool Admitted(const FingerprintTables& tables, const QueryRequest& request, uint32_t doc) const;
  // S_term: eq. 10 for one stored inquiry under the query's sums, memoised per query.
  double TermInquiryScore(const FingerprintTables& tables, const slam::CombinedFingerprint& query,
                          uint32_t inquiry);

  Accumulator combined_acc_;
  Accumulator inquiry_acc_;
  Accumulator memo_;                          // S_term inquiry scores in the pruned search.
  std::vector<std::vector<uint32_t>> dense_;  // [antenna][tag] = query count, 0 elsewhere
  std::vector<uint64_t> bounds_;              // Per robot: highest seq admitted.
  std::vector<uint32_t> window_;
  std::vector<slam::SparseCounts> prefix_;
  std::vector<Bounded> bounded_;
  QueryStats stats_;
};

// The reference: every stored combined fingerprint scored with the slam/ function, no index.
// Same ordering and filters as CandidateSearch::Query.
[[nodiscard]] StatusOr<std::vector<QueryMatch>> BruteForceQuery(const FingerprintTables& tables,
                                                                const QueryRequest& request);

}  // namespace tagfleet::db

#endif  // TAGFLEET_FINGERPRINT_DB_CANDIDATE_SEARCH_H_
