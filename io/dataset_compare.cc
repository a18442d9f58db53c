#include "io/dataset_compare.h"

#include <algorithm>
#include <map>
#include <utility>

#include "io/number_format.h"
#include "io/robot_order.h"

namespace tagfleet::io {
namespace {

using EpcCounts = std::vector<std::pair<slam::Epc, uint64_t>>;

std::string Where(const std::string& file, size_t index, const std::string& robot, double t) {
  return file + " record " + std::to_string(index) + " (robot \"" + robot + "\", t " +
         FormatDouble(t) + ")";
}

std::string ComparePoses(const std::string& file, std::vector<slam::StampedPose> a,
                         std::vector<slam::StampedPose> b, const std::vector<std::string>& robots) {
  SortByRobotThenStamp(a, robots);
  SortByRobotThenStamp(b, robots);
  if (a.size() != b.size()) {
    return file + ": " + std::to_string(a.size()) + " vs " + std::to_string(b.size()) + " poses";
  }
  for (size_t i = 0; i < a.size(); ++i) {
    const auto& p = a[i];
    const auto& q = b[i];
    if (p.robot != q.robot || p.stamp_s != q.stamp_s || p.pose.x_m != q.pose.x_m ||
        p.pose.y_m != q.pose.y_m || p.pose.theta_rad != q.pose.theta_rad) {
      return Where(file, i, p.robot, p.stamp_s) + " differs from robot \"" + q.robot + "\" t " +
             FormatDouble(q.stamp_s);
    }
  }
  return {};
}

// antenna name -> (EPC, count) sorted, repeated tags summed, zeros dropped.
std::map<std::string, EpcCounts> ByName(const Dataset& d, const slam::Fingerprint& f) {
  std::map<std::string, EpcCounts> out;
  for (size_t a = 0; a < d.antenna_names.size(); ++a) {
    EpcCounts& list = out[d.antenna_names[a]];
    if (a >= f.antennas.size()) continue;
    std::map<slam::Epc, uint64_t> summed;
    for (const auto& c : f.antennas[a]) {
      if (c.count > 0 && c.tag < d.tags.size()) summed[d.tags.epc(c.tag)] += c.count;
    }
    list.assign(summed.begin(), summed.end());
  }
  return out;
}

std::string CompareInquiries(const Dataset& da, const Dataset& db,
                             const std::vector<std::string>& robots) {
  std::vector<slam::Inquiry> a = da.inquiries;
  std::vector<slam::Inquiry> b = db.inquiries;
  SortByRobotThenStamp(a, robots);
  SortByRobotThenStamp(b, robots);
  if (a.size() != b.size()) {
    return std::string(kRfidFile) + ": " + std::to_string(a.size()) + " vs " +
           std::to_string(b.size()) + " inquiries";
  }
  for (size_t i = 0; i < a.size(); ++i) {
    const std::string where = Where(kRfidFile, i, a[i].robot, a[i].stamp_s);
    if (a[i].robot != b[i].robot || a[i].stamp_s != b[i].stamp_s) {
      return where + " differs from robot \"" + b[i].robot + "\" t " + FormatDouble(b[i].stamp_s);
    }
    if (ByName(da, a[i].fingerprint) != ByName(db, b[i].fingerprint)) {
      return where + ": reads differ";
    }
  }
  return {};
}

}  // namespace

std::string DatasetDifference(const Dataset& a, const Dataset& b) {
  const std::vector<std::string> robots = a.Robots();
  if (robots != b.Robots()) return "robots differ";
  std::vector<std::string> names_a = a.antenna_names;
  std::vector<std::string> names_b = b.antenna_names;
  std::sort(names_a.begin(), names_a.end());
  std::sort(names_b.begin(), names_b.end());
  if (names_a != names_b) return "antenna names differ";
  std::string diff = ComparePoses(kOdometryFile, a.odometry, b.odometry, robots);
  if (!diff.empty()) return diff;
  diff = ComparePoses(kGroundTruthFile, a.ground_truth, b.ground_truth, robots);
  if (!diff.empty()) return diff;
  diff = CompareInquiries(a, b, robots);
  if (!diff.empty()) return diff;
  if (a.tag_truth != b.tag_truth) return std::string(kTagsFile) + ": tag positions differ";
  if (a.tag_changes.size() != b.tag_changes.size()) {
    return std::string(kTagChangesFile) + ": " + std::to_string(a.tag_changes.size()) + " vs " +
           std::to_string(b.tag_changes.size()) + " changes";
  }
  for (size_t i = 0; i < a.tag_changes.size(); ++i) {
    if (a.tag_changes[i] != b.tag_changes[i]) {
      return std::string(kTagChangesFile) + " record " + std::to_string(i) + " (t " +
             FormatDouble(a.tag_changes[i].stamp_s) + ", EPC " + a.tag_changes[i].epc.ToString() +
             ") differs";
    }
  }
  if (a.layout != b.layout) return std::string(kLayoutFile) + ": layout differs";
  if (a.antenna_mounts != b.antenna_mounts)
    return std::string(kAntennasFile) + ": antenna mounts differ";
  return {};
}

}  // namespace tagfleet::io
