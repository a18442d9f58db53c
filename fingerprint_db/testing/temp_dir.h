#ifndef TAGFLEET_FINGERPRINT_DB_TESTING_TEMP_DIR_H_
#define TAGFLEET_FINGERPRINT_DB_TESTING_TEMP_DIR_H_

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace tagfleet::db::testing {

// A fresh directory under `base`, or $TMPDIR (or /tmp) if base is empty, removed with everything
// in it on destruction.
class TempDir {
 public:
  explicit TempDir(std::string base = "") {
    if (base.empty()) {
      const char* env = std::getenv("TMPDIR");
      base = env && *env ? env : "/tmp";
    }
    std::string pattern = base + "/tagfleet_db_XXXXXX";
    path_ = ::mkdtemp(pattern.data()) ? pattern : std::string();
  }
  ~TempDir() {
    std::error_code ec;
    if (!path_.empty()) std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::string& path() const { return path_; }
  std::string Sub(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

}  // namespace tagfleet::db::testing

#endif  // TAGFLEET_FINGERPRINT_DB_TESTING_TEMP_DIR_H_
