#include "method/progress_bar.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace tagfleet::method {
namespace {

std::string Clock(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  return s >= 3600 ? fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
                   : fmt::format("{}:{:02}", s / 60, s % 60);
}

}  // namespace

std::string FormatProgressBar(size_t done, size_t total, double elapsed_s, const std::string& unit,
                              int width) {
  const double fraction =
      total == 0 ? 1.0
                 : std::clamp(static_cast<double>(done) / static_cast<double>(total), 0.0, 1.0);
  const int filled = static_cast<int>(std::floor(fraction * width));
  std::string s = "[" + std::string(filled, '#') + std::string(width - filled, '.') + "]";
  s += fmt::format(" {:3.0f}% {}/{} {}, {} elapsed", 100.0 * fraction, done, total, unit,
                   Clock(elapsed_s));
  if (done > 0 && done < total) s += ", ~" + Clock(elapsed_s / fraction - elapsed_s) + " left";
  return s;
}

ProgressBar::ProgressBar(std::FILE* out, std::string unit)
    : out_(out),
      unit_(std::move(unit)),
      terminal_(isatty(fileno(out)) == 1),
      start_(std::chrono::steady_clock::now()) {}

void ProgressBar::Update(size_t done, size_t total) {
  done_ = done;
  total_ = total;
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (terminal_) {
    if (t - last_draw_s_ < 0.2 && done < total) return;
    last_draw_s_ = t;
    std::fprintf(out_, "\r%s", FormatProgressBar(done, total, t, unit_).c_str());
  } else {
    const int decile = total == 0 ? 10 : static_cast<int>(10 * done / total);
    if (decile == last_decile_) return;
    last_decile_ = decile;
    std::fprintf(out_, "%s\n", FormatProgressBar(done, total, t, unit_).c_str());
  }
  std::fflush(out_);
}

void ProgressBar::Finish() {
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (terminal_) {
    std::fprintf(out_, "\r%s\n", FormatProgressBar(done_, total_, t, unit_).c_str());
  } else if (last_decile_ != 10) {
    std::fprintf(out_, "%s\n", FormatProgressBar(done_, total_, t, unit_).c_str());
  }
  std::fflush(out_);
}

}  // namespace tagfleet::method
