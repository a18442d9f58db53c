#include "io/tum_trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "io/text_file.h"

namespace tagfleet::io {
namespace {

TEST(TumTrajectoryTest, WritesPlanarPosesAsUnitYawQuaternions) {
  const std::string text = FormatTum({{"r1", 1.5, {2.0, -3.0, M_PI / 2}}});
  EXPECT_EQ(text.substr(0, 1), "#");
  const std::string line = text.substr(text.find('\n') + 1);
  double v[8];
  ASSERT_EQ(std::sscanf(line.c_str(), "%lf %lf %lf %lf %lf %lf %lf %lf", &v[0], &v[1], &v[2], &v[3],
                        &v[4], &v[5], &v[6], &v[7]),
            8);
  EXPECT_DOUBLE_EQ(v[0], 1.5);
  EXPECT_DOUBLE_EQ(v[1], 2.0);
  EXPECT_DOUBLE_EQ(v[2], -3.0);
  EXPECT_EQ(v[3], 0.0);
  EXPECT_EQ(v[4], 0.0);
  EXPECT_EQ(v[5], 0.0);
  EXPECT_NEAR(v[6], std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(v[7], std::sqrt(0.5), 1e-15);
}

TEST(TumTrajectoryTest, RoundTripsEveryHeading) {
  std::vector<slam::StampedPose> poses;
  for (int i = 0; i < 64; ++i) {
    const double theta = -M_PI + 2.0 * M_PI * (i + 0.5) / 64;
    poses.push_back({"r1", 0.1 * i, {0.5 * i, -0.25 * i, theta}});
  }
  const auto back = ParseTum(FormatTum(poses), "r1.tum", "r1");
  ASSERT_TRUE(back.ok()) << back.status().message();
  ASSERT_EQ(back->size(), poses.size());
  for (size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ((*back)[i].stamp_s, poses[i].stamp_s);
    EXPECT_EQ((*back)[i].pose.x_m, poses[i].pose.x_m);
    EXPECT_EQ((*back)[i].pose.y_m, poses[i].pose.y_m);
    EXPECT_NEAR((*back)[i].pose.theta_rad, poses[i].pose.theta_rad, 1e-12);
  }
}

TEST(TumTrajectoryTest, RefusesMalformedLinesWithFileAndLine) {
  const struct {
    const char* text;
    const char* why;
  } cases[] = {
      {"1 0 0 0 0 0 0\n", "expected 8 numbers"},
      {"1 0 0 0 0 0 0 x\n", "qw"},
      {"1 0 0 0 0 0 0 0.5\n", "unit length"},
      {"1 0 0 0.1 0 0 0 1\n", "planar"},
      {"2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n", "timestamp"},
  };
  for (const auto& c : cases) {
    const auto parsed = ParseTum(std::string("# header\n") + c.text, "f.tum", "r1");
    ASSERT_FALSE(parsed.ok()) << c.text;
    EXPECT_NE(parsed.status().message().find("f.tum:"), std::string::npos)
        << parsed.status().message();
    EXPECT_NE(parsed.status().message().find(c.why), std::string::npos)
        << parsed.status().message();
  }
}

TEST(TumTrajectoryTest, WritesOneFilePerRobotSortedByStamp) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("tum_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const auto files =
      WriteTumFiles(dir, {{"r2", 2.0, {1, 1, 0}}, {"r1", 1.0, {0, 0, 0}}, {"r2", 1.0, {0, 1, 0}}});
  ASSERT_TRUE(files.ok()) << files.status().message();
  ASSERT_EQ(files->size(), 2u);
  EXPECT_EQ((*files)[0].filename(), "r1.tum");
  const auto text = ReadTextFile(dir / "r2.tum");
  ASSERT_TRUE(text.ok());
  const auto r2 = ParseTum(*text, "r2.tum", "r2");
  ASSERT_TRUE(r2.ok());
  ASSERT_EQ(r2->size(), 2u);
  EXPECT_EQ((*r2)[0].stamp_s, 1.0);
  EXPECT_FALSE(WriteTumFiles(dir, {{"r1", 1.0, {}}, {"r1", 1.0, {}}}).ok());
  EXPECT_FALSE(WriteTumFiles(dir, {{"bad id", 1.0, {}}}).ok());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tagfleet::io
