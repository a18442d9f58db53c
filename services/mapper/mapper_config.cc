#include "services/mapper/mapper_config.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "common/identifier.h"
#include "method/method_config_schema.h"
#include "method/method_pipeline.h"

namespace tagfleet::mapper {
namespace {

constexpr int kConfigFormatVersion = 1;

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + v[i];
  return s;
}

}  // namespace

Status MapperConfig::Validate() const {
  TAGFLEET_RETURN_IF_ERROR(method.Validate());
  if (antennas.empty()) return InvalidArgumentError("--antennas: at least one antenna is needed");
  std::set<std::string> seen;
  for (const std::string& a : antennas) {
    if (!IsValidId(a, IdKind::kAntenna))
      return InvalidArgumentError(fmt::format("--antennas: '{}' is not a valid antenna name", a));
    if (!seen.insert(a).second)
      return InvalidArgumentError(fmt::format("--antennas: '{}' listed twice", a));
  }
  return start_priors().Validate();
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

const method::ConfigSchema<MapperConfig>& MapperConfigSchema() {
  static const method::ConfigSchema<MapperConfig> schema = [] {
    using C = MapperConfig;
    method::ConfigSchema<C> s = method::NestedFields<C, method::MethodConfig>(
        method::MethodConfigSchema(), +[](C& c) -> method::MethodConfig& { return c.method; });

    method::ConfigField<C> antennas;
    antennas.key = "antennas";
    antennas.flag = "--antennas";
    antennas.help = "Comma-separated antenna names inquiries may carry";
    antennas.to_json = [](const C& c) { return nlohmann::ordered_json(c.antennas); };
    antennas.from_json = [](const nlohmann::json& j, C& c) {
      c.antennas = j.get<std::vector<std::string>>();
    };
    antennas.add_flag = [help = antennas.help](CLI::App& app, const std::string& name, C& c) {
      return app
          .add_option_function<std::string>(
              name,
              [&c](const std::string& text) {
                c.antennas.clear();
                std::stringstream ss(text);
                for (std::string a; std::getline(ss, a, ',');) c.antennas.push_back(a);
              },
              help)
          ->default_str(Join(c.antennas));
    };
    s.push_back(std::move(antennas));

    method::ConfigField<C> starts;
    starts.key = "start_poses";
    starts.flag = "--start-pose";
    starts.help = method::kStartPoseHelp;
    starts.to_json = [](const C& c) {
      nlohmann::ordered_json a = nlohmann::ordered_json::array();
      for (const StartPose& p : c.start_poses)
        a.push_back({{"robot", p.robot},
                     {"x_m", p.pose.x_m},
                     {"y_m", p.pose.y_m},
                     {"theta_rad", p.pose.theta_rad}});
      return a;
    };
    starts.from_json = [](const nlohmann::json& j, C& c) {
      c.start_poses.clear();
      for (const auto& p : j)
        c.start_poses.push_back({p.at("robot").get<std::string>(),
                                 slam::Pose2(p.at("x_m").get<double>(), p.at("y_m").get<double>(),
                                             p.at("theta_rad").get<double>())});
    };
    starts.text = [](const C& c) {
      std::vector<std::string> v;
      for (const StartPose& p : c.start_poses) v.push_back(FormatStartPose(p));
      return Join(v);
    };
    starts.add_flag = [help = starts.help](CLI::App& app, const std::string& name, C& c) {
      return app.add_option_function<std::vector<std::string>>(
          name,
          [&c](const std::vector<std::string>& texts) {
            c.start_poses.clear();
            for (const std::string& text : texts) {
              StatusOr<StartPose> p = ParseStartPose(text);
              if (!p.ok()) throw CLI::ValidationError(p.status().message());
              c.start_poses.push_back(*p);
            }
          },
          help);
    };
    s.push_back(std::move(starts));

    s.push_back(method::ValueField<C, double>(
        "start_sigma_m", "--start-sigma-m", method::kStartSigmaMHelp,
        +[](C& c) -> double& { return c.start_sigma_m; }));
    s.push_back(method::ValueField<C, double>(
        "start_sigma_rad", "--start-sigma-rad", method::kStartSigmaRadHelp,
        +[](C& c) -> double& { return c.start_sigma_rad; }));
    return s;
  }();
  return schema;
}

std::string MapperConfigToJson(const MapperConfig& c) {
  nlohmann::ordered_json j;
  j["format_version"] = kConfigFormatVersion;
  method::WriteJsonFields(MapperConfigSchema(), c, j);
  return j.dump(2) + "\n";
}

StatusOr<MapperConfig> MapperConfigFromJson(std::string_view text, const std::string& file_name) {
  // mapper.json is a few hundred bytes; the bound keeps a damaged or hostile file from costing
  // more than a small constant to refuse.
  constexpr size_t kMaxConfigBytes = size_t{1} << 20;
  if (text.size() > kMaxConfigBytes) {
    return InvalidArgumentError(
        fmt::format("{}: {} bytes, more than the {} a configuration may have", file_name,
                    text.size(), kMaxConfigBytes));
  }
  MapperConfig c;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    const int version = method::JsonValue<int>(j.at("format_version"), "format_version");
    if (version > kConfigFormatVersion)
      return FailedPreconditionError(
          fmt::format("{}: format version {} is newer than this build's {}", file_name, version,
                      kConfigFormatVersion));
    method::ReadJsonFields(MapperConfigSchema(), j, c);
  } catch (const std::exception& e) {
    return InvalidArgumentError(fmt::format("{}: {}", file_name, e.what()));
  }
  const Status valid = c.Validate();
  if (!valid.ok()) return valid.WithContext(file_name);
  return c;
}

std::vector<std::string> ConfigDifferences(const MapperConfig& a, const MapperConfig& b) {
  return method::FieldDifferences(MapperConfigSchema(), a, b);
}

MapperConfig MergeGivenFields(const MapperConfig& stored, const MapperConfig& given_config,
                              const std::set<std::string>& given) {
  return method::MergeFields(MapperConfigSchema(), stored, given_config, given);
}

StatusOr<std::unique_ptr<slam::MappingPipeline>> MakePipeline(
    const MapperConfig& config, const io::CalibrationSet& calibration) {
  TAGFLEET_RETURN_IF_ERROR(config.Validate());
  // The robots' mounting is the one the calibration was trained with (it records the mirror).
  TAGFLEET_ASSIGN_OR_RETURN(method::MethodPipeline made,
                            method::MakeMethodPipeline(config.method, calibration, config.antennas,
                                                       /*mounts=*/{}));
  if (!made.mirror.warning.empty()) spdlog::warn("{}", made.mirror.warning);
  if (made.theta_s.automatic) spdlog::info("theta_S {}", made.theta_s.Describe());
  std::unique_ptr<slam::MappingPipeline> pipeline = std::move(made.pipeline);
  TAGFLEET_RETURN_IF_ERROR(method::SetStartPriors(config.start_priors(), *pipeline));
  return pipeline;
}

}  // namespace tagfleet::mapper
