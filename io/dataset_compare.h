#ifndef TAGFLEET_IO_DATASET_COMPARE_H_
#define TAGFLEET_IO_DATASET_COMPARE_H_

#include <string>

#include "io/dataset.h"

namespace tagfleet::io {

// The first difference in content between two datasets, or an empty string if they hold the
// same data. Tag indices are compared through their EPCs and antennas through their names, so
// datasets with differently ordered dictionaries or antenna lists compare equal; records are
// compared per robot in stamp order, numbers exactly.
std::string DatasetDifference(const Dataset& a, const Dataset& b);

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_DATASET_COMPARE_H_
