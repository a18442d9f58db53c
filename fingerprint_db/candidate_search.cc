#include "fingerprint_db/candidate_search.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "fingerprint_db/record_codec.h"
#include "slam/similarity/seq_similarity.h"
#include "slam/similarity/single_similarity.h"
#include "slam/similarity/sparse_dot.h"

namespace tagfleet::db {
namespace {

using slam::SimilarityMeasure;

// The index computes each candidate's similarity from integer dot products accumulated over the
// postings, with the same formulas, in the same order, as slam/ (sums of integer products are
// exact in double below 2^53). The two values are therefore equal; this margin only has to
// exceed any rounding difference, and every candidate within it of the k-th best is rescored with
// the slam/ function itself, so the returned values are slam/'s.
constexpr double kRescoreMargin = 1e-9;

struct Scored {
  double similarity;
  uint32_t doc;
};

// Similarity descending, then robot id and seq ascending: a total order, so results are unique.
bool Better(const FingerprintTables& tables, const Scored& a, const Scored& b) {
  if (a.similarity != b.similarity) return a.similarity > b.similarity;
  const CombinedEntry& x = tables.combined(a.doc);
  const CombinedEntry& y = tables.combined(b.doc);
  if (x.robot != y.robot) return tables.robot_rank(x.robot) < tables.robot_rank(y.robot);
  return x.newest_seq < y.newest_seq;
}

// Per robot index: the highest newest_seq a result may have.
std::vector<uint64_t> SeqBounds(const FingerprintTables& tables, const QueryRequest& request) {
  std::vector<uint64_t> bound(tables.num_robots(), std::numeric_limits<uint64_t>::max());
  for (const RecentExclusion& e : request.exclude_recent) {
    if (std::optional<uint32_t> r = tables.FindRobot(e.robot)) {
      bound[*r] = std::min(bound[*r], e.after_seq);
    }
  }
  return bound;
}

bool Admitted(const FingerprintTables& tables, const QueryRequest& request,
              const std::vector<uint64_t>& bounds, uint32_t doc) {
  const CombinedEntry& e = tables.combined(doc);
  if (e.newest_seq > bounds[e.robot]) return false;
  return !request.accept || request.accept(tables.robot_id(e.robot), e.newest_seq);
}

std::vector<QueryMatch> ToMatches(const FingerprintTables& tables, std::vector<Scored>& scored,
                                  const QueryRequest& request) {
  std::erase_if(scored, [&](const Scored& s) { return !(s.similarity > request.min_similarity); });
  const size_t k = std::min(request.top_k, scored.size());
  std::partial_sort(scored.begin(), scored.begin() + static_cast<std::ptrdiff_t>(k), scored.end(),
                    [&](const Scored& a, const Scored& b) { return Better(tables, a, b); });
  std::vector<QueryMatch> out;
  out.reserve(k);
  for (size_t i = 0; i < k; ++i) {
    const CombinedEntry& e = tables.combined(scored[i].doc);
    out.push_back({tables.robot_id(e.robot), e.newest_seq, scored[i].similarity});
  }
  return out;
}

// Exact scoring of one stored combined fingerprint with the slam/ function of the measure.
class ExactScorer {
 public:
  ExactScorer(const FingerprintTables& tables, const QueryRequest& request)
      : tables_(tables), request_(request) {
    if (request.measure == SimilarityMeasure::kTerm) weights_.Reset(*request.combined);
  }

  double Score(uint32_t doc) {
    switch (request_.measure) {
      case SimilarityMeasure::kSingle:
        tables_.DecodeInquiry(tables_.combined(doc).newest_inquiry, inquiry_);
        return slam::SingleSimilarity(*request_.inquiry, inquiry_);
      case SimilarityMeasure::kSeq:
        tables_.DecodeCombined(doc, combined_);
        return slam::SeqSimilarity(*request_.combined, combined_);
      case SimilarityMeasure::kTerm: {
        tables_.DecodeWindow(doc, ids_);
        if (window_.size() < ids_.size()) window_.resize(ids_.size());
        pointers_.clear();
        for (size_t i = 0; i < ids_.size(); ++i) {
          tables_.DecodeInquiry(ids_[i], window_[i]);
          pointers_.push_back(&window_[i]);
        }
        return slam::TermSimilarity(weights_, pointers_);
      }
    }
    return 0.0;
  }

