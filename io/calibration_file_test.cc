#include "io/calibration_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

namespace tagfleet::io {
namespace {

std::filesystem::path TempPath(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() /
             ("tagfleet_calib_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

CalibrationSet MakeSet() {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0), d(-1.0, 1.0);
  slam::CalibrationAccumulator acc(0.1);
  for (int i = 0; i < 500; ++i) acc.Add(u(rng), Eigen::Vector3d(d(rng), d(rng), d(rng)));
  slam::CalibrationOptions opt;
  CalibrationSet set;
  set.training_dataset = "corridor";
  set.min_inquiries_per_m = 3.0;
  set.motion_noise.forward_var_per_m = 0.123;
  CalibrationModel m;
  m.measure = slam::SimilarityMeasure::kTerm;
  m.theta_d_m = 2.0;
  m.min_pairs_per_bin = opt.min_pairs_per_bin;
  m.num_pairs = 500;
  m.calibration = slam::SimilarityCalibration::Fit(acc, opt);
  set.models.push_back(m);
  return set;
}

TEST(CalibrationFileTest, RoundTrip) {
  const auto path = TempPath("roundtrip.calib");
  const CalibrationSet set = MakeSet();
  ASSERT_TRUE(WriteCalibrationFile(set, path).ok());
  auto read = ReadCalibrationFile(path);
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  EXPECT_EQ(read->training_dataset, "corridor");
  EXPECT_DOUBLE_EQ(read->motion_noise.forward_var_per_m, 0.123);
  ASSERT_EQ(read->models.size(), 1u);
  const CalibrationModel* m = read->Find(slam::SimilarityMeasure::kTerm, 2.0);
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(read->Find(slam::SimilarityMeasure::kSeq, 2.0), nullptr);
  ASSERT_EQ(m->calibration.bins().size(), set.models[0].calibration.bins().size());
  for (size_t i = 0; i < m->calibration.bins().size(); ++i) {
    const auto& a = m->calibration.bins()[i];
    const auto& b = set.models[0].calibration.bins()[i];
    EXPECT_EQ(a.count, b.count);
    EXPECT_EQ(a.usable, b.usable);
    EXPECT_EQ(a.second_moment, b.second_moment);
  }
  EXPECT_EQ(read->Describe(), "term@2m");
}

TEST(CalibrationFileTest, RejectsWrongMagicNewerVersionAndMissingFile) {
  EXPECT_EQ(ReadCalibrationFile(TempPath("missing.calib")).status().code(), StatusCode::kNotFound);
  const auto junk = TempPath("junk.calib");
  std::ofstream(junk) << "robot,t,x,y,theta\n";
  auto r = ReadCalibrationFile(junk);
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("bad magic"), std::string::npos);

  // A file whose version field says 99: built by hand with the same framing.
  const auto path = TempPath("future.calib");
  ASSERT_TRUE(WriteCalibrationFile(MakeSet(), path).ok());
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  // Field 1 (format_version, varint) is serialized first: tag 0x08 then the value.
  ASSERT_EQ(static_cast<unsigned char>(bytes[8]), 0x08);
  bytes[9] = 99;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  r = ReadCalibrationFile(path);
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("newer tagfleet (format 99 > " +
                                      std::to_string(kCalibrationFormatVersion) + ")"),
            std::string::npos)
      << r.status().message();
}

TEST(CalibrationFileTest, MirroredBinsAndAntennaMirrorRoundTrip) {
  CalibrationSet set = MakeSet();
  set.antennas = {"left", "right"};
  set.mirror_partner = {1, 0};
  std::vector<slam::CalibrationBin> bins = set.models.front().calibration.bins();
  for (auto& b : bins) {
    b.mean = Eigen::Vector3d(2.5, -0.1, 0.02);
    b.heading_agrees = b.count;
  }
  set.models.front().mirrored = slam::SimilarityCalibration(bins, 0.01, 0.005, true);
  const auto path = TempPath("mirrored.calib");
  ASSERT_TRUE(WriteCalibrationFile(set, path).ok());
  auto r = ReadCalibrationFile(path);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->antennas, set.antennas);
  EXPECT_EQ(r->mirror_partner, set.mirror_partner);
  ASSERT_TRUE(r->models.front().mirrored.has_value());
  const auto& m = *r->models.front().mirrored;
  EXPECT_TRUE(m.mirrored());
  ASSERT_EQ(m.bins().size(), bins.size());
  EXPECT_EQ(m.bins().back().heading_agrees, bins.back().heading_agrees);
  // A mirrored constraint: heading pi and the learned offset.
  const auto c = m.ConstraintFor(0.95);
  if (bins.back().usable) {
    ASSERT_TRUE(c.has_value());
    EXPECT_DOUBLE_EQ(c->delta.z(), M_PI);
    EXPECT_DOUBLE_EQ(c->delta.x(), 2.5);
  }
  EXPECT_FALSE(r->models.front().calibration.mirrored());
}

