#ifndef TAGFLEET_METHOD_PROGRESS_BAR_H_
#define TAGFLEET_METHOD_PROGRESS_BAR_H_

#include <chrono>
#include <cstddef>
#include <cstdio>
#include <string>

namespace tagfleet::method {

// "[#########...........]  45% 583/1296 runs, 1:02 elapsed, ~1:16 left".
std::string FormatProgressBar(size_t done, size_t total, double elapsed_s, const std::string& unit,
                              int width = 30);

// Progress of a long run on a stream (stderr): redrawn in place at most five times a second on a
// terminal; elsewhere (logs, pipes) one line per ten percent, so that logs stay short.
class ProgressBar {
 public:
  ProgressBar(std::FILE* out, std::string unit);
  void Update(size_t done, size_t total);
  // Draws the final state and ends the line.
  void Finish();

 private:
  std::FILE* out_;
  std::string unit_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
  double last_draw_s_ = -1.0;
  int last_decile_ = -1;
  size_t done_ = 0;
  size_t total_ = 0;
};

}  // namespace tagfleet::method

#endif  // TAGFLEET_METHOD_PROGRESS_BAR_H_
