#include "telemetry/metrics_reference.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "transport/status_counters.h"

namespace tagfleet::telemetry {
namespace {

std::string DocPath() { return std::string(TAGFLEET_SOURCE_DIR) + "/docs/metrics.md"; }

// docs/metrics.md lists every metric family from the tables themselves: this fails when a counter
// or histogram is added, renamed or re-described without the page. To bring the page up to date:
//   TAGFLEET_UPDATE_METRICS_DOC=1 build/bin/tagfleet_telemetry_test
//   --gtest_filter='MetricsReference*'
TEST(MetricsReferenceTest, DocsMetricsMdListsEveryMetricAsTheTablesDefineIt) {
  std::ifstream in(DocPath());
  ASSERT_TRUE(in) << DocPath();
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string doc = buffer.str();
  const size_t begin = doc.find(kReferenceBegin);
  const size_t end = doc.find(kReferenceEnd);
  ASSERT_NE(begin, std::string::npos) << "no " << kReferenceBegin << " in " << DocPath();
  ASSERT_NE(end, std::string::npos) << "no " << kReferenceEnd << " in " << DocPath();
  ASSERT_LT(begin, end);
  const size_t from = begin + kReferenceBegin.size();
  const std::string current = doc.substr(from, end - from);
  const std::string expected = MetricsReferenceMarkdown() + "\n";
  if (current != expected && std::getenv("TAGFLEET_UPDATE_METRICS_DOC") != nullptr) {
    std::ofstream out(DocPath());
    out << doc.substr(0, from) << expected << doc.substr(end);
    ASSERT_TRUE(out.good());
    GTEST_SKIP() << "rewrote " << DocPath();
  }
  EXPECT_EQ(current, expected) << "docs/metrics.md is out of date; regenerate it with "
                                  "TAGFLEET_UPDATE_METRICS_DOC=1 build/bin/tagfleet_telemetry_test";
}

TEST(MetricsReferenceTest, NamesEveryCounterOfEveryNodeKind) {
  const std::string md = MetricsReferenceMarkdown();
  for (transport::NodeKind kind : transport::CountingNodeKinds()) {
    for (const transport::CounterSpec& c : transport::CountersOf(kind))
      EXPECT_NE(md.find("`tagfleet_" + std::string(c.name) + "`"), std::string::npos) << c.name;
  }
  EXPECT_NE(md.find("`tagfleet_detection_seconds` | histogram"), std::string::npos);
  EXPECT_NE(md.find("`tagfleet_held_now` | gauge"), std::string::npos);
  EXPECT_NE(md.find("`tagfleet_inquiries_received` | counter"), std::string::npos);
}

}  // namespace
}  // namespace tagfleet::telemetry
