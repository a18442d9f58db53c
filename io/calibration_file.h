#ifndef TAGFLEET_IO_CALIBRATION_FILE_H_
#define TAGFLEET_IO_CALIBRATION_FILE_H_

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"
#include "slam/loop_closure/motion_model.h"
#include "slam/loop_closure/similarity_calibration.h"
#include "slam/similarity/similarity_measure.h"
#include "slam/tagmap/detection_model.h"

namespace tagfleet::io {

// Format version written by this build; files with a newer one are refused.
// Format 2 added the antenna set, its mirror and the mirrored bins; format 1 files still read.
inline constexpr uint32_t kCalibrationFormatVersion = 2;

// One calibrated loop-closure model: a measure at one window distance theta_D.
struct CalibrationModel {
  slam::SimilarityMeasure measure = slam::SimilarityMeasure::kSeq;
  double theta_d_m = 1.0;
  double bin_width = 0.1;
  int64_t min_pairs_per_bin = 0;
  int64_t num_fingerprints = 0;
  int64_t num_pairs = 0;
  double exclusion_m = 0.0;
  slam::SimilarityCalibration calibration;
  // Opposite-direction pairs (format 2, trained with an antenna mirror); nullopt otherwise.
  std::optional<slam::SimilarityCalibration> mirrored;
};

// How a calibration fitted without ground truth came about (proto SelfCalibration).
struct SelfCalibrationRecord {
  int rounds = 0;
  double last_change = 0.0;
  double tolerance = 0.0;
  bool converged = false;
  bool holdout = true;
};

// Everything `tagfleet calibrate` learns from a training dataset.
struct CalibrationSet {
  std::string training_dataset;
  // The training dataset's antennas, and per antenna the index of its mirror; both empty in
  // format-1 files, mirror_partner empty when trained without a mirror.
  std::vector<std::string> antennas;
  std::vector<uint32_t> mirror_partner;
  double min_inquiries_per_m = 3.0;
  slam::MotionNoiseModel motion_noise;  // `relaxation` is a run-time option, not stored.
  std::vector<CalibrationModel> models;
  // For tag mapping; empty() if the training set had no tags.csv.
  slam::DetectionModel detection_model;
  int64_t detection_model_inquiries = 0;
  // Set when the models were fitted without ground truth; nullopt for a ground-truth calibration
  // (and in every file written before the field existed).
  std::optional<SelfCalibrationRecord> self_calibration;

  // The model for (measure, theta_d_m), or nullptr; theta_D matches to 1 mm.
  const CalibrationModel* Find(slam::SimilarityMeasure measure, double theta_d_m) const;
  // "seq@1, seq@2, term@3"-style list of what the file holds, for error messages.
  std::string Describe() const;
};

[[nodiscard]] Status WriteCalibrationFile(const CalibrationSet& set,
                                          const std::filesystem::path& path);
// Every number is checked against its domain (docs/evaluation.md, "Calibration file"): finite,
// sigmas > 0, rates in [0, 1], bins in order. kInvalidArgument names the file and the field
// ("<file>: field \"detection_model.far_rate\": nan is not a rate in [0, 1]"); kDataLoss if the
// bytes do not parse.
[[nodiscard]] StatusOr<CalibrationSet> ReadCalibrationFile(const std::filesystem::path& path);
// The same from the file's bytes; `where` names it in messages.
[[nodiscard]] StatusOr<CalibrationSet> ParseCalibrationBytes(std::string_view bytes,
                                                             const std::string& where);
// Larger files are refused before they are parsed.
inline constexpr size_t kMaxCalibrationBytes = size_t{256} << 20;

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_CALIBRATION_FILE_H_
