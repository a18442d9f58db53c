#include "fingerprint_db/candidate_search.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <queue>

#include "fingerprint_db/record_codec.h"
#include "slam/similarity/seq_similarity.h"
#include "slam/similarity/single_similarity.h"
#include "slam/similarity/sparse_dot.h"
#include "slam/similarity/term_similarity.h"

namespace tagfleet::db {
namespace {

using slam::SimilarityMeasure;

// Candidates' similarities are computed from integer dot products with the same formulas, in
// the same order, as slam/ (sums of integer products are exact in double below 2^53), so they
// equal slam/'s. This margin only has to exceed any rounding difference: every candidate within
// it of the k-th best is rescored with the slam/ function itself, and those values are returned.
constexpr double kRescoreMargin = 1e-9;
// Pruning tests compare bounds with θ·(1 − kPruneSlack), so that rounding in a bound can never
// drop a document whose similarity is θ or more.
constexpr double kPruneSlack = 1e-9;
// The pruned search keeps small per-candidate arrays on the stack; more antennas than this run
// the unpruned search (readers have two antenna pairs, four at most).
constexpr size_t kMaxAntennas = 16;
// Thresholds tried for a top-k query before the unpruned search, highest first: the higher θ,
// the fewer postings a search reads, and a well revisited place has k matches above the first.
// Single inquiries are noisier than windows, so their cosines run lower (as in the paper, where
// S_seq beats S_single), and their schedule starts lower. Only speed depends on these values.
constexpr double kWindowThresholds[] = {0.8, 0.5, 0.3};
constexpr double kSingleThresholds[] = {0.5, 0.35, 0.25};

// Similarity descending, then robot id and seq ascending: a total order, so results are unique.
struct Ranked {
  double similarity;
  uint32_t doc;
};

bool Better(const FingerprintTables& tables, const Ranked& a, const Ranked& b) {
  if (a.similarity != b.similarity) return a.similarity > b.similarity;
  const CombinedEntry& x = tables.combined(a.doc);
  const CombinedEntry& y = tables.combined(b.doc);
  if (x.robot != y.robot) return tables.robot_rank(x.robot) < tables.robot_rank(y.robot);
  return x.newest_seq < y.newest_seq;
}

// Per robot index: the highest newest_seq a result may have.
void SeqBounds(const FingerprintTables& tables, const QueryRequest& request,
               std::vector<uint64_t>& bound) {
  bound.assign(tables.num_robots(), std::numeric_limits<uint64_t>::max());
  for (const RecentExclusion& e : request.exclude_recent) {
    if (std::optional<uint32_t> r = tables.FindRobot(e.robot)) {
      bound[*r] = std::min(bound[*r], e.after_seq);
    }
  }
}

bool AdmittedBy(const FingerprintTables& tables, const QueryRequest& request,
                const std::vector<uint64_t>& bounds, uint32_t doc) {
  const CombinedEntry& e = tables.combined(doc);
  if (e.newest_seq > bounds[e.robot]) return false;
  return !request.accept || request.accept(tables.robot_id(e.robot), e.newest_seq);
}

std::vector<QueryMatch> ToMatches(const FingerprintTables& tables, std::vector<Ranked>& scored,
                                  const QueryRequest& request) {
  std::erase_if(scored, [&](const Ranked& s) { return !(s.similarity > request.min_similarity); });
  const size_t k = std::min(request.top_k, scored.size());
  std::partial_sort(scored.begin(), scored.begin() + static_cast<std::ptrdiff_t>(k), scored.end(),
                    [&](const Ranked& a, const Ranked& b) { return Better(tables, a, b); });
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

// The query's counts per antenna: the newest inquiry for S_single, the window sums otherwise.
const slam::SparseCounts& QueryCounts(const QueryRequest& request, size_t antenna) {
  return request.measure == SimilarityMeasure::kSingle ? request.inquiry->antennas[antenna]
                                                       : request.combined->antennas[antenna].sums;
}

// Squared norm of the query on `antenna` as slam/ uses it in eq. 3.
double QuerySquaredNorm(const QueryRequest& request, size_t antenna) {
  return request.measure == SimilarityMeasure::kSingle
             ? slam::SquaredNorm(request.inquiry->antennas[antenna])
             : request.combined->antennas[antenna].squared_norm;
}

// Eq. 10 for one inquiry from its per-antenna dot products with the query sums, in the operation
// order of slam::TermWeights::MeanScore.
template <typename DotOf>
double TermProduct(const slam::CombinedFingerprint& query, size_t na, DotOf dot_of) {
  double product = 1.0;
  for (size_t a = 0; a < na && product > 0.0; ++a) {
    const double total = static_cast<double>(query.antennas[a].total);
    product *= total > 0.0 ? static_cast<double>(dot_of(a)) / total : 0.0;
  }
  return product;
}

// The query's entries of one antenna, heaviest first (ties by tag, for determinism).
std::vector<slam::TagCount> HeaviestFirst(const slam::SparseCounts& counts) {
  std::vector<slam::TagCount> sorted(counts.begin(), counts.end());
  std::sort(sorted.begin(), sorted.end(), [](const slam::TagCount& a, const slam::TagCount& b) {
    return a.count != b.count ? a.count > b.count : a.tag < b.tag;
  });
  return sorted;
}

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
  // The pruning bounds are derived from the sums; the scores use total and squared norm.
  for (const slam::CombinedAntenna& a : c.antennas) {
    TAGFLEET_RETURN_IF_ERROR(ValidateCounts(a.sums, any_tag));
    if (slam::Total(a.sums) != a.total || slam::SquaredNorm(a.sums) != a.squared_norm) {
      return InvalidArgumentError("query total or squared norm disagrees with its sums");
    }
  }
  if (!std::isfinite(c.term_self_score) || c.term_self_score < 0.0) {
    return InvalidArgumentError("query with a negative or non-finite S_term self score");
  }
  return Status::Ok();
}

void CandidateSearch::Accumulator::Prepare(size_t num_docs, size_t slots_per_doc) {
  if (++current == 0) {  // Wrapped: stale stamps could collide, so clear them once.
    std::fill(stamp.begin(), stamp.end(), 0u);
    current = 1;
  }
  if (stamp.size() < num_docs) stamp.resize(num_docs, 0u);
  if (dots.size() < num_docs * slots_per_doc) dots.resize(num_docs * slots_per_doc);
  stride = slots_per_doc;
  touched.clear();
}

void CandidateSearch::Accumulate(const InvertedIndex& index, size_t num_docs,
                                 const std::vector<const slam::SparseCounts*>& query,
                                 Accumulator& acc, bool squares) {
  const size_t na = query.size();
  const size_t stride = squares ? 2 * na : na;
  acc.Prepare(num_docs, stride);
  const uint32_t cur = acc.current;
  uint32_t* stamp = acc.stamp.data();
  uint64_t* dots = acc.dots.data();
  size_t visited = 0;
  // Antenna 0 admits documents; every later antenna keeps only those it also reaches, because
  // all three measures are products over antennas and vanish if one factor does.
  for (const slam::TagCount& q : *query[0]) {
    index.ForEachPosting(0, q.tag, [&](uint32_t doc, uint32_t count) {
      ++visited;
      uint64_t* d = dots + static_cast<size_t>(doc) * stride;
      if (stamp[doc] != cur) {
        stamp[doc] = cur;
        std::fill(d, d + stride, uint64_t{0});
        acc.touched.push_back(doc);
      }
      d[0] += static_cast<uint64_t>(q.count) * count;
      if (squares) d[na] += static_cast<uint64_t>(count) * count;
    });
  }
  for (size_t a = 1; a < na && !acc.touched.empty(); ++a) {
    for (const slam::TagCount& q : *query[a]) {
      index.ForEachPosting(a, q.tag, [&](uint32_t doc, uint32_t count) {
        ++visited;
        if (stamp[doc] != cur) return;
        uint64_t* d = dots + static_cast<size_t>(doc) * stride;
        d[a] += uint64_t{q.count} * count;
        if (squares) d[na + a] += static_cast<uint64_t>(count) * count;
      });
    }
    std::erase_if(acc.touched, [&](uint32_t doc) {
      if (dots[static_cast<size_t>(doc) * stride + a] != 0) return false;
      stamp[doc] = 0;  // Out of this query: later antennas must not count it.
      return true;
    });
  }
  stats_.postings_visited += visited;
}

bool CandidateSearch::Admitted(const FingerprintTables& tables, const QueryRequest& request,
                               uint32_t doc) const {
  return AdmittedBy(tables, request, bounds_, doc);
}

double CandidateSearch::TermInquiryScore(const FingerprintTables& tables,
                                         const slam::CombinedFingerprint& query, uint32_t inquiry) {
  if (memo_.stamp[inquiry] == memo_.current) return std::bit_cast<double>(memo_.dots[inquiry]);
  uint64_t dots[kMaxAntennas];
  tables.InquiryDots(inquiry, dense_, dots);
  const double score = TermProduct(query, tables.num_antennas(), [&](size_t a) { return dots[a]; });
  memo_.stamp[inquiry] = memo_.current;
  memo_.dots[inquiry] = std::bit_cast<uint64_t>(score);
  return score;
}

void CandidateSearch::SearchAll(const FingerprintTables& tables, const QueryRequest& request,
                                std::vector<Candidate>& out) {
  stats_.exhaustive = true;
  const size_t na = tables.num_antennas();
  std::vector<const slam::SparseCounts*> query(na);
  for (size_t a = 0; a < na; ++a) query[a] = &QueryCounts(request, a);
  switch (request.measure) {
    case SimilarityMeasure::kSingle: {
      // Eqs. 3-4 from dot products over the raw-inquiry postings; each candidate is the combined
      // fingerprint whose newest inquiry was reached.
      std::vector<double> query_norms(na);
      for (size_t a = 0; a < na; ++a) query_norms[a] = QuerySquaredNorm(request, a);
      Accumulate(tables.inquiry_index(), tables.num_inquiries(), query, inquiry_acc_);
      for (uint32_t inquiry : inquiry_acc_.touched) {
        const uint32_t doc = tables.inquiry(inquiry).newest_of_combined;
        if (doc == kNoId) continue;
        ++stats_.candidates;
        if (!Admitted(tables, request, doc)) continue;
        ++stats_.scored;
        const uint64_t* dots = &inquiry_acc_.dots[static_cast<size_t>(inquiry) * na];
        double product = 1.0;
        for (size_t a = 0; a < na && product != 0.0; ++a) {
          product *= slam::CosineFromParts(static_cast<double>(dots[a]), query_norms[a],
                                           tables.inquiry_squared_norm(inquiry, a));
        }
        out.push_back({product, doc});
      }
      return;
    }
    case SimilarityMeasure::kSeq: {
      // Eq. 6 from dot products over the combined-sum postings and the stored squared norms.
      Accumulate(tables.combined_index(), tables.num_combined(), query, combined_acc_);
      for (uint32_t doc : combined_acc_.touched) {
        ++stats_.candidates;
        if (!Admitted(tables, request, doc)) continue;
        ++stats_.scored;
        const uint64_t* dots = &combined_acc_.dots[static_cast<size_t>(doc) * na];
        double product = 1.0;
        for (size_t a = 0; a < na && product != 0.0; ++a) {
          product *=
              slam::CosineFromParts(static_cast<double>(dots[a]), QuerySquaredNorm(request, a),
                                    tables.combined_squared_norm(doc, a));
        }
        out.push_back({product, doc});
      }
      return;
    }
    case SimilarityMeasure::kTerm: {
      // Eq. 12 needs s̄_t' > 0, i.e. some window inquiry whose score (eq. 10) is positive on every
      // antenna; its tags are in the window's sums, so the combined postings find every such
      // window. Eq. 9 per inquiry is (Σ_k f^(k) d_t^(k)) / Σ_j d_t^(j), from the raw postings.
      const slam::CombinedFingerprint& q = *request.combined;
      const double self = q.term_self_score;
      Accumulate(tables.combined_index(), tables.num_combined(), query, combined_acc_);
      Accumulate(tables.inquiry_index(), tables.num_inquiries(), query, inquiry_acc_);
      for (uint32_t inquiry : inquiry_acc_.touched) {
        uint64_t* dots = &inquiry_acc_.dots[static_cast<size_t>(inquiry) * na];
        const double product = TermProduct(q, na, [&](size_t a) { return dots[a]; });
        // The dot products are used up: the slot keeps the inquiry's score instead.
        dots[0] = std::bit_cast<uint64_t>(product);
      }
      const uint32_t cur = inquiry_acc_.current;
      for (uint32_t doc : combined_acc_.touched) {
        ++stats_.candidates;
        if (!Admitted(tables, request, doc)) continue;
        ++stats_.scored;
        tables.DecodeWindow(doc, window_);
        double sum = 0.0;  // Eq. 11.
        for (uint32_t inquiry : window_) {
          if (inquiry_acc_.stamp[inquiry] == cur) {
            sum += std::bit_cast<double>(inquiry_acc_.dots[static_cast<size_t>(inquiry) * na]);
          }
        }
        const double mean = window_.empty() ? 0.0 : sum / static_cast<double>(window_.size());
        out.push_back({slam::ScoreRatio(self, mean), doc});
      }
      return;
    }
  }
}

void CandidateSearch::SearchAbove(const FingerprintTables& tables, const QueryRequest& request,
                                  double theta, std::vector<Candidate>& out) {
  ++stats_.threshold_rounds;
  const size_t na = tables.num_antennas();
  const double floor = theta * (1.0 - kPruneSlack);
  prefix_.assign(na, {});
  std::vector<const slam::SparseCounts*> prefix(na);
  for (size_t a = 0; a < na; ++a) prefix[a] = &prefix_[a];
  const bool term = request.measure == SimilarityMeasure::kTerm;
  const bool single = request.measure == SimilarityMeasure::kSingle;

  // Per antenna: the query's norm, the leftover outside the prefix, and for S_term the bounds.
  std::vector<double> norm(na), rest_ratio(na), query_norms(na);
  std::vector<double> big_d(na), s_max(na), d_rest(na), d_rest_norm(na);
  double target = floor;  // What a document's bound must reach: θ, or θ·s̄_t for S_term.
  if (!term) {
    // Cosine measures. A document that shares no tag of the prefix P_a on antenna a has
    // cos_a <= ‖q_rest‖/‖q‖ (Cauchy-Schwarz) < θ, so the product is below θ: only the postings
    // of P_a, the heaviest tags, need reading. For a reached document,
    // cos_a <= dot_P/(‖q‖‖c‖) + ‖q_rest‖/‖q‖ bounds each factor.
    for (size_t a = 0; a < na; ++a) {
      const slam::SparseCounts& q = QueryCounts(request, a);
      const double total_sq = slam::SquaredNorm(q);
      if (!(total_sq > 0.0)) return;  // cos_a = 0 for every document.
      double rest_sq = total_sq;
      for (const slam::TagCount& t : HeaviestFirst(q)) {
        if (rest_sq < floor * floor * total_sq) break;
        prefix_[a].push_back(t);
        rest_sq -= static_cast<double>(t.count) * static_cast<double>(t.count);
      }
      norm[a] = std::sqrt(total_sq);
      rest_ratio[a] = std::sqrt(std::max(0.0, rest_sq)) / norm[a];
      query_norms[a] = QuerySquaredNorm(request, a);
    }
  } else {
    // S_term. With query sums d and D_a = Σ_k d_a^(k), an inquiry's eq. 9 score is
    // s_a = Σ_k f^(k) d^(k) / D_a <= min(d_max · T, ‖d‖ · ‖f‖) / D_a, with T and ‖f‖ at most the
    // largest count total and norm of any stored inquiry: s_max,a. A window none of whose
    // inquiries saw a tag of the prefix P_a has, on antenna a, every
    // s_a <= min(d_rest · T_max, ‖d_rest‖ · ‖f‖_max) / D_a (d_rest: sums outside P_a), so its mean
    // of eq. 11 is below that times Π_{b≠a} s_max,b. P_a is the shortest prefix that makes this
    // fall below θ·s̄_t.
    const slam::CombinedFingerprint& q = *request.combined;
    const double self = q.term_self_score;
    if (!(self > 0.0)) return;  // ScoreRatio(0, x) is 0 for every candidate.
    target = floor * self;
    for (size_t a = 0; a < na; ++a) {
      big_d[a] = static_cast<double>(q.antennas[a].total);
      if (!(big_d[a] > 0.0)) return;
      uint32_t d_max = 0;
      for (const slam::TagCount& t : q.antennas[a].sums) d_max = std::max(d_max, t.count);
      s_max[a] =
          std::min(static_cast<double>(d_max) * static_cast<double>(tables.max_inquiry_total(a)),
                   std::sqrt(q.antennas[a].squared_norm) *
                       std::sqrt(tables.max_inquiry_squared_norm(a))) /
          big_d[a];
    }
    for (size_t a = 0; a < na; ++a) {
      double others = 1.0;
      for (size_t b = 0; b < na; ++b) {
        if (b != a) others *= s_max[b];
      }
      const std::vector<slam::TagCount> sorted = HeaviestFirst(q.antennas[a].sums);
      std::vector<double> tail_sq(sorted.size() + 1, 0.0);  // Σ d² from index m on.
      for (size_t m = sorted.size(); m-- > 0;) {
        const double d = static_cast<double>(sorted[m].count);
        tail_sq[m] = tail_sq[m + 1] + d * d;
      }
      const double t_max = static_cast<double>(tables.max_inquiry_total(a));
      const double f_max = std::sqrt(tables.max_inquiry_squared_norm(a));
      size_t m = 0;
      while (m < sorted.size() &&
             std::min(static_cast<double>(sorted[m].count) * t_max, std::sqrt(tail_sq[m]) * f_max) /
                     big_d[a] * others >=
                 target) {
        ++m;
      }
      prefix_[a].assign(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(m));
      d_rest[a] = m < sorted.size() ? static_cast<double>(sorted[m].count) : 0.0;
      d_rest_norm[a] = std::sqrt(tail_sq[m]);
      if (prefix_[a].empty()) return;  // Even the heaviest tag cannot lift a window to θ.
    }
  }
  for (size_t a = 0; a < na; ++a) {
    std::sort(prefix_[a].begin(), prefix_[a].end(),
              [](const slam::TagCount& x, const slam::TagCount& y) { return x.tag < y.tag; });
  }
  Accumulator& acc = single ? inquiry_acc_ : combined_acc_;
  Accumulate(single ? tables.inquiry_index() : tables.combined_index(),
             single ? tables.num_inquiries() : tables.num_combined(), prefix, acc,
             /*squares=*/true);

  // Bound every reached candidate, then score them best bound first; once a bound falls below
  // the k-th best score so far (and θ), no later candidate can enter the top k.
  bounded_.clear();
  for (uint32_t id : acc.touched) {
    const uint32_t doc = single ? tables.inquiry(id).newest_of_combined : id;
    if (doc == kNoId) continue;
    ++stats_.candidates;
    const uint64_t* dots = &acc.dots[static_cast<size_t>(id) * acc.stride];
    const uint64_t* prefix_sq = dots + na;  // Σ c² over the prefix tags.
    double bound = 1.0;
    if (!term) {
      // Over the tags outside P: Σ q·c <= ‖q_rest‖·‖c_rest‖, ‖c_rest‖² = ‖c‖² − Σ_P c².
      for (size_t a = 0; a < na; ++a) {
        const double c_sq =
            single ? tables.inquiry_squared_norm(id, a) : tables.combined_squared_norm(doc, a);
        const double c_rest = std::sqrt(std::max(0.0, c_sq - static_cast<double>(prefix_sq[a])));
        bound *= std::min(1.0, (static_cast<double>(dots[a]) + rest_ratio[a] * norm[a] * c_rest) /
                                   (norm[a] * std::sqrt(c_sq)));
      }
    } else {
      // For a reached window of n inquiries with sums W: Σ_i s_{i,a} = Σ_k W^(k) d^(k) / D_a
      // <= (dot_P + min(d_rest · ΣW, ‖d_rest‖ · ‖W_rest‖)) / D_a, and the mean of eq. 11 is at most
      // that / n times Π_{b≠a} s_max,b.
      const auto n = static_cast<double>(tables.combined(doc).n);
      bound = std::numeric_limits<double>::infinity();
      for (size_t a = 0; a < na; ++a) {
        const uint64_t w = tables.combined_total(doc, a);
        // A sum clamped at 2^32 - 1 understates its inquiries' counts: no bound then.
        if (w >= std::numeric_limits<uint32_t>::max()) {
          bound = std::numeric_limits<double>::infinity();
          break;
        }
        const double w_rest = std::sqrt(std::max(
            0.0, tables.combined_squared_norm(doc, a) - static_cast<double>(prefix_sq[a])));
        const double rest = std::min(d_rest[a] * static_cast<double>(w), d_rest_norm[a] * w_rest);
        double b = (static_cast<double>(dots[a]) + rest) / big_d[a] / n;
        for (size_t o = 0; o < na; ++o) {
          if (o != a) b *= s_max[o];
        }
        bound = std::min(bound, b);
      }
    }
    // Admission after the bound: it reads the document's entry, a cache miss per candidate at
    // a million documents, and most candidates fail the bound.
    if (bound < target || !Admitted(tables, request, doc)) continue;
    bounded_.push_back({bound, id, doc});
  }
  std::sort(bounded_.begin(), bounded_.end(),
            [](const Bounded& x, const Bounded& y) { return x.bound > y.bound; });
  // S_term bounds are on the mean score; a score ratio of at least the k-th best needs a mean of
  // at least that ratio times s̄_t.
  const double scale = term ? request.combined->term_self_score : 1.0;
  std::priority_queue<double, std::vector<double>, std::greater<double>> best;
  for (const Bounded& c : bounded_) {
    double cut = target;
    if (best.size() == request.top_k) cut = std::max(cut, (best.top() - kRescoreMargin) * scale);
    if (c.bound < cut) break;
    ++stats_.scored;
    double similarity = 0.0;
    uint64_t dots[kMaxAntennas];
    if (!term) {
      // The exact dot products, from the document's own counts against the dense query.
      if (single) {
        tables.InquiryDots(c.id, dense_, dots);
      } else {
        tables.CombinedDots(c.doc, dense_, dots);
      }
      double product = 1.0;
      for (size_t a = 0; a < na && product != 0.0; ++a) {
        const double c_sq =
            single ? tables.inquiry_squared_norm(c.id, a) : tables.combined_squared_norm(c.doc, a);
        product *= slam::CosineFromParts(static_cast<double>(dots[a]), query_norms[a], c_sq);
      }
      similarity = product;
    } else {
      const slam::CombinedFingerprint& q = *request.combined;
      tables.DecodeWindow(c.doc, window_);
      double sum = 0.0;  // Eq. 11, in window order as slam::TermWeights::MeanScore adds.
      for (uint32_t inquiry : window_) sum += TermInquiryScore(tables, q, inquiry);
      const double mean = window_.empty() ? 0.0 : sum / static_cast<double>(window_.size());
      similarity = slam::ScoreRatio(q.term_self_score, mean);
    }
    out.push_back({similarity, c.doc});
    best.push(similarity);
    if (best.size() > request.top_k) best.pop();
  }
}

StatusOr<std::vector<QueryMatch>> CandidateSearch::Query(const FingerprintTables& tables,
                                                         const QueryRequest& request) {
  TAGFLEET_RETURN_IF_ERROR(ValidateQuery(tables, request));
  stats_ = QueryStats{};
  std::vector<QueryMatch> none;
  const size_t na = tables.num_antennas();
  if (request.top_k == 0 || na == 0 || tables.num_combined() == 0) return none;
  SeqBounds(tables, request, bounds_);

  // The query's counts as dense arrays, for exact dot products against stored entries; tags
  // beyond the dictionary occur in no stored entry and are left out. Cleared again at the end.
  dense_.resize(na);
  for (size_t a = 0; a < na; ++a) {
    if (dense_[a].size() < tables.tags().size()) dense_[a].resize(tables.tags().size(), 0u);
    for (const slam::TagCount& t : QueryCounts(request, a)) {
      if (t.tag < dense_[a].size()) dense_[a][t.tag] = t.count;
    }
  }
  if (request.measure == SimilarityMeasure::kTerm) memo_.Prepare(tables.num_inquiries(), 1);

  std::vector<Candidate> candidates;
  bool complete = false;
  const double* thresholds =
      request.measure == SimilarityMeasure::kSingle ? kSingleThresholds : kWindowThresholds;
  for (int round = 0; round < 3; ++round) {
    const double guess = thresholds[round];
    if (na > kMaxAntennas) break;
    const double theta = std::max(guess, request.min_similarity);
    candidates.clear();
    SearchAbove(tables, request, theta, candidates);
    const auto above = static_cast<size_t>(
        std::count_if(candidates.begin(), candidates.end(),
                      [&](const Candidate& c) { return c.similarity >= theta; }));
    // Complete if the k best are all found (every skipped document is below θ), or if θ is the
    // caller's own minimum (every document that may be returned was found).
    if (above >= request.top_k || theta <= request.min_similarity) {
      complete = true;
      break;
    }
  }
  if (!complete && na <= kMaxAntennas && request.min_similarity > 0.0 &&
      request.min_similarity < thresholds[2]) {
    candidates.clear();
    SearchAbove(tables, request, request.min_similarity, candidates);
    complete = true;
  }
  if (!complete) {
    candidates.clear();
    SearchAll(tables, request, candidates);
  }
  for (size_t a = 0; a < na; ++a) {
    for (const slam::TagCount& t : QueryCounts(request, a)) {
      if (t.tag < dense_[a].size()) dense_[a][t.tag] = 0;
    }
  }

  // The k-th best computed similarity (or the caller's minimum if higher) is the cut; everything
  // within the margin of it is rescored by slam/.
  double cut = request.min_similarity;
  if (candidates.size() > request.top_k) {
    std::vector<double> values(candidates.size());
    for (size_t i = 0; i < candidates.size(); ++i) values[i] = candidates[i].similarity;
    auto kth = values.begin() + static_cast<std::ptrdiff_t>(request.top_k - 1);
    std::nth_element(values.begin(), kth, values.end(), std::greater<double>());
    cut = std::max(cut, *kth);
  }
  ExactScorer exact(tables, request);
  std::vector<Ranked> rescored;
  for (const Candidate& c : candidates) {
    if (c.similarity < cut - kRescoreMargin) continue;
    rescored.push_back({exact.Score(c.doc), c.doc});
  }
  stats_.rescored = rescored.size();
  return ToMatches(tables, rescored, request);
}

size_t CandidateSearch::MemoryBytes() const {
  auto acc = [](const Accumulator& a) {
    return a.stamp.capacity() * sizeof(uint32_t) + a.dots.capacity() * sizeof(uint64_t) +
           a.touched.capacity() * sizeof(uint32_t);
  };
  size_t dense = 0;
  for (const auto& d : dense_) dense += d.capacity() * sizeof(uint32_t);
  return acc(combined_acc_) + acc(inquiry_acc_) + acc(memo_) + dense +
         window_.capacity() * sizeof(uint32_t);
}

StatusOr<std::vector<QueryMatch>> BruteForceQuery(const FingerprintTables& tables,
                                                  const QueryRequest& request) {
  TAGFLEET_RETURN_IF_ERROR(ValidateQuery(tables, request));
  if (request.top_k == 0) return std::vector<QueryMatch>{};
  std::vector<uint64_t> bounds;
  SeqBounds(tables, request, bounds);
  ExactScorer exact(tables, request);
  std::vector<Ranked> scored;
  for (uint32_t doc = 0; doc < tables.num_combined(); ++doc) {
    if (!AdmittedBy(tables, request, bounds, doc)) continue;
    scored.push_back({exact.Score(doc), doc});
  }
  return ToMatches(tables, scored, request);
}

}  // namespace tagfleet::db
