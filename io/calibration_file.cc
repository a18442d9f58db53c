#include "io/calibration_file.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "io/number_format.h"
#include "io/text_file.h"
#include "io/value_ranges.h"
#include "proto/calibration.pb.h"
#include "slam/similarity/antenna_mirror.h"
#include "slam/tagmap/covariance_scale.h"

namespace tagfleet::io {
namespace {

// The file starts with these 8 bytes, then the serialized CalibrationFile message, so that a
// stray file is told apart from a calibration before protobuf parses it.
constexpr char kMagic[8] = {'T', 'F', 'C', 'A', 'L', 'I', 'B', '\n'};

calib::Measure ToProto(slam::SimilarityMeasure m) {
  switch (m) {
    case slam::SimilarityMeasure::kSingle:
      return calib::MEASURE_SINGLE;
    case slam::SimilarityMeasure::kSeq:
      return calib::MEASURE_SEQ;
    case slam::SimilarityMeasure::kTerm:
      return calib::MEASURE_TERM;
  }
  return calib::MEASURE_UNSPECIFIED;
}

void ToProto(const Eigen::Matrix3d& m, calib::Matrix3* out) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out->add_values(m(r, c));
}

bool AllFinite(const google::protobuf::RepeatedField<double>& v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

// Bounds of the file's numbers beyond the value ranges every format shares (value_ranges.h).
constexpr double kMaxVariance = 1e6;        // Motion noise, m^2 or rad^2 per m or rad.
constexpr double kMaxSigma = 1e6;           // Sigma floors, m or rad.
constexpr double kMaxCountOrLength = 1e12;  // Rates per m, concentrations.
constexpr double kMinBinWidth = 1e-3;       // At most 1000 similarity bins.
constexpr int kMaxDetectionCellsPerSide = 4096;
constexpr int kMaxDetectionCount = 1000;   // Detections per inquiry (the wire's bound).
constexpr int kMaxDetectionAntennas = 16;  // The wire's MAX_ANTENNAS.
// A trained model holds about 3e5 (2 antennas, 64 x 64 cells, max_count 8, 3 gain classes).
constexpr double kMaxDetectionTableEntries = double{1 << 24};  // 64 MiB of floats.

// Range checks of named fields; messages read "<file>: field \"<name>\": <value> is not ...".
struct FieldCheck {
  const std::string& where;

  Status Error(const std::string& field, const std::string& message) const {
    return InvalidArgumentError(where + ": field \"" + field + "\": " + message);
  }
  // Finite, > 0 and <= max.
  Status Positive(const std::string& field, double v, double max) const {
    if (v > 0.0 && v <= max) return Status::Ok();
    return Error(field, FormatDouble(v) + " is not in (0, " + FormatDouble(max) + "]");
  }
  // Finite, >= 0 and <= max.
  Status NonNegative(const std::string& field, double v, double max) const {
    if (v >= 0.0 && v <= max) return Status::Ok();
    return Error(field, FormatDouble(v) + " is not in [0, " + FormatDouble(max) + "]");
  }
  // A standard deviation floor: sigma > 0, so that every covariance stays positive definite.
  Status Sigma(const std::string& field, double v) const {
    if (v > 0.0 && v <= kMaxSigma) return Status::Ok();
    return Error(field, FormatDouble(v) + " is not a standard deviation in (0, " +
                            FormatDouble(kMaxSigma) + "]");
  }
  Status Count(const std::string& field, int64_t v) const {
    if (v >= 0) return Status::Ok();
    return Error(field, std::to_string(v) + " is negative");
  }
};

// E[delta delta^T]: symmetric, positive semi-definite and bounded.
bool IsSecondMoment(const Eigen::Matrix3d& m) {
  if (!(m.cwiseAbs().maxCoeff() <= kMaxAbsInformation)) return false;
  if (!m.isApprox(m.transpose(), 1e-9) && (m - m.transpose()).cwiseAbs().maxCoeff() > 1e-12)
    return false;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(m);
  if (eigen.info() != Eigen::Success) return false;
  return eigen.eigenvalues().minCoeff() >= -1e-9 * std::max(1.0, m.cwiseAbs().maxCoeff());
}

void WriteBins(const slam::SimilarityCalibration& calibration,
               google::protobuf::RepeatedPtrField<calib::Bin>* out) {
  for (const auto& b : calibration.bins()) {
    auto* pb = out->Add();
    pb->set_lo(b.lo);
    pb->set_hi(b.hi);
    pb->set_count(b.count);
    pb->set_pooled_count(b.pooled_count);
    pb->set_heading_agrees(b.heading_agrees);
    pb->set_usable(b.usable);
    pb->set_merged(b.merged);
    pb->set_pooled_lo(b.pooled_lo);
    pb->set_pooled_hi(b.pooled_hi);
    for (int i = 0; i < 3; ++i) pb->add_mean(b.mean[i]);
    ToProto(b.second_moment, pb->mutable_second_moment());
  }
}

StatusOr<std::vector<slam::CalibrationBin>> ReadBins(
    const FieldCheck& check, const std::string& field,
    const google::protobuf::RepeatedPtrField<calib::Bin>& pbins, double bin_width) {
  // Lookups find a bin by arithmetic on the width (SimilarityCalibration::BinOf), so the bins
  // must be the grid [b w, min(1, (b + 1) w)) for b = 0, 1, ... up to 1.
  const int expected_bins = static_cast<int>(std::ceil(1.0 / bin_width - 1e-9));
  if (pbins.size() != 0 && pbins.size() != expected_bins)
    return check.Error(field, std::to_string(pbins.size()) + " bins, expected " +
                                  std::to_string(expected_bins) + " of width " +
                                  FormatDouble(bin_width));
  std::vector<slam::CalibrationBin> bins;
  for (int bi = 0; bi < pbins.size(); ++bi) {
    const auto& pb = pbins[bi];
    const std::string bin = field + "[" + std::to_string(bi) + "].";
    const double lo = bi * bin_width;
    const double hi = std::min(1.0, (bi + 1) * bin_width);
    if (!(std::abs(pb.lo() - lo) <= 1e-9))
      return check.Error(bin + "lo", FormatDouble(pb.lo()) + " is not " + FormatDouble(lo) +
                                         " (bins of width " + FormatDouble(bin_width) +
                                         " in order from 0)");
    if (!(std::abs(pb.hi() - hi) <= 1e-9))
      return check.Error(bin + "hi", FormatDouble(pb.hi()) + " is not " + FormatDouble(hi) +
                                         " (bins of width " + FormatDouble(bin_width) +
                                         " in order up to 1)");
    if (!(pb.pooled_lo() >= 0.0 && pb.pooled_lo() <= pb.lo() && pb.pooled_hi() >= pb.hi() &&
          pb.pooled_hi() <= 1.0))
      return check.Error(bin + "pooled_lo", "[" + FormatDouble(pb.pooled_lo()) + ", " +
                                                FormatDouble(pb.pooled_hi()) +
                                                ") does not hold the bin within [0, 1]");
    TAGFLEET_RETURN_IF_ERROR(check.Count(bin + "count", pb.count()));
    TAGFLEET_RETURN_IF_ERROR(check.Count(bin + "pooled_count", pb.pooled_count()));
    if (!(pb.heading_agrees() >= 0 && pb.heading_agrees() <= pb.count()))
      return check.Error(bin + "heading_agrees", std::to_string(pb.heading_agrees()) +
                                                     " is not in [0, count " +
                                                     std::to_string(pb.count()) + "]");
    if (pb.mean_size() != 3 || !AllFinite(pb.mean()))
      return check.Error(bin + "mean", "expected 3 finite values");
    if (pb.second_moment().values_size() != 9 || !AllFinite(pb.second_moment().values()))
      return check.Error(bin + "second_moment", "expected 9 finite values");
    slam::CalibrationBin b;
    b.lo = pb.lo();
    b.hi = pb.hi();
    b.count = pb.count();
    b.pooled_count = pb.pooled_count();
    b.heading_agrees = pb.heading_agrees();
    b.usable = pb.usable();
    b.merged = pb.merged();
    b.pooled_lo = pb.pooled_lo();
    b.pooled_hi = pb.pooled_hi();
    for (int i = 0; i < 3; ++i) b.mean[i] = pb.mean(i);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) b.second_moment(r, c) = pb.second_moment().values(3 * r + c);
    if (!IsSecondMoment(b.second_moment))
      return check.Error(bin + "second_moment",
                         "not a symmetric positive semi-definite matrix with entries within 1e12");
    bins.push_back(b);
  }
  return bins;
}

}  // namespace

