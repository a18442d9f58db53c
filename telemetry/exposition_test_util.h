#ifndef TAGFLEET_TELEMETRY_EXPOSITION_TEST_UTIL_H_
#define TAGFLEET_TELEMETRY_EXPOSITION_TEST_UTIL_H_

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace tagfleet::telemetry::testing {

struct ParsedSample {
  std::string name;                           // with _bucket/_sum/_count
  std::map<std::string, std::string> labels;  // unescaped
  double value = 0.0;
};

struct ParsedExposition {
  std::map<std::string, std::string> type;  // family -> counter|gauge|histogram
  std::map<std::string, std::string> help;
  std::vector<ParsedSample> samples;
  std::vector<std::string> family_order;
};

// A strict reader of the text format 0.0.4 as the nodes write it: every line a # HELP, a # TYPE or
// a sample; HELP and TYPE once per family, before its samples; each sample of a declared family
// (a histogram's with _bucket, _sum or _count). Failures are test failures.
inline ParsedExposition ParseExposition(const std::string& text) {
  ParsedExposition p;
  static const std::regex help_re(R"(^# HELP ([a-zA-Z_:][a-zA-Z0-9_:]*) (.*)$)");
  static const std::regex type_re(
      R"(^# TYPE ([a-zA-Z_:][a-zA-Z0-9_:]*) (counter|gauge|histogram|summary|untyped)$)");
  static const std::regex sample_re(
      R"(^([a-zA-Z_:][a-zA-Z0-9_:]*)(\{((?:[a-zA-Z_][a-zA-Z0-9_]*="(?:[^"\\]|\\.)*",?)*)\})? (\S+)$)");
  static const std::regex label_re(R"re(([a-zA-Z_][a-zA-Z0-9_]*)="((?:[^"\\]|\\.)*)")re");
  EXPECT_TRUE(text.empty() || text.back() == '\n') << "the last line ends with a newline";
  size_t start = 0;
  std::string current;
  std::set<std::string> sampled;
  while (start < text.size()) {
    const size_t end = text.find('\n', start);
    const std::string line = text.substr(start, end - start);
    start = end == std::string::npos ? text.size() : end + 1;
    std::smatch m;
    if (std::regex_match(line, m, help_re)) {
      EXPECT_TRUE(p.help.emplace(m[1], m[2]).second) << "HELP twice: " << line;
      EXPECT_EQ(sampled.count(m[1]), 0u) << "HELP after samples: " << line;
      if (current != m[1].str()) p.family_order.push_back(m[1]);
      current = m[1];
    } else if (std::regex_match(line, m, type_re)) {
      EXPECT_TRUE(p.type.emplace(m[1], m[2]).second) << "TYPE twice: " << line;
      EXPECT_EQ(sampled.count(m[1]), 0u) << "TYPE after samples: " << line;
      if (current != m[1].str()) p.family_order.push_back(m[1]);
      current = m[1];
    } else if (std::regex_match(line, m, sample_re)) {
      ParsedSample s;
      s.name = m[1];
      const std::string labels = m[3];
      for (auto it = std::sregex_iterator(labels.begin(), labels.end(), label_re);
           it != std::sregex_iterator(); ++it) {
        std::string v;
        const std::string raw = (*it)[2];
        for (size_t i = 0; i < raw.size(); ++i) {
          if (raw[i] == '\\' && i + 1 < raw.size()) {
            ++i;
            v += raw[i] == 'n' ? '\n' : raw[i];
          } else {
            v += raw[i];
          }
        }
        s.labels[(*it)[1]] = v;
      }
      const std::string value = m[4];
      if (value == "+Inf") {
        s.value = HUGE_VAL;
      } else {
        size_t used = 0;
        s.value = std::stod(value, &used);
        EXPECT_EQ(used, value.size()) << line;
      }
      std::string family = s.name;
      if (!p.type.count(family)) {
        for (const char* suffix : {"_bucket", "_sum", "_count"}) {
          const std::string suf(suffix);
          if (family.size() > suf.size() &&
              family.compare(family.size() - suf.size(), suf.size(), suf) == 0 &&
              p.type.count(family.substr(0, family.size() - suf.size())) &&
              p.type[family.substr(0, family.size() - suf.size())] == "histogram") {
            family = family.substr(0, family.size() - suf.size());
            break;
          }
        }
      }
      EXPECT_TRUE(p.type.count(family)) << "sample of an undeclared family: " << line;
      EXPECT_EQ(family, current) << "sample outside its family's block: " << line;
      sampled.insert(family);
      p.samples.push_back(std::move(s));
    } else {
      ADD_FAILURE() << "not a line of the text format: \"" << line << "\"";
    }
  }
  for (const auto& [family, type] : p.type) EXPECT_TRUE(p.help.count(family)) << family;
  return p;
}

inline const ParsedSample* FindSample(const ParsedExposition& p, const std::string& name,
                                      const std::map<std::string, std::string>& labels = {}) {
  for (const ParsedSample& s : p.samples) {
    if (s.name != name) continue;
    bool match = true;
    for (const auto& [k, v] : labels) {
      const auto it = s.labels.find(k);
      match = match && it != s.labels.end() && it->second == v;
    }
    if (match) return &s;
  }
  return nullptr;
}

}  // namespace tagfleet::telemetry::testing

#endif  // TAGFLEET_TELEMETRY_EXPOSITION_TEST_UTIL_H_
