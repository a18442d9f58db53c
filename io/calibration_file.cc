#include "io/calibration_file.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "io/text_file.h"
#include "proto/calibration.pb.h"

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
    for (const auto& b : m.calibration.bins()) {
      auto* pb = pm->add_bins();
      pb->set_lo(b.lo);
      pb->set_hi(b.hi);
      pb->set_count(b.count);
      pb->set_pooled_count(b.pooled_count);
      pb->set_usable(b.usable);
      pb->set_merged(b.merged);
      pb->set_pooled_lo(b.pooled_lo);
      pb->set_pooled_hi(b.pooled_hi);
      for (int i = 0; i < 3; ++i) pb->add_mean(b.mean[i]);
      ToProto(b.second_moment, pb->mutable_second_moment());
    }
  }
  if (!set.detection_model.empty()) {
    const slam::DetectionModel& dm = set.detection_model;
    auto* pd = file.mutable_detection_model();
    pd->set_cell_m(dm.cell_m());
    pd->set_half_extent_m(dm.half_extent_m());
    pd->set_max_count(dm.max_count());
    pd->set_far_rate(dm.far_rate());
    pd->set_concentration(dm.concentration());
    pd->set_path_prior_m(dm.path_prior_m());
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

StatusOr<CalibrationSet> ReadCalibrationFile(const std::filesystem::path& path) {
  const std::string where = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) return NotFoundError(where + ": cannot open calibration file");
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (data.size() < sizeof(kMagic) || data.compare(0, sizeof(kMagic), kMagic, sizeof(kMagic)) != 0)
    return InvalidArgumentError(where + ": not a tagfleet calibration file (bad magic)");
  calib::CalibrationFile file;
  if (!file.ParseFromArray(data.data() + sizeof(kMagic),
                           static_cast<int>(data.size() - sizeof(kMagic))))
    return DataLossError(where + ": calibration file is corrupt (protobuf parse failed)");
  if (file.format_version() > kCalibrationFormatVersion)
    return InvalidArgumentError(where + ": written by a newer tagfleet (format " +
                                std::to_string(file.format_version()) + " > " +
                                std::to_string(kCalibrationFormatVersion) + ")");
  if (file.format_version() == 0) return DataLossError(where + ": format_version missing");

  CalibrationSet set;
  set.training_dataset = file.training_dataset();
  set.min_inquiries_per_m = file.min_inquiries_per_m();
  if (file.has_motion_noise()) {
    const auto& mn = file.motion_noise();
    set.motion_noise.forward_var_per_m = mn.forward_var_per_m();
    set.motion_noise.lateral_var_per_m = mn.lateral_var_per_m();
    set.motion_noise.heading_var_per_rad = mn.heading_var_per_rad();
    set.motion_noise.heading_var_per_m = mn.heading_var_per_m();
    set.motion_noise.min_sigma_m = mn.min_sigma_m();
    set.motion_noise.min_sigma_rad = mn.min_sigma_rad();
  }
  for (int mi = 0; mi < file.models_size(); ++mi) {
    const auto& pm = file.models(mi);
    const std::string model_where = where + ": model " + std::to_string(mi);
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
        return DataLossError(model_where + ": unknown measure " + std::to_string(pm.measure()));
    }
    m.theta_d_m = pm.theta_d_m();
    m.bin_width = pm.bin_width();
    m.min_pairs_per_bin = pm.min_pairs_per_bin();
    m.num_fingerprints = pm.num_fingerprints();
    m.num_pairs = pm.num_pairs();
    m.exclusion_m = pm.exclusion_m();
    if (!(m.theta_d_m > 0.0) || !(m.bin_width > 0.0 && m.bin_width <= 1.0))
      return DataLossError(model_where + ": theta_d_m or bin_width out of range");
    std::vector<slam::CalibrationBin> bins;
    for (int bi = 0; bi < pm.bins_size(); ++bi) {
      const auto& pb = pm.bins(bi);
      if (pb.mean_size() != 3 || pb.second_moment().values_size() != 9 || !AllFinite(pb.mean()) ||
          !AllFinite(pb.second_moment().values()))
        return DataLossError(model_where + ": bin " + std::to_string(bi) +
                             " has a malformed mean or second moment");
      slam::CalibrationBin b;
      b.lo = pb.lo();
      b.hi = pb.hi();
      b.count = pb.count();
      b.pooled_count = pb.pooled_count();
      b.usable = pb.usable();
      b.merged = pb.merged();
      b.pooled_lo = pb.pooled_lo();
      b.pooled_hi = pb.pooled_hi();
      for (int i = 0; i < 3; ++i) b.mean[i] = pb.mean(i);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) b.second_moment(r, c) = pb.second_moment().values(3 * r + c);
      bins.push_back(b);
    }
    m.calibration =
        slam::SimilarityCalibration(std::move(bins), pm.min_sigma_m(), pm.min_sigma_rad());
    set.models.push_back(std::move(m));
  }
  if (file.has_detection_model()) {
    const auto& pd = file.detection_model();
    const double side = pd.half_extent_m() > 0.0 && pd.cell_m() > 0.0
                            ? std::round(2.0 * pd.half_extent_m() / pd.cell_m())
                            : 0.0;
    if (!(side >= 1.0 && side <= 4096.0) || pd.max_count() < 1 || pd.antennas_size() < 1)
      return DataLossError(where + ": detection model has a malformed grid");
    if (!(pd.concentration() >= 0.0 && std::isfinite(pd.concentration())))
      return DataLossError(where + ": detection model concentration is not a finite value >= 0");
    // The rate grids of one model (pooled or one gain class).
    auto read_grids = [&](const auto& antennas, std::vector<std::vector<float>>& rates) -> Status {
      if (antennas.size() != pd.antennas_size())
        return DataLossError(where + ": detection model gain class has " +
                             std::to_string(antennas.size()) + " antennas, expected " +
                             std::to_string(pd.antennas_size()));
      for (int a = 0; a < antennas.size(); ++a) {
        const auto& r = antennas.Get(a).rate();
        if (r.size() != static_cast<int>(side * side))
          return DataLossError(where + ": detection model antenna " + std::to_string(a) + " has " +
                               std::to_string(r.size()) + " cells, expected " +
                               std::to_string(static_cast<int>(side * side)));
        for (float q : r)
          if (!(q >= 0.0f && q <= 1.0f))
            return DataLossError(where + ": detection model rate outside [0, 1]");
        rates.emplace_back(r.begin(), r.end());
      }
      return Status::Ok();
    };
    std::vector<std::vector<float>> rates;
    if (Status st = read_grids(pd.antennas(), rates); !st.ok()) return st;
    set.detection_model =
        slam::DetectionModel(pd.antennas_size(), pd.cell_m(), pd.half_extent_m(), pd.max_count(),
                             std::move(rates), pd.far_rate(), pd.concentration());
    std::vector<slam::DetectionModel> classes;
    std::vector<double> weights;
    for (const auto& pc : pd.gain_classes()) {
      if (!(pc.weight() > 0.0 && std::isfinite(pc.weight())) ||
          !(pc.concentration() >= 0.0 && std::isfinite(pc.concentration())))
        return DataLossError(where + ": detection model gain class with a bad weight");
      std::vector<std::vector<float>> class_rates;
      if (Status st = read_grids(pc.antennas(), class_rates); !st.ok()) return st;
      classes.emplace_back(pd.antennas_size(), pd.cell_m(), pd.half_extent_m(), pd.max_count(),
                           std::move(class_rates), pd.far_rate(), pc.concentration());
      weights.push_back(pc.weight());
    }
    if (!classes.empty())
      set.detection_model.SetGainClasses(std::move(classes), std::move(weights));
    if (!(pd.path_prior_m() >= 0.0 && std::isfinite(pd.path_prior_m())))
      return DataLossError(where + ": detection model path prior " +
                           std::to_string(pd.path_prior_m()) + " m is not a distance");
    set.detection_model.set_path_prior_m(pd.path_prior_m());
    set.detection_model_inquiries = pd.num_inquiries();
  }
  return set;
}

}  // namespace tagfleet::io
