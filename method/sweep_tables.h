#ifndef TAGFLEET_METHOD_SWEEP_TABLES_H_
#define TAGFLEET_METHOD_SWEEP_TABLES_H_

#include <string>
#include <vector>

#include "method/sweep_figures.h"
#include "method/sweep_summary.h"

namespace tagfleet::method {

// Markdown tables of a sweep, written beside the CSV files (tables.md) so that a report can
// quote them as produced.

// Per (measure, ϑ_D) the best ϑ_S, relaxation and loss on `scenario`: mean and std of the error,
// worst seed, constraints, constraint error.
std::string FormatBestTable(const std::vector<SummaryRow>& summary, const std::string& scenario);

enum class TableValue { kErrorMeanStd, kConstraints, kConstraintError };

// One row per (measure, ϑ_D) of the slice, one column per ϑ_S: the numbers behind Figs. 3-5.
std::string FormatThresholdTable(const std::vector<SummaryRow>& summary, const FigureSlice& slice,
                                 TableValue value);

// Per relaxation (and loss) the best configuration on `scenario`.
std::string FormatRelaxationTable(const std::vector<SummaryRow>& summary,
                                  const std::string& scenario);

// Per (measure, ϑ_D, relaxation, loss) on `scenario`: the automatic ϑ_S beside the best fixed
// one (the lowest mean error of the grid), each with mean, std and worst seed; empty if the
// sweep ran no automatic threshold.
std::string FormatAutomaticTable(const std::vector<SummaryRow>& summary,
                                 const std::string& scenario);

}  // namespace tagfleet::method

#endif  // TAGFLEET_METHOD_SWEEP_TABLES_H_
