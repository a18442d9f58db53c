#ifndef TAGFLEET_IO_SVG_PALETTE_H_
#define TAGFLEET_IO_SVG_PALETTE_H_

#include <array>
#include <cstddef>
#include <string>

namespace tagfleet::io {

// Colours for robots and chart series: the Okabe-Ito set, distinguishable with the common
// colour-vision deficiencies, without its yellow (too faint on white). Index wraps around.
inline const std::string& PaletteColor(size_t index) {
  static const std::array<std::string, 7> kColors = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                                     "#E69F00", "#56B4E9", "#000000"};
  return kColors[index % kColors.size()];
}

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_SVG_PALETTE_H_
