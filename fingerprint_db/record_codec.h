#ifndef TAGFLEET_FINGERPRINT_DB_RECORD_CODEC_H_
#define TAGFLEET_FINGERPRINT_DB_RECORD_CODEC_H_

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "common/status.h"
#include "proto/fingerprint_db.pb.h"
#include "slam/core/fingerprint.h"
#include "slam/similarity/combined_fingerprint.h"

// Conversions between slam types and tagfleet.db records, and the checks that every stored value
// passes. The checks return InvalidArgument; recovery turns them into DataLoss with file context.
namespace tagfleet::db {

// Antennas per stored fingerprint. Readers carry two or four; the wire allows 16. Bounding it here
// bounds what a record's antenna count can make a reader allocate.
inline constexpr size_t kMaxStoredAntennas = 64;

void CountsToProto(const slam::SparseCounts& counts, AntennaCounts* out);
// Requires equal lengths, strictly increasing tags < num_tags and counts > 0.
[[nodiscard]] Status CountsFromProto(const AntennaCounts& in, size_t num_tags,
                                     slam::SparseCounts& out);

// Canonical (slam::IsCanonical) with every tag < num_tags.
[[nodiscard]] Status ValidateCounts(const slam::SparseCounts& counts, size_t num_tags);

// At least one antenna and at most kMaxStoredAntennas, `expected_antennas` of them unless that is
// 0, each valid.
[[nodiscard]] Status ValidateFingerprint(const slam::Fingerprint& fp, size_t expected_antennas,
                                         size_t num_tags);

// The parts of a combined fingerprint that do not need the stored inquiries: antenna count, valid
// sums whose total and squared norm equal slam::UpdateSumScalars' (the index scores with them),
// n >= 1, oldest_seq <= newest_seq, finite nonnegative path length and self score.
[[nodiscard]] Status ValidateCombined(const slam::CombinedFingerprint& c, size_t expected_antennas,
                                      size_t num_tags, bool check_scalars = true);

// Window seqs <-> the gap encoding of CombinedRecord.window_seq_deltas.
void WindowSeqsToDeltas(uint64_t oldest_seq, std::span<const uint64_t> seqs,
                        google::protobuf::RepeatedField<uint64_t>* out);
void DeltasToWindowSeqs(uint64_t oldest_seq, std::span<const uint64_t> deltas,
                        std::vector<uint64_t>& out);

}  // namespace tagfleet::db

#endif  // TAGFLEET_FINGERPRINT_DB_RECORD_CODEC_H_
