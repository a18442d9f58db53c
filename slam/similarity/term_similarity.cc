#include "slam/similarity/term_similarity.h"

#include <algorithm>
#include <bit>

namespace tagfleet::slam {
namespace {

constexpr uint64_t kFibonacci = 0x9E3779B97F4A7C15ull;

}  // namespace

void TermWeights::Reset(const CombinedFingerprint& query) {
  self_score_ = query.term_self_score;
  antennas_.resize(query.num_antennas());
  size_t total_slots = 0;
  for (size_t a = 0; a < query.num_antennas(); ++a) {
    // Load factor at most 1/2 keeps probe sequences short, also for tags the query did not see.
    const size_t capacity = std::bit_ceil(std::max<size_t>(2, 2 * query.antennas[a].sums.size()));
    AntennaTable& table = antennas_[a];
    table.offset = total_slots;
    table.mask = capacity - 1;
    table.shift = 64 - std::countr_zero(capacity);
    table.total = static_cast<double>(query.antennas[a].total);
    total_slots += capacity;
  }
  slots_.assign(total_slots, Slot{});
  for (size_t a = 0; a < query.num_antennas(); ++a) {
    const AntennaTable& table = antennas_[a];
    for (const TagCount& c : query.antennas[a].sums) {
      size_t h = (static_cast<uint64_t>(c.tag) * kFibonacci) >> table.shift;
      while (slots_[table.offset + h].used) h = (h + 1) & table.mask;
      slots_[table.offset + h] = Slot{c.tag, true, static_cast<double>(c.count)};
    }
  }
}

double TermWeights::Sum(const AntennaTable& table, TagIndex tag) const {
  size_t h = (static_cast<uint64_t>(tag) * kFibonacci) >> table.shift;
  while (true) {
    const Slot& slot = slots_[table.offset + h];
    if (!slot.used) return 0.0;
    if (slot.tag == tag) return slot.sum;
    h = (h + 1) & table.mask;
  }
}

double TermWeights::Weight(size_t antenna, TagIndex tag) const {
  if (antenna >= antennas_.size()) return 0.0;
  const AntennaTable& table = antennas_[antenna];
  if (table.total <= 0.0) return 0.0;
  return Sum(table, tag) / table.total;
}

double TermWeights::AntennaScore(size_t antenna, const SparseCounts& counts) const {
  if (antenna >= antennas_.size()) return 0.0;
  const AntennaTable& table = antennas_[antenna];
  if (table.total <= 0.0) return 0.0;
  double dot = 0.0;
  for (const TagCount& c : counts) dot += static_cast<double>(c.count) * Sum(table, c.tag);
  return dot / table.total;
}

double TermWeights::MeanScore(std::span<const Fingerprint* const> window) const {
  const size_t num_antennas = antennas_.size();
  if (window.empty() || num_antennas == 0) return 0.0;
  double sum = 0.0;
  for (const Fingerprint* f : window) {
    if (f->num_antennas() != num_antennas) return 0.0;
    double product = 1.0;  // Eq. 10.
    for (size_t a = 0; a < num_antennas && product > 0.0; ++a) {
      product *= AntennaScore(a, f->antennas[a]);
    }
    sum += product;
  }
  // Eq. 11 with i = 0..n-1: n terms divided by n (docs/method.md on the printed upper limit).
  return sum / static_cast<double>(window.size());
}

double ScoreRatio(double score_a, double score_b) {
  const double hi = std::max(score_a, score_b);
  if (!(hi > 0.0)) return 0.0;
  return std::min(score_a, score_b) / hi;
}

double TermSimilarity(const TermWeights& query,
                      std::span<const Fingerprint* const> candidate_window) {
  if (query.num_antennas() == 0) return 0.0;
  return ScoreRatio(query.self_score(), query.MeanScore(candidate_window));
}

double TermSimilarity(const CombinedFingerprint& query,
                      std::span<const Fingerprint* const> candidate_window) {
  return TermSimilarity(TermWeights(query), candidate_window);
}

double TermSimilarityOwnWeights(const CombinedFingerprint& a, const CombinedFingerprint& b) {
  if (a.num_antennas() == 0 || a.num_antennas() != b.num_antennas()) return 0.0;
  return ScoreRatio(a.term_self_score, b.term_self_score);
}

}  // namespace tagfleet::slam
