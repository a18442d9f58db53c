#ifndef TAGFLEET_METHOD_CALIBRATION_FIGURE_H_
#define TAGFLEET_METHOD_CALIBRATION_FIGURE_H_

#include <string>

#include "io/calibration_file.h"

namespace tagfleet::method {

// The example the paper reads off Fig. 1 (right; S_seq, ϑ_D = 3 m): two sequences of similarity
// 0.9 lie 0.14 m and 0.15 rad apart (standard deviations).
inline constexpr double kPaperExampleSimilarity = 0.9;
inline constexpr double kPaperExampleSigmaM = 0.14;
inline constexpr double kPaperExampleSigmaRad = 0.15;

// Fig. 1 (right) for one model: σ of distance and of angle per similarity bin (plotted at the bin
// centre; unusable bins left out, merged bins drawn with the pooled pairs they use), with the
// paper's example marked at the centre of its bin.
std::string RenderCalibrationFigure(const io::CalibrationModel& model);

}  // namespace tagfleet::method

#endif  // TAGFLEET_METHOD_CALIBRATION_FIGURE_H_
