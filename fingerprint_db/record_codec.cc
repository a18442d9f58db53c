#include "fingerprint_db/record_codec.h"

#include <cmath>
#include <string>

#include "slam/similarity/sparse_dot.h"

namespace tagfleet::db {

void CountsToProto(const slam::SparseCounts& counts, AntennaCounts* out) {
  out->mutable_tags()->Reserve(static_cast<int>(counts.size()));
  out->mutable_counts()->Reserve(static_cast<int>(counts.size()));
  for (const slam::TagCount& c : counts) {
    out->add_tags(c.tag);
    out->add_counts(c.count);
  }
}

Status CountsFromProto(const AntennaCounts& in, size_t num_tags, slam::SparseCounts& out) {
  if (in.tags_size() != in.counts_size()) {
    return InvalidArgumentError("antenna counts: " + std::to_string(in.tags_size()) + " tags but " +
                                std::to_string(in.counts_size()) + " counts");
  }
  out.resize(static_cast<size_t>(in.tags_size()));
  for (int i = 0; i < in.tags_size(); ++i) out[i] = {in.tags(i), in.counts(i)};
  return ValidateCounts(out, num_tags);
}

Status ValidateCounts(const slam::SparseCounts& counts, size_t num_tags) {
  for (size_t i = 0; i < counts.size(); ++i) {
    if (counts[i].count == 0)
      return InvalidArgumentError("zero count for tag " + std::to_string(counts[i].tag));
    if (i > 0 && counts[i - 1].tag >= counts[i].tag) {
      return InvalidArgumentError("tags not strictly increasing (not canonical)");
    }
  }
  if (!counts.empty() && counts.back().tag >= num_tags) {
    return InvalidArgumentError("tag index " + std::to_string(counts.back().tag) +
                                " not in the dictionary (" + std::to_string(num_tags) +
                                " tags); intern the EPC first");
  }
  return Status::Ok();
}

Status ValidateFingerprint(const slam::Fingerprint& fp, size_t expected_antennas, size_t num_tags) {
  if (fp.num_antennas() == 0) return InvalidArgumentError("fingerprint without antennas");
  if (fp.num_antennas() > kMaxStoredAntennas) {
    return InvalidArgumentError("fingerprint has " + std::to_string(fp.num_antennas()) +
                                " antennas, at most " + std::to_string(kMaxStoredAntennas) +
                                " are stored");
  }
  if (expected_antennas != 0 && fp.num_antennas() != expected_antennas) {
    return InvalidArgumentError("fingerprint has " + std::to_string(fp.num_antennas()) +
                                " antennas, the store holds " + std::to_string(expected_antennas));
  }
  for (size_t a = 0; a < fp.num_antennas(); ++a) {
    Status s = ValidateCounts(fp.antennas[a], num_tags);
    if (!s.ok()) return s.WithContext("antenna " + std::to_string(a));
  }
  return Status::Ok();
}

Status ValidateCombined(const slam::CombinedFingerprint& c, size_t expected_antennas,
                        size_t num_tags, bool check_scalars) {
  if (c.num_antennas() == 0) return InvalidArgumentError("combined fingerprint without antennas");
  if (c.num_antennas() > kMaxStoredAntennas) {
    return InvalidArgumentError("combined fingerprint has " + std::to_string(c.num_antennas()) +
                                " antennas, at most " + std::to_string(kMaxStoredAntennas) +
                                " are stored");
  }
  if (expected_antennas != 0 && c.num_antennas() != expected_antennas) {
    return InvalidArgumentError("combined fingerprint has " + std::to_string(c.num_antennas()) +
                                " antennas, the store holds " + std::to_string(expected_antennas));
  }
  if (c.n == 0) return InvalidArgumentError("combined fingerprint with an empty window (n = 0)");
  if (c.oldest_seq > c.newest_seq) {
    return InvalidArgumentError("combined fingerprint with oldest_seq > newest_seq");
  }
  if (!std::isfinite(c.path_length_m) || c.path_length_m < 0.0 ||
      !std::isfinite(c.term_self_score) || c.term_self_score < 0.0) {
    return InvalidArgumentError("combined fingerprint with a negative or non-finite scalar");
  }
  for (size_t a = 0; a < c.num_antennas(); ++a) {
    const slam::CombinedAntenna& antenna = c.antennas[a];
    Status s = ValidateCounts(antenna.sums, num_tags);
    if (!s.ok()) return s.WithContext("combined antenna " + std::to_string(a));
    // The same two functions as slam::UpdateSumScalars, without copying the sums.
    if (check_scalars && (slam::Total(antenna.sums) != antenna.total ||
                          slam::SquaredNorm(antenna.sums) != antenna.squared_norm)) {
      return InvalidArgumentError("combined antenna " + std::to_string(a) +
                                  ": total or squared norm disagrees with the sums");
    }
  }
  return Status::Ok();
}

void WindowSeqsToDeltas(uint64_t oldest_seq, std::span<const uint64_t> seqs,
                        google::protobuf::RepeatedField<uint64_t>* out) {
  out->Reserve(static_cast<int>(seqs.size()));
  uint64_t prev = oldest_seq;
  for (uint64_t s : seqs) {
    out->Add(s - prev);
    prev = s;
  }
}

void DeltasToWindowSeqs(uint64_t oldest_seq, std::span<const uint64_t> deltas,
                        std::vector<uint64_t>& out) {
  out.resize(deltas.size());
  uint64_t seq = oldest_seq;
  for (size_t i = 0; i < deltas.size(); ++i) {
    seq += deltas[i];
    out[i] = seq;
  }
}

}  // namespace tagfleet::db
