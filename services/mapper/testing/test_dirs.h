#ifndef TAGFLEET_SERVICES_MAPPER_TESTING_TEST_DIRS_H_
#define TAGFLEET_SERVICES_MAPPER_TESTING_TEST_DIRS_H_

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <string>

#include "io/calibration_file.h"
#include "services/mapper/mapper_options.h"
#include "services/mapper/testing/synthetic_fleet.h"

namespace tagfleet::mapper::testing {

// A fresh directory under the system temp dir, removed on destruction.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("tagfleet-" + tag + "-" + std::to_string(getpid()) + "-" +
             std::to_string(counter.fetch_add(1)));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// Writes SyntheticCalibration() to dir/synthetic.tfcal and returns the path.
inline std::string WriteSyntheticCalibration(const std::filesystem::path& dir) {
  const std::filesystem::path path = dir / "synthetic.tfcal";
  const Status s = io::WriteCalibrationFile(SyntheticCalibration(), path);
  if (!s.ok()) return "";
  return path.string();
}

}  // namespace tagfleet::mapper::testing

#endif  // TAGFLEET_SERVICES_MAPPER_TESTING_TEST_DIRS_H_
