// Every number of a calibration file is checked against its domain; a bad one is refused with
// the file and the field, before any of it reaches the method.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <random>

#include "io/calibration_file.h"
#include "io/dataset_test_util.h"
#include "proto/calibration.pb.h"

namespace tagfleet::io {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr size_t kMagicBytes = 8;

CalibrationSet MakeSet() {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0), d(-1.0, 1.0);
  slam::CalibrationAccumulator acc(0.1);
  for (int i = 0; i < 500; ++i) acc.Add(u(rng), Eigen::Vector3d(d(rng), d(rng), d(rng)));
  CalibrationSet set;
  set.training_dataset = "corridor";
  CalibrationModel m;
  m.measure = slam::SimilarityMeasure::kSeq;
  m.theta_d_m = 1.0;
  m.calibration = slam::SimilarityCalibration::Fit(acc, slam::CalibrationOptions{});
  set.models.push_back(m);
  std::vector<std::vector<float>> rates(2, std::vector<float>(16, 0.3f));
  set.detection_model = slam::DetectionModel(2, 0.5, 1.0, 5, std::move(rates), 0.01);
  return set;
}

// A valid file's message, changed by `edit`, then parsed from bytes.
class CalibrationRangeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::filesystem::path path = dir_.path() / "calib.bin";
    ASSERT_TRUE(WriteCalibrationFile(MakeSet(), path).ok());
    const std::string bytes = testing::ReadFile(path);
    magic_ = bytes.substr(0, kMagicBytes);
    ASSERT_TRUE(file_.ParseFromString(bytes.substr(kMagicBytes)));
  }

  StatusOr<CalibrationSet> Parse(const std::function<void(calib::CalibrationFile&)>& edit) {
    calib::CalibrationFile file = file_;
    edit(file);
    return ParseCalibrationBytes(magic_ + file.SerializeAsString(), "cal.bin");
  }
  std::string Error(const std::function<void(calib::CalibrationFile&)>& edit) {
    StatusOr<CalibrationSet> set = Parse(edit);
    EXPECT_FALSE(set.ok()) << "expected the file to be refused";
    if (set.ok()) return "";
    EXPECT_EQ(set.status().code(), StatusCode::kInvalidArgument);
    return set.status().message();
  }

  testing::ScopedTempDir dir_;
  std::string magic_;
  calib::CalibrationFile file_;
};

TEST_F(CalibrationRangeTest, ValidFileParses) {
  StatusOr<CalibrationSet> set = Parse([](calib::CalibrationFile&) {});
  ASSERT_TRUE(set.ok()) << set.status().message();
  EXPECT_FALSE(set->detection_model.empty());
}

TEST_F(CalibrationRangeTest, DetectionFarRateMustBeARate) {
  EXPECT_EQ(Error([](auto& f) { f.mutable_detection_model()->set_far_rate(kNan); }),
            "cal.bin: field \"detection_model.far_rate\": nan is not a rate in [0, 1]");
  EXPECT_EQ(Error([](auto& f) { f.mutable_detection_model()->set_far_rate(1.5); }),
            "cal.bin: field \"detection_model.far_rate\": 1.5 is not a rate in [0, 1]");
}

TEST_F(CalibrationRangeTest, MotionNoiseMustBeFiniteAndNonNegative) {
  EXPECT_EQ(Error([](auto& f) { f.mutable_motion_noise()->set_forward_var_per_m(kNan); }),
            "cal.bin: field \"motion_noise.forward_var_per_m\": nan is not in [0, 1e+06]");
  EXPECT_EQ(Error([](auto& f) { f.mutable_motion_noise()->set_lateral_var_per_m(-0.001); }),
            "cal.bin: field \"motion_noise.lateral_var_per_m\": -0.001 is not in [0, 1e+06]");
  EXPECT_EQ(Error([](auto& f) { f.mutable_motion_noise()->set_min_sigma_m(kInf); }),
            "cal.bin: field \"motion_noise.min_sigma_m\": inf is not a standard deviation in "
            "(0, 1e+06]");
  EXPECT_EQ(Error([](auto& f) { f.mutable_motion_noise()->set_min_sigma_rad(0.0); }),
            "cal.bin: field \"motion_noise.min_sigma_rad\": 0 is not a standard deviation in "
            "(0, 1e+06]");
}