 private:
  const FingerprintTables& tables_;
  const QueryRequest& request_;
  slam::TermWeights weights_;
  slam::Fingerprint inquiry_;
  slam::CombinedFingerprint combined_;
  std::vector<uint32_t> ids_;
  std::vector<slam::Fingerprint> window_;
  std::vector<const slam::Fingerprint*> pointers_;
};

}  // namespace

Status ValidateQuery(const FingerprintTables& tables, const QueryRequest& request) {
  if (!std::isfinite(request.min_similarity) || request.min_similarity < 0.0) {
    return InvalidArgumentError("min_similarity must be finite and >= 0");
  }
  const size_t antennas = tables.num_antennas();
  const size_t any_tag = std::numeric_limits<slam::TagIndex>::max();
  if (request.measure == SimilarityMeasure::kSingle) {
    if (request.inquiry == nullptr) return InvalidArgumentError("S_single query without inquiry");
    return ValidateFingerprint(*request.inquiry, antennas, any_tag);
  }
  if (request.combined == nullptr) {
    return InvalidArgumentError("S_seq or S_term query without combined fingerprint");
  }
  const slam::CombinedFingerprint& c = *request.combined;
  if (c.num_antennas() == 0) return InvalidArgumentError("query without antennas");
  if (antennas != 0 && c.num_antennas() != antennas) {
    return InvalidArgumentError("query has " + std::to_string(c.num_antennas()) +
                                " antennas, the store holds " + std::to_string(antennas));
  }
  for (const slam::CombinedAntenna& a : c.antennas) {
    TAGFLEET_RETURN_IF_ERROR(ValidateCounts(a.sums, any_tag));
  }
  return Status::Ok();
}

void CandidateSearch::Accumulator::Prepare(size_t num_docs, size_t num_antennas) {
  if (++current == 0) {  // Wrapped: stale stamps could collide, so clear them once.
    std::fill(stamp.begin(), stamp.end(), 0u);
    current = 1;
  }
  if (stamp.size() < num_docs) stamp.resize(num_docs, 0u);
  if (dots.size() < num_docs * num_antennas) dots.resize(num_docs * num_antennas);
  touched.clear();
}

void CandidateSearch::Accumulate(const InvertedIndex& index, size_t num_docs,
                                 const std::vector<const slam::SparseCounts*>& query,
                                 Accumulator& acc) {
  const size_t na = query.size();
  acc.Prepare(num_docs, na);
  const uint32_t cur = acc.current;
  uint32_t* stamp = acc.stamp.data();
  uint64_t* dots = acc.dots.data();
  size_t visited = 0;
  // Antenna 0 admits documents; every later antenna keeps only those it also reaches, because
  // all three measures are products over antennas and vanish if one factor does.
  for (const slam::TagCount& q : *query[0]) {
    index.ForEachPosting(0, q.tag, [&](uint32_t doc, uint32_t count) {
      ++visited;
      uint64_t* d = dots + static_cast<size_t>(doc) * na;
      if (stamp[doc] != cur) {
        stamp[doc] = cur;
        std::fill(d, d + na, uint64_t{0});
        acc.touched.push_back(doc);
      }
      d[0] += static_cast<uint64_t>(q.count) * count;
    });
  }
  for (size_t a = 1; a < na && !acc.touched.empty(); ++a) {
    for (const slam::TagCount& q : *query[a]) {
      index.ForEachPosting(a, q.tag, [&](uint32_t doc, uint32_t count) {
        ++visited;
        if (stamp[doc] == cur) dots[static_cast<size_t>(doc) * na + a] += uint64_t{q.count} * count;
      });
    }
    std::erase_if(acc.touched, [&](uint32_t doc) {
      if (dots[static_cast<size_t>(doc) * na + a] != 0) return false;
      stamp[doc] = 0;  // Out of this query: later antennas must not count it.
      return true;
    });
  }
  stats_.postings_visited += visited;
}

StatusOr<std::vector<QueryMatch>> CandidateSearch::Query(const FingerprintTables& tables,
                                                         const QueryRequest& request) {
  TAGFLEET_RETURN_IF_ERROR(ValidateQuery(tables, request));
  stats_ = QueryStats{};
  std::vector<QueryMatch> none;
  const size_t na = tables.num_antennas();
  if (request.top_k == 0 || na == 0 || tables.num_combined() == 0) return none;
  const std::vector<uint64_t> bounds = SeqBounds(tables, request);

  std::vector<const slam::SparseCounts*> query(na);
  std::vector<Scored> approx;
  switch (request.measure) {
    case SimilarityMeasure::kSingle: {
      // Eqs. 3-4 from dot products over the raw-inquiry postings; each candidate is the combined
      // fingerprint whose newest inquiry was reached.
      std::vector<double> query_norms(na);
      for (size_t a = 0; a < na; ++a) {
        query[a] = &request.inquiry->antennas[a];
        query_norms[a] = slam::SquaredNorm(request.inquiry->antennas[a]);
      }
      Accumulate(tables.inquiry_index(), tables.num_inquiries(), query, inquiry_acc_);
      for (uint32_t inquiry : inquiry_acc_.touched) {
        const uint32_t doc = tables.inquiry(inquiry).newest_of_combined;
        if (doc == kNoId) continue;
        ++stats_.candidates;
        if (!Admitted(tables, request, bounds, doc)) continue;
        const uint64_t* dots = &inquiry_acc_.dots[static_cast<size_t>(inquiry) * na];
        double product = 1.0;
        for (size_t a = 0; a < na && product != 0.0; ++a) {
          product *= slam::CosineFromParts(static_cast<double>(dots[a]), query_norms[a],
                                           tables.inquiry_squared_norm(inquiry, a));
        }
        approx.push_back({product, doc});
      }
      break;
    }
    case SimilarityMeasure::kSeq: {
      // Eq. 6 from dot products over the combined-sum postings and the stored squared norms.
      for (size_t a = 0; a < na; ++a) query[a] = &request.combined->antennas[a].sums;
      Accumulate(tables.combined_index(), tables.num_combined(), query, combined_acc_);
      for (uint32_t doc : combined_acc_.touched) {
        ++stats_.candidates;
        if (!Admitted(tables, request, bounds, doc)) continue;
        const uint64_t* dots = &combined_acc_.dots[static_cast<size_t>(doc) * na];
        double product = 1.0;
        for (size_t a = 0; a < na && product != 0.0; ++a) {
          product *= slam::CosineFromParts(static_cast<double>(dots[a]),
                                           request.combined->antennas[a].squared_norm,
                                           tables.combined_squared_norm(doc, a));
        }
        approx.push_back({product, doc});
      }
      break;
    }
    case SimilarityMeasure::kTerm: {
      // Eq. 12 needs s̄_t' > 0, i.e. some window inquiry whose score (eq. 10) is positive on every
      // antenna; its tags are in the window's sums, so the combined postings find every such
      // window. Eq. 9 per inquiry is (Σ_k f^(k) d_t^(k)) / Σ_j d_t^(j), from the raw postings.
      const double self = request.combined->term_self_score;
      if (!(self > 0.0)) return none;  // ScoreRatio(0, x) is 0 for every candidate.
      for (size_t a = 0; a < na; ++a) query[a] = &request.combined->antennas[a].sums;
      Accumulate(tables.combined_index(), tables.num_combined(), query, combined_acc_);
      Accumulate(tables.inquiry_index(), tables.num_inquiries(), query, inquiry_acc_);
      for (uint32_t inquiry : inquiry_acc_.touched) {
        uint64_t* dots = &inquiry_acc_.dots[static_cast<size_t>(inquiry) * na];
        double product = 1.0;  // Eq. 10, with TermWeights::MeanScore's operation order.
        for (size_t a = 0; a < na && product > 0.0; ++a) {
          const double total = static_cast<double>(request.combined->antennas[a].total);
          product *= total > 0.0 ? static_cast<double>(dots[a]) / total : 0.0;
        }
        // The dot products are used up: the slot keeps the inquiry's score instead.
        dots[0] = std::bit_cast<uint64_t>(product);
      }
      const uint32_t cur = inquiry_acc_.current;
      for (uint32_t doc : combined_acc_.touched) {
        ++stats_.candidates;
        if (!Admitted(tables, request, bounds, doc)) continue;
        tables.DecodeWindow(doc, window_);
        double sum = 0.0;  // Eq. 11.
        for (uint32_t inquiry : window_) {
          if (inquiry_acc_.stamp[inquiry] == cur) {
            sum += std::bit_cast<double>(inquiry_acc_.dots[static_cast<size_t>(inquiry) * na]);
          }
        }
        const double mean = window_.empty() ? 0.0 : sum / static_cast<double>(window_.size());
        approx.push_back({slam::ScoreRatio(self, mean), doc});
      }
      break;
    }
  }

  // Threshold: the k-th best approximate score, or the caller's minimum if that is higher.
  double threshold = request.min_similarity;
  if (approx.size() > request.top_k) {
    std::vector<double> values(approx.size());
    for (size_t i = 0; i < approx.size(); ++i) values[i] = approx[i].similarity;
    auto kth = values.begin() + static_cast<std::ptrdiff_t>(request.top_k - 1);
    std::nth_element(values.begin(), kth, values.end(), std::greater<double>());
    threshold = std::max(threshold, *kth);
  }
  ExactScorer exact(tables, request);
  std::vector<Scored> rescored;
  for (const Scored& s : approx) {
    if (s.similarity < threshold - kRescoreMargin) continue;
    rescored.push_back({exact.Score(s.doc), s.doc});
  }
  stats_.rescored = rescored.size();
  return ToMatches(tables, rescored, request);
}

size_t CandidateSearch::MemoryBytes() const {
  auto acc = [](const Accumulator& a) {
    return a.stamp.capacity() * sizeof(uint32_t) + a.dots.capacity() * sizeof(uint64_t) +
           a.touched.capacity() * sizeof(uint32_t);
  };
  return acc(combined_acc_) + acc(inquiry_acc_) + window_.capacity() * sizeof(uint32_t);
}

StatusOr<std::vector<QueryMatch>> BruteForceQuery(const FingerprintTables& tables,
                                                  const QueryRequest& request) {
  TAGFLEET_RETURN_IF_ERROR(ValidateQuery(tables, request));
  if (request.top_k == 0) return std::vector<QueryMatch>{};
  const std::vector<uint64_t> bounds = SeqBounds(tables, request);
  ExactScorer exact(tables, request);
  std::vector<Scored> scored;
  for (uint32_t doc = 0; doc < tables.num_combined(); ++doc) {
    if (!Admitted(tables, request, bounds, doc)) continue;
    scored.push_back({exact.Score(doc), doc});
  }
  return ToMatches(tables, scored, request);
}

}  // namespace tagfleet::db
