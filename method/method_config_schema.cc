#include "method/method_config_schema.h"

#include <cstdlib>

#include "slam/graph/initialization.h"
#include "slam/graph/optimizer.h"
#include "slam/similarity/similarity_measure.h"

namespace tagfleet::method {
namespace {

using Field = ConfigField<MethodConfig>;

std::string MeasureName(slam::SimilarityMeasure m) {
  return std::string(slam::SimilarityMeasureName(m));
}
bool ParseMeasure(const std::string& text, slam::SimilarityMeasure* out) {
  const auto m = slam::ParseSimilarityMeasure(text);
  if (m) *out = *m;
  return m.has_value();
}
std::string LossName(slam::LossKind k) { return slam::LossKindName(k); }
bool ParseLoss(const std::string& text, slam::LossKind* out) {
  const auto k = slam::ParseLossKind(text);
  if (k) *out = *k;
  return k.has_value();
}
std::string InitName(slam::InitMethod m) { return slam::InitMethodName(m); }
bool ParseInit(const std::string& text, slam::InitMethod* out) {
  const auto m = slam::ParseInitMethod(text);
  if (m) *out = *m;
  return m.has_value();
}

ConfigSchema<MethodConfig> MakeSchema() {
  using C = MethodConfig;
  ConfigSchema<C> s;
  s.push_back(EnumField<C, slam::SimilarityMeasure>(
      "measure", "--measure", "Similarity measure: single|seq|term",
      +[](C& c) -> slam::SimilarityMeasure& { return c.measure; }, {"single", "seq", "term"},
      MeasureName, ParseMeasure));
  s.push_back(ValueField<C, double>(
      "theta_s", "--theta-s", "Similarity threshold theta_S of a loop closure, in [0, 1]",
      +[](C& c) -> double& { return c.theta_s; }, CLI::Range(0.0, 1.0)));
  s.push_back(ValueField<C, double>(
      "theta_d_m", "--theta-d", "Combined-fingerprint window theta_D in metres",
      +[](C& c) -> double& { return c.theta_d_m; }, CLI::PositiveNumber));
  s.push_back(ValueField<C, double>(
      "relaxation", "--relaxation", "Factor on every odometry covariance",
      +[](C& c) -> double& { return c.relaxation; }, CLI::PositiveNumber));
  s.push_back(ValueField<C, double>(
      "exclusion_m", "--exclusion",
      "A robot's own fingerprints this close along its path (m) are no candidates; must match "
      "the calibration",
      +[](C& c) -> double& { return c.exclusion_m; }, CLI::NonNegativeNumber));
  s.push_back(EnumField<C, slam::LossKind>(
      "loop_closure_loss", "--loss",
      "Robust loss on loop closures (beyond the paper): none|huber|cauchy",
      +[](C& c) -> slam::LossKind& { return c.loop_closure_loss.kind; },
      {"none", "huber", "cauchy"}, LossName, ParseLoss));
  s.push_back(ValueField<C, double>(
      "loop_closure_loss_scale", "--loss-scale", "Robust loss scale in standard deviations",
      +[](C& c) -> double& { return c.loop_closure_loss.scale; }, CLI::PositiveNumber));
  s.push_back(EnumField<C, slam::InitMethod>(
      "init", "--init",
      "Initial guess of the final solve: as-given (odometry chain), odometry, spanning-tree, "
      "orientation-first",
      +[](C& c) -> slam::InitMethod& { return c.init; },
      {"as-given", "odometry", "spanning-tree", "orientation-first"}, InitName, ParseInit));
  s.push_back(ValueField<C, int>(
      "max_iterations", "--max-iterations", "Iterations of the final solve",
      +[](C& c) -> int& { return c.max_iterations; }, CLI::NonNegativeNumber));
  return s;
}

}  // namespace

const ConfigSchema<MethodConfig>& MethodConfigSchema() {
  static const ConfigSchema<MethodConfig> schema = MakeSchema();
  return schema;
}

const ConfigField<MethodConfig>& MethodConfigField(std::string_view key) {
  for (const auto& f : MethodConfigSchema())
    if (f.key == key) return f;
  std::abort();
}

void AddMethodFlags(CLI::App& app, MethodConfig& config, AddedFlags& added,
                    const std::string& loss_flag) {
  AddFlags(app, MethodConfigSchema(), config, added, {{"loop_closure_loss", loss_flag}});
}

}  // namespace tagfleet::method
