#ifndef TAGFLEET_SLAM_SIMILARITY_SIMILARITY_MEASURE_H_
#define TAGFLEET_SLAM_SIMILARITY_SIMILARITY_MEASURE_H_

#include <optional>
#include <string_view>

namespace tagfleet::slam {

// The three fingerprint similarity measures of Sect. IV-C.
enum class SimilarityMeasure {
  kSingle,  // S_single, eqs. 3-4: the two newest raw inquiries.
  kSeq,     // S_seq, eqs. 5-6: the two combined windows.
  kTerm,    // S_term, eqs. 7-12: term-frequency scores of the two windows.
};

inline constexpr SimilarityMeasure kAllSimilarityMeasures[] = {
    SimilarityMeasure::kSingle, SimilarityMeasure::kSeq, SimilarityMeasure::kTerm};

// "single", "seq", "term".
inline std::string_view SimilarityMeasureName(SimilarityMeasure m) {
  switch (m) {
    case SimilarityMeasure::kSingle:
      return "single";
    case SimilarityMeasure::kSeq:
      return "seq";
    case SimilarityMeasure::kTerm:
      return "term";
  }
  return "?";
}

inline std::optional<SimilarityMeasure> ParseSimilarityMeasure(std::string_view name) {
  for (SimilarityMeasure m : kAllSimilarityMeasures) {
    if (name == SimilarityMeasureName(m)) return m;
  }
  return std::nullopt;
}

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_SIMILARITY_SIMILARITY_MEASURE_H_
