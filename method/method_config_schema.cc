#include "method/method_config_schema.h"

#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>

#include "common/cli.h"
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

std::string VariantName(MethodVariant v) { return MethodVariantName(v); }
bool ParseVariant(const std::string& text, MethodVariant* out) {
  const auto v = ParseMethodVariant(text);
  if (v) *out = *v;
  return v.has_value();
}

std::string GraphName(GraphKind k) { return GraphKindName(k); }
bool ParseGraph(const std::string& text, GraphKind* out) {
  const auto k = ParseGraphKind(text);
  if (k) *out = *k;
  return k.has_value();
}

constexpr char kAuto[] = "auto";

// "auto" or a similarity in [0, 1].
std::optional<std::optional<double>> ParseThreshold(const std::string& text) {
  if (text == kAuto) return std::optional<double>();
  size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used != text.size() || !(v >= 0.0 && v <= 1.0)) return std::nullopt;
  return std::optional<double>(v);
}

// theta_S: a number, or "auto" for the choice from the training pairs (mapper.json files written
// before the automatic choice hold a number, which stays what they ran).
ConfigField<MethodConfig> ThresholdField() {
  using C = MethodConfig;
  ConfigField<C> f;
  f.key = "theta_s";
  f.flag = "--theta-s";
  f.help =
      "Similarity threshold theta_S of a loop closure: a number in [0, 1], or auto (chosen from "
      "the calibration's training pairs, docs/method.md)";
  f.check = CLI::Validator(
      [](std::string& text) -> std::string {
        return ParseThreshold(text) ? "" : "must be auto or a number in [0, 1], got " + text;
      },
      "auto|[0,1]");
  f.to_json = [](const C& c) {
    return c.theta_s ? nlohmann::ordered_json(*c.theta_s) : nlohmann::ordered_json(kAuto);
  };
  f.from_json = [](const nlohmann::json& j, C& c) {
    if (j.is_string()) {
      if (j.get<std::string>() != kAuto)
        throw std::invalid_argument("theta_s must be auto or a number");
      c.theta_s.reset();
      return;
    }
    c.theta_s = JsonValue<double>(j, "theta_s");
  };
  f.add_flag = [help = f.help, check = f.check](CLI::App& app, const std::string& name, C& c) {
    return app
        .add_option_function<std::string>(
            name, [&c](const std::string& v) { c.theta_s = *ParseThreshold(v); }, help)
        ->check(check)
        ->default_str(c.theta_s ? std::to_string(*c.theta_s) : std::string(kAuto));
  };
  return f;
}

ConfigSchema<MethodConfig> MakeSchema() {
  using C = MethodConfig;
  ConfigSchema<C> s;
  ConfigField<C> variant = EnumField<C, MethodVariant>(
      "method", "--method",
      "extended (default: opposite-direction matching, robust loss, closure guard, automatic "
      "theta_S) or paper (the published method: fixed theta_S, least squares, no rejection)",
      +[](C& c) -> MethodVariant& { return c.variant; }, {"extended", "paper"}, VariantName,
      ParseVariant);
  variant.optional_in_file = true;
  s.push_back(std::move(variant));
  s.push_back(EnumField<C, slam::SimilarityMeasure>(
      "measure", "--measure", "Similarity measure: single|seq|term",
      +[](C& c) -> slam::SimilarityMeasure& { return c.measure; }, {"single", "seq", "term"},
      MeasureName, ParseMeasure));
  s.push_back(ThresholdField());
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
      "loop_closure_loss", "--loop-closure-loss",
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
  ConfigField<C> graph = EnumField<C, GraphKind>(
      "graph", "--graph",
      "full (a graph node per inquiry, as in the paper) or places (a node per place: revisits "
      "add constraints to existing nodes, so the graph grows with the area, docs/lifelong.md)",
      +[](C& c) -> GraphKind& { return c.graph; }, {"full", "places"}, GraphName, ParseGraph);
  graph.optional_in_file = true;
  s.push_back(std::move(graph));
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

void AddMethodFlags(CLI::App& app, MethodConfig& config, AddedFlags& added) {
  AddFlags(app, MethodConfigSchema(), config, added);
  AddDeprecatedMethodNames(app);
}

void AddDeprecatedMethodNames(CLI::App& app) {
  if (CLI::Option* loss = app.get_option_no_throw("--loop-closure-loss"))
    cli::AddDeprecatedName(app, loss, "--loss");
}

}  // namespace tagfleet::method
