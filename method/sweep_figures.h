#ifndef TAGFLEET_METHOD_SWEEP_FIGURES_H_
#define TAGFLEET_METHOD_SWEEP_FIGURES_H_

#include <string>
#include <vector>

#include "method/sweep_summary.h"
#include "slam/graph/optimizer.h"

namespace tagfleet::method {

// Which slice of the summary a figure shows: the paper's figures vary measure, ϑ_D and ϑ_S only.
struct FigureSlice {
  std::string scenario;
  double relaxation = 4.0;
  slam::RobustLoss loss;
  // ϑ_D values drawn; the paper's Figs. 3 and 4 show 1 and 3 m ("2.0 ... between the other ones").
  std::vector<double> theta_d_m = {1.0, 3.0};
};

// Fig. 3: mean residual error and its standard deviation over seeds vs ϑ_S, one line per measure
// and ϑ_D, with the mean odometry error for reference.
std::string RenderErrorFigure(const std::vector<SummaryRow>& summary, const FigureSlice& slice);
// Fig. 4: mean number of loop-closure constraints vs ϑ_S.
std::string RenderConstraintCountFigure(const std::vector<SummaryRow>& summary,
                                        const FigureSlice& slice);
// Fig. 5: mean true distance between linked nodes vs ϑ_S (the paper shows ϑ_D = 2 m only).
std::string RenderConstraintErrorFigure(const std::vector<SummaryRow>& summary,
                                        const FigureSlice& slice);

}  // namespace tagfleet::method

#endif  // TAGFLEET_METHOD_SWEEP_FIGURES_H_
