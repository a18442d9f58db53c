#include "method/method_config.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "method/method_config_schema.h"
#include "method/method_pipeline.h"
#include "method/method_test_util.h"
#include "slam/loop_closure/automatic_threshold.h"

namespace tagfleet::method {
namespace {

io::CalibrationSet SingleCalibration() {
  return testing::CorridorCalibration({{slam::SimilarityMeasure::kSingle, 1.0}});
}

TEST(MethodConfigTest, DefaultsChooseTheThresholdAutomatically) {
  const MethodConfig c = RecommendedConfig();
  EXPECT_FALSE(c.theta_s.has_value());
  EXPECT_EQ(c.variant, MethodVariant::kExtended);
  EXPECT_TRUE(c.Validate().ok());
  EXPECT_NE(c.Describe().find("theta_S auto"), std::string::npos) << c.Describe();
}

TEST(MethodConfigTest, PaperVariantFixesTheThresholdAndDropsTheExtensions) {
  MethodConfig c;
  c.variant = MethodVariant::kPaper;
  EXPECT_FALSE(c.Validate().ok()) << "robust loss and automatic threshold are not the paper's";
  std::set<std::string> given = {"method"};
  ApplyVariantDefaults(c, given);
  EXPECT_TRUE(c.Validate().ok()) << c.Validate().ToString();
  EXPECT_EQ(c.theta_s, kPaperThetaS);
  EXPECT_EQ(c.loop_closure_loss.kind, slam::LossKind::kNone);
  EXPECT_EQ(EffectiveClosureSelection(c), ClosureSelection::kNone);
  EXPECT_EQ(given, (std::set<std::string>{"method", "theta_s", "loop_closure_loss"}));

  MethodConfig loss;  // A loss given on the command line stays, and is refused.
  loss.variant = MethodVariant::kPaper;
  std::set<std::string> with_loss = {"method", "loop_closure_loss"};
  ApplyVariantDefaults(loss, with_loss);
  const Status v = loss.Validate();
  ASSERT_FALSE(v.ok());
  EXPECT_NE(v.message().find("least squares"), std::string::npos) << v.message();

  MethodConfig extended;  // Nothing changes for the extended method.
  std::set<std::string> none;
  ApplyVariantDefaults(extended, none);
  EXPECT_FALSE(extended.theta_s.has_value());
  EXPECT_TRUE(none.empty());
}

TEST(MethodConfigTest, SchemaWritesAutoAndReadsFilesOfEitherForm) {
  const ConfigSchema<MethodConfig>& schema = MethodConfigSchema();
  nlohmann::ordered_json j;
  WriteJsonFields(schema, MethodConfig{}, j);
  EXPECT_EQ(j["theta_s"], "auto");
  EXPECT_EQ(j["method"], "extended");
  MethodConfig back;
  back.theta_s = 0.7;
  ReadJsonFields(schema, nlohmann::json::parse(j.dump()), back);
  EXPECT_FALSE(back.theta_s.has_value());

  // A file written before the automatic threshold and the variant: a number, no "method".
  nlohmann::json old = nlohmann::json::parse(j.dump());
  old.erase("method");
  old["theta_s"] = 0.2;
  MethodConfig read;
  ReadJsonFields(schema, old, read);
  EXPECT_EQ(read.theta_s, 0.2);
  EXPECT_EQ(read.variant, MethodVariant::kExtended);

  old["theta_s"] = "sometimes";
  EXPECT_THROW(ReadJsonFields(schema, old, read), std::invalid_argument);
  old.erase("theta_s");
  EXPECT_ANY_THROW(ReadJsonFields(schema, old, read)) << "theta_s is no optional key";
}

TEST(MethodConfigTest, ThresholdFlagTakesAutoOrAUnitNumber) {
  for (const auto& [text, ok] : std::vector<std::pair<std::string, bool>>{{"auto", true},
                                                                          {"0.35", true},
                                                                          {"1", true},
                                                                          {"1.5", false},
                                                                          {"x", false},
                                                                          {"", false}}) {
    CLI::App app;
    MethodConfig c;
    c.theta_s = 0.9;
    AddedFlags added;
    AddMethodFlags(app, c, added);
    std::vector<std::string> args = {"--theta-s", text};
    std::reverse(args.begin(), args.end());
    bool parsed = true;
    try {
      app.parse(args);
    } catch (const CLI::ParseError&) {
      parsed = false;
    }
    EXPECT_EQ(parsed, ok) << text;
    if (parsed && text == "auto") {
      EXPECT_FALSE(c.theta_s.has_value());
    }
    if (parsed && text == "0.35") {
      EXPECT_EQ(c.theta_s, 0.35);
    }
  }
}

TEST(ChooseThetaSTest, FixedStaysAndAutomaticComesFromTheTrainingPairs) {
  const io::CalibrationSet set = SingleCalibration();
  MethodConfig fixed;
  fixed.theta_s = 0.45;
  const auto f = ChooseThetaS(fixed, set);
  ASSERT_TRUE(f.ok());
  EXPECT_EQ(f->theta_s, 0.45);
  EXPECT_FALSE(f->automatic);

  const auto a = ChooseThetaS(MethodConfig{}, set);
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  EXPECT_TRUE(a->automatic);
  EXPECT_GE(a->heading_precision, 0.99);
  const io::CalibrationModel& model = set.models.front();
  const auto same = slam::ChooseThreshold(model.calibration);
  ASSERT_TRUE(same.ok());
  EXPECT_GE(a->theta_s, same->theta_s);
  if (model.mirrored) {
    const auto mirrored = slam::ChooseThreshold(*model.mirrored);
    ASSERT_TRUE(mirrored.ok());
    EXPECT_DOUBLE_EQ(a->theta_s, std::max(same->theta_s, mirrored->theta_s));
  } else {
    EXPECT_DOUBLE_EQ(a->theta_s, same->theta_s);
  }
}

TEST(ChooseThetaSTest, AFileWithoutHeadingStatisticsSaysHowToUpgrade) {
  io::CalibrationSet set = SingleCalibration();
  for (io::CalibrationModel& m : set.models) {
    std::vector<slam::CalibrationBin> bins = m.calibration.bins();
    for (auto& b : bins) b.heading_agrees = 0;
    m.calibration = slam::SimilarityCalibration(bins, m.calibration.min_sigma_m(),
                                                m.calibration.min_sigma_rad());
  }
  const auto a = ChooseThetaS(MethodConfig{}, set);
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.status().message().find("recalibrate"), std::string::npos) << a.status().message();
  MethodConfig fixed;
  fixed.theta_s = 0.2;
  EXPECT_TRUE(ChooseThetaS(fixed, set).ok());
}

TEST(MakeMethodPipelineTest, PaperVariantMatchesSameDirectionPassesOnly) {
  const io::CalibrationSet set = SingleCalibration();
  const io::Dataset data = testing::Simulated("supermarket", 1, 30.0);
  auto extended = MakeMethodPipeline(MethodConfig{}, set, data.antenna_names, data.antenna_mounts);
  ASSERT_TRUE(extended.ok()) << extended.status().ToString();
  EXPECT_EQ(extended->mirror.enabled, !set.mirror_partner.empty());
  EXPECT_EQ(extended->pipeline->options().theta_s, extended->theta_s.theta_s);

  MethodConfig paper;
  paper.variant = MethodVariant::kPaper;
  std::set<std::string> given;
  ApplyVariantDefaults(paper, given);
  auto p = MakeMethodPipeline(paper, set, data.antenna_names, data.antenna_mounts);
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  EXPECT_FALSE(p->mirror.enabled);
  EXPECT_TRUE(p->mirror.warning.empty());
  EXPECT_EQ(p->pipeline->options().theta_s, kPaperThetaS);
}

}  // namespace
}  // namespace tagfleet::method
