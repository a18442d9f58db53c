#include "telemetry/prometheus_text.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>

namespace tagfleet::telemetry {
namespace {

bool IsNameChar(char c, bool first, bool colon) {
  if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_') return true;
  if (colon && c == ':') return true;
  return !first && c >= '0' && c <= '9';
}

bool IsValidName(std::string_view name, bool colon) {
  if (name.empty()) return false;
  for (size_t i = 0; i < name.size(); ++i)
    if (!IsNameChar(name[i], i == 0, colon)) return false;
  return true;
}

// HELP text escapes backslash and newline; label values also the double quote.
void AppendEscaped(std::string& out, std::string_view text, bool quote) {
  for (char c : text) {
    if (c == '\\') {
      out += "\\\\";
    } else if (c == '\n') {
      out += "\\n";
    } else if (quote && c == '"') {
      out += "\\\"";
    } else {
      out += c;
    }
  }
}

std::string FormatDouble(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "+Inf" : "-Inf";
  return fmt::format("{}", v);
}

}  // namespace

std::string_view MetricTypeName(MetricType type) {
  switch (type) {
    case MetricType::kCounter:
      return "counter";
    case MetricType::kGauge:
      return "gauge";
    case MetricType::kHistogram:
      return "histogram";
  }
  return "untyped";
}

bool IsValidMetricName(std::string_view name) { return IsValidName(name, /*colon=*/true); }

void ExpositionWriter::BeginFamily(std::string_view name, MetricType type, std::string_view help) {
  if (!IsValidMetricName(name) || !families_.emplace(name).second) std::abort();
  family_ = std::string(name);
  text_ += "# HELP ";
  text_ += name;
  text_ += ' ';
  AppendEscaped(text_, help, /*quote=*/false);
  text_ += "\n# TYPE ";
  text_ += name;
  text_ += ' ';
  text_ += MetricTypeName(type);
  text_ += '\n';
}

void ExpositionWriter::SampleText(std::string_view suffix, std::span<const Label> labels,
                                  std::string_view extra_label, std::string_view extra_value,
                                  std::string_view value) {
  if (family_.empty()) std::abort();
  text_ += family_;
  text_ += suffix;
  if (!labels.empty() || !extra_label.empty()) {
    text_ += '{';
    bool first = true;
    auto label = [&](std::string_view n, std::string_view v) {
      if (!IsValidName(n, /*colon=*/false)) std::abort();
      if (!first) text_ += ',';
      first = false;
      text_ += n;
      text_ += "=\"";
      AppendEscaped(text_, v, /*quote=*/true);
      text_ += '"';
    };
    for (const Label& l : labels) label(l.name, l.value);
    if (!extra_label.empty()) label(extra_label, extra_value);
    text_ += '}';
  }
  text_ += ' ';
  text_ += value;
  text_ += '\n';
}

void ExpositionWriter::Sample(std::string_view suffix, std::span<const Label> labels,
                              double value) {
  SampleText(suffix, labels, {}, {}, FormatDouble(value));
}

void ExpositionWriter::Sample(std::string_view suffix, std::span<const Label> labels,
                              uint64_t value) {
  SampleText(suffix, labels, {}, {}, std::to_string(value));
}

void ExpositionWriter::Scalar(std::string_view name, MetricType type, std::string_view help,
                              std::span<const Label> labels, uint64_t value) {
  BeginFamily(name, type, help);
  Sample("", labels, value);
}

void ExpositionWriter::Histogram(std::string_view name, std::string_view help,
                                 std::span<const Label> labels, const HistogramSnapshot& snapshot) {
  BeginFamily(name, MetricType::kHistogram, help);
  uint64_t cumulative = 0;
  for (size_t i = 0; i < snapshot.counts.size(); ++i) {
    cumulative += snapshot.counts[i];
    const std::string le = i < snapshot.upper_bounds_s.size()
                               ? FormatDouble(snapshot.upper_bounds_s[i])
                               : std::string("+Inf");
    SampleText("_bucket", labels, "le", le, std::to_string(cumulative));
  }
  Sample("_sum", labels, snapshot.sum_s);
  Sample("_count", labels, cumulative);
}

}  // namespace tagfleet::telemetry
