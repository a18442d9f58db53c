#ifndef TAGFLEET_TOOLS_JSON_OUTPUT_H_
#define TAGFLEET_TOOLS_JSON_OUTPUT_H_

#include <cstdio>
#include <nlohmann/json.hpp>

#include "slam/core/pose2.h"
#include "slam/eval/error_stats.h"

namespace tagfleet::tools {

inline nlohmann::json ToJson(const slam::Pose2& pose) {
  return {{"x_m", pose.x_m}, {"y_m", pose.y_m}, {"theta_rad", pose.theta_rad}};
}

inline nlohmann::json ToJson(const slam::ErrorStats& stats) {
  return {{"nodes", stats.num_nodes},
          {"mean_m", stats.mean_m},
          {"rmse_m", stats.rmse_m},
          {"max_m", stats.max_m},
          {"heading_mean_abs_rad", stats.heading_mean_abs_rad}};
}

// One JSON document on stdout, indented, newline-terminated.
inline void PrintJson(const nlohmann::json& doc) {
  const std::string text = doc.dump(2);
  std::fwrite(text.data(), 1, text.size(), stdout);
  std::fputc('\n', stdout);
}

}  // namespace tagfleet::tools

#endif  // TAGFLEET_TOOLS_JSON_OUTPUT_H_