const CalibrationModel* CalibrationSet::Find(slam::SimilarityMeasure measure,
                                             double theta_d_m) const {
  for (const auto& m : models) {
    if (m.measure == measure && std::abs(m.theta_d_m - theta_d_m) < 1e-3) return &m;
  }
  return nullptr;
}

std::string CalibrationSet::Describe() const {
  std::ostringstream out;
  for (size_t i = 0; i < models.size(); ++i) {
    if (i) out << ", ";
    out << slam::SimilarityMeasureName(models[i].measure) << "@" << models[i].theta_d_m << "m";
  }
  return models.empty() ? "no models" : out.str();
}

Status WriteCalibrationFile(const CalibrationSet& set, const std::filesystem::path& path) {
  calib::CalibrationFile file;
  file.set_format_version(kCalibrationFormatVersion);
  file.set_created_by("tagfleet calibrate");
  file.set_training_dataset(set.training_dataset);
  file.set_min_inquiries_per_m(set.min_inquiries_per_m);
  if (set.self_calibration) {
    auto* sc = file.mutable_self_calibration();
    sc->set_rounds(static_cast<uint32_t>(set.self_calibration->rounds));
    sc->set_last_change(set.self_calibration->last_change);
    sc->set_tolerance(set.self_calibration->tolerance);
    sc->set_converged(set.self_calibration->converged);
    sc->set_holdout(set.self_calibration->holdout);
  }
  auto* mn = file.mutable_motion_noise();
  mn->set_forward_var_per_m(set.motion_noise.forward_var_per_m);
  mn->set_lateral_var_per_m(set.motion_noise.lateral_var_per_m);
  mn->set_heading_var_per_rad(set.motion_noise.heading_var_per_rad);
  mn->set_heading_var_per_m(set.motion_noise.heading_var_per_m);
  mn->set_min_sigma_m(set.motion_noise.min_sigma_m);
  mn->set_min_sigma_rad(set.motion_noise.min_sigma_rad);
  for (const auto& m : set.models) {
    auto* pm = file.add_models();
    pm->set_measure(ToProto(m.measure));
    pm->set_theta_d_m(m.theta_d_m);
    pm->set_bin_width(m.bin_width);
    pm->set_min_pairs_per_bin(m.min_pairs_per_bin);
    pm->set_min_sigma_m(m.calibration.min_sigma_m());
    pm->set_min_sigma_rad(m.calibration.min_sigma_rad());
    pm->set_num_fingerprints(m.num_fingerprints);
    pm->set_num_pairs(m.num_pairs);
    pm->set_exclusion_m(m.exclusion_m);
    WriteBins(m.calibration, pm->mutable_bins());
    if (m.mirrored) WriteBins(*m.mirrored, pm->mutable_mirrored_bins());
  }
  for (const auto& a : set.antennas) file.add_antennas(a);
  for (const uint32_t p : set.mirror_partner) file.add_mirror_partner(p);
  if (!set.detection_model.empty()) {
    const slam::DetectionModel& dm = set.detection_model;
    auto* pd = file.mutable_detection_model();
    pd->set_cell_m(dm.cell_m());
    pd->set_half_extent_m(dm.half_extent_m());
    pd->set_max_count(dm.max_count());
    pd->set_far_rate(dm.far_rate());
    pd->set_concentration(dm.concentration());
    pd->set_path_prior_m(dm.path_prior_m());
    pd->set_outlier_rate(dm.outlier_rate());
    pd->set_covariance_scale(dm.covariance_scale());
    pd->set_num_inquiries(set.detection_model_inquiries);
    for (int a = 0; a < dm.num_antennas(); ++a) {
      auto* grid = pd->add_antennas();
      grid->mutable_rate()->Add(dm.rate(a).begin(), dm.rate(a).end());
    }
    for (int c = 0; c < dm.num_gain_classes(); ++c) {
      auto* pc = pd->add_gain_classes();
      pc->set_weight(dm.gain_class_weight(c));
      pc->set_concentration(dm.gain_class(c).concentration());
      for (int a = 0; a < dm.num_antennas(); ++a) {
        const auto& rate = dm.gain_class(c).rate(a);
        pc->add_antennas()->mutable_rate()->Add(rate.begin(), rate.end());
      }
    }
  }
  std::string bytes;
  if (!file.SerializeToString(&bytes)) return InternalError("cannot serialize calibration");
  // Written beside the target and renamed, so a crash never leaves a half-written file.
  return WriteTextFileAtomically(path, std::string(kMagic, sizeof(kMagic)) + bytes);
}