TEST(CalibrationFileTest, FormatOneFilesStillOpenWithoutMirror) {
  const auto path = TempPath("v1.calib");
  ASSERT_TRUE(WriteCalibrationFile(MakeSet(), path).ok());
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  ASSERT_EQ(static_cast<unsigned char>(bytes[8]), 0x08);
  bytes[9] = 1;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  auto r = ReadCalibrationFile(path);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_TRUE(r->mirror_partner.empty());
  EXPECT_FALSE(r->models.front().mirrored.has_value());
}

TEST(CalibrationFileTest, RejectsAMirrorThatIsNotMutual) {
  CalibrationSet set = MakeSet();
  set.antennas = {"a", "b", "c"};
  set.mirror_partner = {1, 2, 0};
  const auto path = TempPath("badmirror.calib");
  ASSERT_TRUE(WriteCalibrationFile(set, path).ok());
  auto r = ReadCalibrationFile(path);
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("field \"mirror_partner\""), std::string::npos)
      << r.status().message();
}

}  // namespace
}  // namespace tagfleet::io

namespace tagfleet::io {
namespace {

TEST(CalibrationFileTest, DetectionModelRoundTrip) {
  const int side = 8;
  std::vector<std::vector<float>> rates(2, std::vector<float>(side * side, 0.0f));
  for (int i = 0; i < side * side; ++i) {
    rates[0][i] = 0.01f * static_cast<float>(i % 50);
    rates[1][i] = 0.5f;
  }
  CalibrationSet set = MakeSet();
  set.detection_model = slam::DetectionModel(2, 0.5, 2.0, 8, rates, 1e-4, 3.5);
  {
    std::vector<std::vector<float>> weak = rates;
    for (auto& grid : weak)
      for (float& q : grid) q *= 0.5f;
    std::vector<slam::DetectionModel> classes;
    classes.emplace_back(2, 0.5, 2.0, 8, weak, 1e-4, 7.0);
    classes.emplace_back(2, 0.5, 2.0, 8, rates, 1e-4, 9.0);
    set.detection_model.SetGainClasses(std::move(classes), {1.0, 3.0});
  }
  set.detection_model.set_path_prior_m(1.75);
  set.detection_model_inquiries = 1234;
  const auto path = TempPath("detection.calib");
  ASSERT_TRUE(WriteCalibrationFile(set, path).ok());
  auto read = ReadCalibrationFile(path);
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  const slam::DetectionModel& m = read->detection_model;
  ASSERT_FALSE(m.empty());
  EXPECT_EQ(m.num_antennas(), 2);
  EXPECT_EQ(m.max_count(), 8);
  EXPECT_EQ(m.cells_per_side(), side);
  EXPECT_EQ(m.rate(0), rates[0]);
  EXPECT_DOUBLE_EQ(m.concentration(), 3.5);
  ASSERT_EQ(m.num_gain_classes(), 2);
  EXPECT_DOUBLE_EQ(m.gain_class_weight(0), 0.25);
  EXPECT_DOUBLE_EQ(m.gain_class(1).concentration(), 9.0);
  EXPECT_EQ(m.gain_class(0).rate(1), set.detection_model.gain_class(0).rate(1));
  EXPECT_EQ(read->detection_model_inquiries, 1234);
  EXPECT_DOUBLE_EQ(m.path_prior_m(), 1.75);
  // No outlier rate written (as in files from before the field): none read, the plain grid.
  EXPECT_EQ(m.outlier_rate(), 0.0);
  // Nor a covariance scale: not derived, the mapper's default applies.
  EXPECT_EQ(m.covariance_scale(), 0.0);
  EXPECT_FLOAT_EQ(m.LogLikelihood(0, {0.0, 1.0}, 3),
                  set.detection_model.LogLikelihood(0, {0.0, 1.0}, 3));
  set.detection_model.SetOutlierRate(0.02);
  set.detection_model.set_covariance_scale(0.37);
  ASSERT_TRUE(WriteCalibrationFile(set, path).ok());
  auto mixed = ReadCalibrationFile(path);
  ASSERT_TRUE(mixed.ok()) << mixed.status().ToString();
  EXPECT_DOUBLE_EQ(mixed->detection_model.covariance_scale(), 0.37);
  EXPECT_DOUBLE_EQ(mixed->detection_model.outlier_rate(), 0.02);
  EXPECT_DOUBLE_EQ(mixed->detection_model.gain_class(1).outlier_rate(), 0.02);
  EXPECT_FLOAT_EQ(mixed->detection_model.LogLikelihood(0, {0.0, 1.0}, 3),
                  set.detection_model.LogLikelihood(0, {0.0, 1.0}, 3));
  // A file without a model reads back an empty one.
  ASSERT_TRUE(WriteCalibrationFile(MakeSet(), path).ok());
  EXPECT_TRUE(ReadCalibrationFile(path)->detection_model.empty());
}

}  // namespace
}  // namespace tagfleet::io