TEST_F(CalibrationRangeTest, SelfCalibrationRecordIsOptionalAndFinite) {
  StatusOr<CalibrationSet> plain = Parse([](auto&) {});
  ASSERT_TRUE(plain.ok()) << plain.status().ToString();
  EXPECT_FALSE(plain->self_calibration.has_value());  // A ground-truth (or older) file.
  StatusOr<CalibrationSet> self = Parse([](auto& f) {
    f.mutable_self_calibration()->set_rounds(3);
    f.mutable_self_calibration()->set_last_change(0.02);
    f.mutable_self_calibration()->set_tolerance(0.05);
    f.mutable_self_calibration()->set_converged(true);
  });
  ASSERT_TRUE(self.ok()) << self.status().ToString();
  ASSERT_TRUE(self->self_calibration.has_value());
  EXPECT_EQ(self->self_calibration->rounds, 3);
  EXPECT_TRUE(self->self_calibration->converged);
  EXPECT_FALSE(self->self_calibration->holdout);
  EXPECT_EQ(Error([](auto& f) { f.mutable_self_calibration()->set_last_change(kNan); }),
            "cal.bin: field \"self_calibration.last_change\": nan is not in [0, 1e+06]");
  EXPECT_EQ(Error([](auto& f) { f.mutable_self_calibration()->set_tolerance(-1.0); }),
            "cal.bin: field \"self_calibration.tolerance\": -1 is not in [0, 1e+06]");
}

TEST_F(CalibrationRangeTest, ModelSigmaFloorsMustBePositive) {
  EXPECT_EQ(Error([](auto& f) { f.mutable_models(0)->set_min_sigma_m(kInf); }),
            "cal.bin: field \"models[0].min_sigma_m\": inf is not a standard deviation in "
            "(0, 1e+06]");
  EXPECT_EQ(Error([](auto& f) { f.mutable_models(0)->set_theta_d_m(kNan); }),
            "cal.bin: field \"models[0].theta_d_m\": nan is not in (0, 1e+06]");
}

TEST_F(CalibrationRangeTest, BinsMustBeFiniteAndInOrder) {
  EXPECT_EQ(Error([](auto& f) { f.mutable_models(0)->mutable_bins(0)->set_lo(kNan); }),
            "cal.bin: field \"models[0].bins[0].lo\": nan is not 0 (bins of width 0.1 in order "
            "from 0)");
  EXPECT_EQ(Error([](auto& f) { f.mutable_models(0)->mutable_bins(3)->set_hi(0.9); }),
            "cal.bin: field \"models[0].bins[3].hi\": 0.9 is not 0.4 (bins of width 0.1 in "
            "order up to 1)");
  EXPECT_EQ(Error([](auto& f) { f.mutable_models(0)->mutable_bins()->RemoveLast(); }),
            "cal.bin: field \"models[0].bins\": 9 bins, expected 10 of width 0.1");
  EXPECT_EQ(Error([](auto& f) {
              f.mutable_models(0)->mutable_bins(2)->mutable_second_moment()->set_values(0, -4.0);
            }),
            "cal.bin: field \"models[0].bins[2].second_moment\": not a symmetric positive "
            "semi-definite matrix with entries within 1e12");
  EXPECT_EQ(Error([](auto& f) { f.mutable_models(0)->mutable_bins(1)->set_count(-1); }),
            "cal.bin: field \"models[0].bins[1].count\": -1 is negative");
}

TEST_F(CalibrationRangeTest, DetectionGridIsBoundedBeforeAllocation) {
  EXPECT_EQ(Error([](auto& f) { f.mutable_detection_model()->set_max_count(2000000000); }),
            "cal.bin: field \"detection_model.max_count\": 2000000000 is not in [1, 1000]");
  EXPECT_EQ(Error([](auto& f) { f.mutable_detection_model()->set_cell_m(kNan); }),
            "cal.bin: field \"detection_model.cell_m\": nan is not in (0, 1e+06]");
  EXPECT_EQ(Error([](auto& f) {
              f.mutable_detection_model()->mutable_antennas(1)->mutable_rate()->Set(5, -0.5f);
            }),
            "cal.bin: field \"detection_model.antennas[1].rate\": cell 5: -0.5 is not a rate in "
            "[0, 1]");
}

TEST_F(CalibrationRangeTest, ReadingAFileNamesItsPath) {
  const std::filesystem::path path = dir_.path() / "nan.bin";
  calib::CalibrationFile file = file_;
  file.mutable_detection_model()->set_far_rate(kNan);
  testing::WriteFile(path, magic_ + file.SerializeAsString());
  StatusOr<CalibrationSet> set = ReadCalibrationFile(path);
  ASSERT_FALSE(set.ok());
  EXPECT_EQ(set.status().message(),
            path.string() + ": field \"detection_model.far_rate\": nan is not a rate in [0, 1]");
}

}  // namespace
}  // namespace tagfleet::io
