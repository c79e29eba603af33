// Round numbers for figure axes and scale bars.
#pragma once

#include <string>
#include <vector>

namespace safevln {

// Round tick values covering [lo, hi]: steps of 1, 2 or 5 x 10^k, about `target` of them.
std::vector<double> NiceTicks(double lo, double hi, int target = 5);
// The powers of ten from 10^floor(log10 lo) to 10^ceil(log10 hi) (lo, hi > 0; a value within
// 0.1% of a power counts as that power), e.g. 1e-6 ... 1e-2 for deltas 1e-6 ... 1e-2.
std::vector<double> DecadeTicks(double lo, double hi);
// "1e-4" for a power of ten (log axis), else "%.3g".
std::string TickLabel(double v, bool log);

// A scale bar of a round length (1, 2 or 5 x 10^k m) close to `target_px` long.
struct ScaleBar {
  double metres = 0;
  double pixels = 0;  // metres / metres_per_pixel
};
ScaleBar ChooseScaleBar(double metres_per_pixel, double target_px);

}  // namespace safevln
