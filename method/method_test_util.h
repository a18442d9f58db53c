#ifndef TAGFLEET_METHOD_METHOD_TEST_UTIL_H_
#define TAGFLEET_METHOD_METHOD_TEST_UTIL_H_

// Small inputs shared by the method's tests (header-only, test code only): short simulated runs
// keep every test fast while exercising the real simulator, pipeline and optimiser.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "io/calibration_file.h"
#include "io/dataset.h"
#include "method/calibration_training.h"
#include "sim/simulator.h"

namespace tagfleet::method::testing {

inline io::Dataset Simulated(const std::string& scenario, uint64_t seed, double length_m,
                             int robots = 1) {
  sim::SimulationOptions o;
  o.scenario = scenario;
  o.seed = seed;
  o.length_m = length_m;
  o.robots = robots;
  StatusOr<sim::SimulationResult> r = sim::Simulate(o);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  return r.ok() ? std::move(r->dataset) : io::Dataset{};
}

// Models trained on a short simulated corridor, the paper's training environment. Memoised, since
// several tests of one binary train the same models.
inline io::CalibrationSet CorridorCalibration(const std::vector<ModelSpec>& specs,
                                              double length_m = 80.0) {
  static std::map<std::string, io::CalibrationSet> cache;
  std::string key = std::to_string(length_m);
  for (const ModelSpec& s : specs)
    key += "/" + std::string(slam::SimilarityMeasureName(s.measure)) + std::to_string(s.theta_d_m);
  if (const auto it = cache.find(key); it != cache.end()) return it->second;
  CalibrateOptions options;
  options.training_dataset = "simulated corridor";
  StatusOr<io::CalibrationSet> set =
      CalibrateDataset(Simulated("corridor", 1, length_m), specs, options);
  EXPECT_TRUE(set.ok()) << set.status().ToString();
  if (!set.ok()) return io::CalibrationSet{};
  return cache.emplace(key, std::move(set).value()).first->second;
}

}  // namespace tagfleet::method::testing

#endif  // TAGFLEET_METHOD_METHOD_TEST_UTIL_H_