StatusOr<CalibrationSet> ParseCalibrationBytes(std::string_view data, const std::string& where) {
  if (data.size() < sizeof(kMagic) || data.compare(0, sizeof(kMagic), kMagic, sizeof(kMagic)) != 0)
    return InvalidArgumentError(where + ": not a tagfleet calibration file (bad magic)");
  if (data.size() - sizeof(kMagic) > kMaxCalibrationBytes)
    return InvalidArgumentError(where + ": " + std::to_string(data.size()) +
                                " bytes, more than the limit of " +
                                std::to_string(kMaxCalibrationBytes) + " for a calibration file");
  calib::CalibrationFile file;
  if (!file.ParseFromArray(data.data() + sizeof(kMagic),
                           static_cast<int>(data.size() - sizeof(kMagic))))
    return DataLossError(where + ": calibration file is corrupt (protobuf parse failed)");
  if (file.format_version() > kCalibrationFormatVersion)
    return InvalidArgumentError(where + ": written by a newer tagfleet (format " +
                                std::to_string(file.format_version()) + " > " +
                                std::to_string(kCalibrationFormatVersion) + ")");
  if (file.format_version() == 0) return DataLossError(where + ": format_version missing");

  const FieldCheck check{where};
  CalibrationSet set;
  set.training_dataset = file.training_dataset();
  set.min_inquiries_per_m = file.min_inquiries_per_m();
  if (file.has_self_calibration()) {
    const auto& sc = file.self_calibration();
    SelfCalibrationRecord r;
    r.rounds = static_cast<int>(std::min<uint32_t>(sc.rounds(), 1u << 20));
    r.last_change = sc.last_change();
    r.tolerance = sc.tolerance();
    r.converged = sc.converged();
    r.holdout = sc.holdout();
    // Informational only (nothing at run time reads it), but still no nan or inf passed on.
    TAGFLEET_RETURN_IF_ERROR(
        check.NonNegative("self_calibration.last_change", r.last_change, kMaxVariance));
    TAGFLEET_RETURN_IF_ERROR(
        check.NonNegative("self_calibration.tolerance", r.tolerance, kMaxVariance));
    set.self_calibration = r;
  }
  TAGFLEET_RETURN_IF_ERROR(
      check.NonNegative("min_inquiries_per_m", set.min_inquiries_per_m, kMaxCountOrLength));
  if (file.has_motion_noise()) {
    const auto& mn = file.motion_noise();
    set.motion_noise.forward_var_per_m = mn.forward_var_per_m();
    set.motion_noise.lateral_var_per_m = mn.lateral_var_per_m();
    set.motion_noise.heading_var_per_rad = mn.heading_var_per_rad();
    set.motion_noise.heading_var_per_m = mn.heading_var_per_m();
    set.motion_noise.min_sigma_m = mn.min_sigma_m();
    set.motion_noise.min_sigma_rad = mn.min_sigma_rad();
  }
  const slam::MotionNoiseModel& noise = set.motion_noise;
  TAGFLEET_RETURN_IF_ERROR(
      check.NonNegative("motion_noise.forward_var_per_m", noise.forward_var_per_m, kMaxVariance));
  TAGFLEET_RETURN_IF_ERROR(
      check.NonNegative("motion_noise.lateral_var_per_m", noise.lateral_var_per_m, kMaxVariance));
  TAGFLEET_RETURN_IF_ERROR(check.NonNegative("motion_noise.heading_var_per_rad",
                                             noise.heading_var_per_rad, kMaxVariance));
  TAGFLEET_RETURN_IF_ERROR(
      check.NonNegative("motion_noise.heading_var_per_m", noise.heading_var_per_m, kMaxVariance));
  TAGFLEET_RETURN_IF_ERROR(check.Sigma("motion_noise.min_sigma_m", noise.min_sigma_m));
  TAGFLEET_RETURN_IF_ERROR(check.Sigma("motion_noise.min_sigma_rad", noise.min_sigma_rad));
  for (int mi = 0; mi < file.models_size(); ++mi) {
    const auto& pm = file.models(mi);
    const std::string model = "models[" + std::to_string(mi) + "].";
    CalibrationModel m;
    switch (pm.measure()) {
      case calib::MEASURE_SINGLE:
        m.measure = slam::SimilarityMeasure::kSingle;
        break;
      case calib::MEASURE_SEQ:
        m.measure = slam::SimilarityMeasure::kSeq;
        break;
      case calib::MEASURE_TERM:
        m.measure = slam::SimilarityMeasure::kTerm;
        break;
      default:
        return check.Error(model + "measure", "unknown measure " + std::to_string(pm.measure()));
    }
    m.theta_d_m = pm.theta_d_m();
    m.bin_width = pm.bin_width();
    m.min_pairs_per_bin = pm.min_pairs_per_bin();
    m.num_fingerprints = pm.num_fingerprints();
    m.num_pairs = pm.num_pairs();
    m.exclusion_m = pm.exclusion_m();
    TAGFLEET_RETURN_IF_ERROR(check.Positive(model + "theta_d_m", m.theta_d_m, kMaxAbsCoordinateM));
    if (!(m.bin_width >= kMinBinWidth && m.bin_width <= 1.0))
      return check.Error(model + "bin_width", FormatDouble(m.bin_width) + " is not in [0.001, 1]");
    TAGFLEET_RETURN_IF_ERROR(
        check.NonNegative(model + "exclusion_m", m.exclusion_m, kMaxAbsCoordinateM));
    TAGFLEET_RETURN_IF_ERROR(check.Count(model + "min_pairs_per_bin", m.min_pairs_per_bin));
    TAGFLEET_RETURN_IF_ERROR(check.Count(model + "num_fingerprints", m.num_fingerprints));
    TAGFLEET_RETURN_IF_ERROR(check.Count(model + "num_pairs", m.num_pairs));
    TAGFLEET_RETURN_IF_ERROR(check.Sigma(model + "min_sigma_m", pm.min_sigma_m()));
    TAGFLEET_RETURN_IF_ERROR(check.Sigma(model + "min_sigma_rad", pm.min_sigma_rad()));
    TAGFLEET_ASSIGN_OR_RETURN(auto bins, ReadBins(check, model + "bins", pm.bins(), m.bin_width));
    m.calibration =
        slam::SimilarityCalibration(std::move(bins), pm.min_sigma_m(), pm.min_sigma_rad());
    if (pm.mirrored_bins_size() > 0) {
      TAGFLEET_ASSIGN_OR_RETURN(
          auto mirrored, ReadBins(check, model + "mirrored_bins", pm.mirrored_bins(), m.bin_width));
      m.mirrored = slam::SimilarityCalibration(std::move(mirrored), pm.min_sigma_m(),
                                               pm.min_sigma_rad(), /*mirrored=*/true);
    }
    set.models.push_back(std::move(m));
  }
  set.antennas.assign(file.antennas().begin(), file.antennas().end());
  set.mirror_partner.assign(file.mirror_partner().begin(), file.mirror_partner().end());
  if (!set.mirror_partner.empty()) {
    if (set.mirror_partner.size() != set.antennas.size())
      return check.Error("mirror_partner", std::to_string(set.mirror_partner.size()) +
                                               " entries for " +
                                               std::to_string(set.antennas.size()) + " antennas");
    if (const Status s = slam::AntennaMirror::Validate(set.mirror_partner); !s.ok())
      return check.Error("mirror_partner", s.message());
  }
  for (size_t mi = 0; mi < set.models.size(); ++mi)
    if (set.models[mi].mirrored && set.mirror_partner.empty())
      return check.Error("models[" + std::to_string(mi) + "].mirrored_bins",
                         "mirrored bins without mirror_partner");
  if (file.has_detection_model()) {
    const auto& pd = file.detection_model();
    TAGFLEET_RETURN_IF_ERROR(
        check.Positive("detection_model.cell_m", pd.cell_m(), kMaxAbsCoordinateM));
    TAGFLEET_RETURN_IF_ERROR(
        check.Positive("detection_model.half_extent_m", pd.half_extent_m(), kMaxAbsCoordinateM));
    const double side = std::round(2.0 * pd.half_extent_m() / pd.cell_m());
    if (!(side >= 1.0 && side <= kMaxDetectionCellsPerSide))
      return check.Error("detection_model.cell_m", "grid of " + FormatDouble(side) +
                                                       " cells per side, expected 1 to " +
                                                       std::to_string(kMaxDetectionCellsPerSide));
    if (pd.max_count() < 1 || pd.max_count() > kMaxDetectionCount)
      return check.Error("detection_model.max_count", std::to_string(pd.max_count()) +
                                                          " is not in [1, " +
                                                          std::to_string(kMaxDetectionCount) + "]");
    if (pd.antennas_size() < 1 || pd.antennas_size() > kMaxDetectionAntennas)
      return check.Error("detection_model.antennas", std::to_string(pd.antennas_size()) +
                                                         " antennas, expected 1 to " +
                                                         std::to_string(kMaxDetectionAntennas));
    // The model tabulates log P(count) per cell, count and grid (pooled and each gain class).
    const double table_entries = static_cast<double>(pd.antennas_size()) * side * side *
                                 (pd.max_count() + 1.0) * (1.0 + pd.gain_classes_size());
    if (table_entries > kMaxDetectionTableEntries)
      return check.Error("detection_model", "its likelihood tables would hold " +
                                                FormatDouble(table_entries) +
                                                " entries, more than the limit of " +
                                                FormatDouble(kMaxDetectionTableEntries));
    if (!(pd.far_rate() >= 0.0 && pd.far_rate() <= 1.0))
      return check.Error("detection_model.far_rate",
                         FormatDouble(pd.far_rate()) + " is not a rate in [0, 1]");
    TAGFLEET_RETURN_IF_ERROR(
        check.NonNegative("detection_model.concentration", pd.concentration(), kMaxCountOrLength));
    TAGFLEET_RETURN_IF_ERROR(
        check.NonNegative("detection_model.path_prior_m", pd.path_prior_m(), kMaxAbsCoordinateM));
    TAGFLEET_RETURN_IF_ERROR(
        check.NonNegative("detection_model.outlier_rate", pd.outlier_rate(), 0.5));
    TAGFLEET_RETURN_IF_ERROR(check.NonNegative("detection_model.covariance_scale",
                                               pd.covariance_scale(), slam::kMaxCovarianceScale));
    TAGFLEET_RETURN_IF_ERROR(check.Count("detection_model.num_inquiries", pd.num_inquiries()));
    // The rate grids of one model (pooled or one gain class).
    auto read_grids = [&](const auto& antennas, const std::string& field,
                          std::vector<std::vector<float>>& rates) -> Status {
      if (antennas.size() != pd.antennas_size())
        return check.Error(field, std::to_string(antennas.size()) + " antennas, expected " +
                                      std::to_string(pd.antennas_size()));
      for (int a = 0; a < antennas.size(); ++a) {
        const std::string grid = field + "[" + std::to_string(a) + "].rate";
        const auto& r = antennas.Get(a).rate();
        if (r.size() != static_cast<int>(side * side))
          return check.Error(grid, std::to_string(r.size()) + " cells, expected " +
                                       std::to_string(static_cast<int>(side * side)));
        for (int i = 0; i < r.size(); ++i)
          if (!(r[i] >= 0.0f && r[i] <= 1.0f))
            return check.Error(grid, "cell " + std::to_string(i) + ": " + FormatDouble(r[i]) +
                                         " is not a rate in [0, 1]");
        rates.emplace_back(r.begin(), r.end());
      }
      return Status::Ok();
    };
    std::vector<std::vector<float>> rates;
    TAGFLEET_RETURN_IF_ERROR(read_grids(pd.antennas(), "detection_model.antennas", rates));
    set.detection_model =
        slam::DetectionModel(pd.antennas_size(), pd.cell_m(), pd.half_extent_m(), pd.max_count(),
                             std::move(rates), pd.far_rate(), pd.concentration());
    std::vector<slam::DetectionModel> classes;
    std::vector<double> weights;
    for (int ci = 0; ci < pd.gain_classes_size(); ++ci) {
      const auto& pc = pd.gain_classes(ci);
      const std::string gain_class = "detection_model.gain_classes[" + std::to_string(ci) + "].";
      TAGFLEET_RETURN_IF_ERROR(
          check.Positive(gain_class + "weight", pc.weight(), kMaxCountOrLength));
      TAGFLEET_RETURN_IF_ERROR(
          check.NonNegative(gain_class + "concentration", pc.concentration(), kMaxCountOrLength));
      std::vector<std::vector<float>> class_rates;
      TAGFLEET_RETURN_IF_ERROR(read_grids(pc.antennas(), gain_class + "antennas", class_rates));
      classes.emplace_back(pd.antennas_size(), pd.cell_m(), pd.half_extent_m(), pd.max_count(),
                           std::move(class_rates), pd.far_rate(), pc.concentration());
      weights.push_back(pc.weight());
    }
    if (!classes.empty())
      set.detection_model.SetGainClasses(std::move(classes), std::move(weights));
    set.detection_model.set_path_prior_m(pd.path_prior_m());
    set.detection_model.SetOutlierRate(pd.outlier_rate());
    set.detection_model.set_covariance_scale(pd.covariance_scale());
    set.detection_model_inquiries = pd.num_inquiries();
  }
  return set;
}

StatusOr<CalibrationSet> ReadCalibrationFile(const std::filesystem::path& path) {
  TAGFLEET_ASSIGN_OR_RETURN(std::string data, ReadTextFile(path));
  return ParseCalibrationBytes(data, path.string());
}

}  // namespace tagfleet::io
