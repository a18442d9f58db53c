#include "services/mapper/mapper_config.h"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "slam/graph/initialization.h"
#include "slam/similarity/similarity_measure.h"

namespace tagfleet::mapper {
namespace {

constexpr int kConfigFormatVersion = 1;

bool IsValidId(std::string_view id, size_t max_length) {
  if (id.empty() || id.size() > max_length) return false;
  for (char c : id) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '.' || c == '-';
    if (!ok) return false;
  }
  return true;
}

std::string Num(double v) { return fmt::format("{}", v); }

}  // namespace

Status MapperConfig::Validate() const {
  TAGFLEET_RETURN_IF_ERROR(method.Validate());
  if (antennas.empty()) return InvalidArgumentError("--antennas: at least one antenna is needed");
  std::set<std::string> seen;
  for (const std::string& a : antennas) {
    if (!IsValidId(a, 32))
      return InvalidArgumentError(fmt::format("--antennas: '{}' is not a valid antenna name", a));
    if (!seen.insert(a).second)
      return InvalidArgumentError(fmt::format("--antennas: '{}' listed twice", a));
  }
  std::set<std::string> robots;
  for (const StartPose& s : start_poses) {
    if (!robots.insert(s.robot).second)
      return InvalidArgumentError(fmt::format("--start-pose: robot '{}' given twice", s.robot));
  }
  if (!(start_sigma_m > 0.0) || !std::isfinite(start_sigma_m))
    return InvalidArgumentError("--start-sigma-m must be > 0");
  if (!(start_sigma_rad > 0.0) || !std::isfinite(start_sigma_rad))
    return InvalidArgumentError("--start-sigma-rad must be > 0");
  return Status::Ok();
}

std::string MapperConfig::Describe() const {
  std::string s = method.Describe();
  s += ", antennas ";
  for (size_t i = 0; i < antennas.size(); ++i) s += (i ? "," : "") + antennas[i];
  if (!start_poses.empty()) {
    s += ", start poses";
    for (const StartPose& p : start_poses) s += " " + FormatStartPose(p);
  }
  return s;
}

std::string MapperConfigToJson(const MapperConfig& c) {
  nlohmann::ordered_json j;
  j["format_version"] = kConfigFormatVersion;
  j["measure"] = std::string(slam::SimilarityMeasureName(c.method.measure));
  j["theta_s"] = c.method.theta_s;
  j["theta_d_m"] = c.method.theta_d_m;
  j["relaxation"] = c.method.relaxation;
  j["exclusion_m"] = c.method.exclusion_m;
  j["loop_closure_loss"] = slam::LossKindName(c.method.loop_closure_loss.kind);
  j["loop_closure_loss_scale"] = c.method.loop_closure_loss.scale;
  j["init"] = slam::InitMethodName(c.method.init);
  j["max_iterations"] = c.method.max_iterations;
  j["antennas"] = c.antennas;
  nlohmann::ordered_json starts = nlohmann::ordered_json::array();
  for (const StartPose& s : c.start_poses)
    starts.push_back({{"robot", s.robot},
                      {"x_m", s.pose.x_m},
                      {"y_m", s.pose.y_m},
                      {"theta_rad", s.pose.theta_rad}});
  j["start_poses"] = starts;
  j["start_sigma_m"] = c.start_sigma_m;
  j["start_sigma_rad"] = c.start_sigma_rad;
  return j.dump(2) + "\n";
}

