#ifndef TAGFLEET_IO_TAG_TRUTH_AT_H_
#define TAGFLEET_IO_TAG_TRUTH_AT_H_

#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "io/dataset.h"
#include "slam/core/epc.h"

namespace tagfleet::io {

// Replays tag_changes.csv over tags.csv one change at a time and says why a change does not fit
// the ones before it: time going backwards, a tag that moves or goes missing while it is not
// there, a tag that appears while it is. The reader and ValidateDataset share it, so the writer
// never writes a file the reader refuses.
class TagChangeChecker {
 public:
  struct Problem {
    std::string field;  // the tag_changes.csv column at fault
    std::string message;
  };

  explicit TagChangeChecker(const std::vector<TagTruth>& initial);

  // Applies `change` and returns nothing if it may follow the changes applied so far; otherwise
  // the problem, and the state is left as it was.
  std::optional<Problem> Apply(const TagChangeTruth& change);

 private:
  struct State {
    bool present = true;
    double since_s = 0.0;  // stamp of its last change
    bool in_tags_file = true;
  };
  std::unordered_map<slam::Epc, State, slam::EpcHash> tags_;
  std::optional<double> last_stamp_s_;
};

// The tags present at time t_s and where each is then: those of tag_truth (in its order), then
// appeared ones (in order of first appearance), each at its latest position. A change stamped
// t_s has taken effect at t_s. The dataset's changes must be valid (ReadDataset, ValidateDataset).
std::vector<TagTruth> TagTruthAt(const Dataset& dataset, double t_s);

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_TAG_TRUTH_AT_H_