StatusOr<MapperConfig> MapperConfigFromJson(std::string_view text, const std::string& file_name) {
  MapperConfig c;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    const int version = j.at("format_version").get<int>();
    if (version > kConfigFormatVersion)
      return FailedPreconditionError(
          fmt::format("{}: format version {} is newer than this build's {}", file_name, version,
                      kConfigFormatVersion));
    const std::string measure = j.at("measure").get<std::string>();
    const auto m = slam::ParseSimilarityMeasure(measure);
    if (!m)
      return InvalidArgumentError(fmt::format("{}: unknown measure '{}'", file_name, measure));
    c.method.measure = *m;
    c.method.theta_s = j.at("theta_s").get<double>();
    c.method.theta_d_m = j.at("theta_d_m").get<double>();
    c.method.relaxation = j.at("relaxation").get<double>();
    c.method.exclusion_m = j.at("exclusion_m").get<double>();
    const std::string loss = j.at("loop_closure_loss").get<std::string>();
    const auto l = slam::ParseLossKind(loss);
    if (!l) return InvalidArgumentError(fmt::format("{}: unknown loss '{}'", file_name, loss));
    c.method.loop_closure_loss.kind = *l;
    c.method.loop_closure_loss.scale = j.at("loop_closure_loss_scale").get<double>();
    const std::string init = j.at("init").get<std::string>();
    const auto i = slam::ParseInitMethod(init);
    if (!i) return InvalidArgumentError(fmt::format("{}: unknown init '{}'", file_name, init));
    c.method.init = *i;
    c.method.max_iterations = j.at("max_iterations").get<int>();
    c.antennas = j.at("antennas").get<std::vector<std::string>>();
    c.start_poses.clear();
    for (const auto& s : j.at("start_poses")) {
      c.start_poses.push_back({s.at("robot").get<std::string>(),
                               slam::Pose2(s.at("x_m").get<double>(), s.at("y_m").get<double>(),
                                           s.at("theta_rad").get<double>())});
    }
    c.start_sigma_m = j.at("start_sigma_m").get<double>();
    c.start_sigma_rad = j.at("start_sigma_rad").get<double>();
  } catch (const std::exception& e) {
    return InvalidArgumentError(fmt::format("{}: {}", file_name, e.what()));
  }
  const Status valid = c.Validate();
  if (!valid.ok()) return valid.WithContext(file_name);
  return c;
}

std::vector<std::string> ConfigDifferences(const MapperConfig& a, const MapperConfig& b) {
  std::vector<std::string> out;
  auto diff = [&](const char* name, const std::string& x, const std::string& y) {
    if (x != y) out.push_back(fmt::format("{}: {} (stored) vs {} (given)", name, x, y));
  };
  diff("measure", std::string(slam::SimilarityMeasureName(a.method.measure)),
       std::string(slam::SimilarityMeasureName(b.method.measure)));
  diff("theta_s", Num(a.method.theta_s), Num(b.method.theta_s));
  diff("theta_d", Num(a.method.theta_d_m), Num(b.method.theta_d_m));
  diff("relaxation", Num(a.method.relaxation), Num(b.method.relaxation));
  diff("exclusion", Num(a.method.exclusion_m), Num(b.method.exclusion_m));
  diff("loop_closure_loss", slam::LossKindName(a.method.loop_closure_loss.kind),
       slam::LossKindName(b.method.loop_closure_loss.kind));
  diff("loop_closure_loss_scale", Num(a.method.loop_closure_loss.scale),
       Num(b.method.loop_closure_loss.scale));
  diff("init", slam::InitMethodName(a.method.init), slam::InitMethodName(b.method.init));
  diff("max_iterations", std::to_string(a.method.max_iterations),
       std::to_string(b.method.max_iterations));
  auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + v[i];
    return s;
  };
  diff("antennas", join(a.antennas), join(b.antennas));
  auto starts = [&](const MapperConfig& c) {
    std::vector<std::string> v;
    for (const StartPose& s : c.start_poses) v.push_back(FormatStartPose(s));
    return join(v);
  };
  diff("start_poses", starts(a), starts(b));
  diff("start_sigma_m", Num(a.start_sigma_m), Num(b.start_sigma_m));
  diff("start_sigma_rad", Num(a.start_sigma_rad), Num(b.start_sigma_rad));
  return out;
}

StatusOr<std::unique_ptr<slam::MappingPipeline>> MakePipeline(
    const MapperConfig& config, const io::CalibrationSet& calibration) {
  TAGFLEET_RETURN_IF_ERROR(config.Validate());
  TAGFLEET_ASSIGN_OR_RETURN(const io::CalibrationModel* model,
                            method::FindModel(calibration, config.method));
  TAGFLEET_ASSIGN_OR_RETURN(
      auto pipeline,
      slam::MappingPipeline::Create(method::PipelineOptionsFor(config.method, calibration),
                                    (model)->calibration, config.antennas.size()));
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  information(0, 0) = information(1, 1) = 1.0 / (config.start_sigma_m * config.start_sigma_m);
  information(2, 2) = 1.0 / (config.start_sigma_rad * config.start_sigma_rad);
  for (const StartPose& s : config.start_poses)
    TAGFLEET_RETURN_IF_ERROR((pipeline)->SetStartPose(s.robot, s.pose, information));
  return pipeline;
}

}  // namespace tagfleet::mapper
