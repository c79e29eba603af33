#include "safevln/core/ticks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace safevln {

std::vector<double> NiceTicks(double lo, double hi, int target) {
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / std::max(1, target);
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  double step = decade;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * decade >= raw) {
      step = m * decade;
      break;
    }
  }
  std::vector<double> ticks;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step) {
    ticks.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  }
  return ticks;
}

std::vector<double> DecadeTicks(double lo, double hi) {
  constexpr double kTol = 4.3e-4;  // log10(1.001): within 0.1% of a power of ten
  const int e0 = static_cast<int>(std::floor(std::log10(lo) + kTol));
  const int e1 = static_cast<int>(std::ceil(std::log10(hi) - kTol));
  std::vector<double> ticks;
  for (int e = e0; e <= std::max(e0, e1); ++e) ticks.push_back(std::pow(10.0, e));
  return ticks;
}

std::string TickLabel(double v, bool log) {
  char buf[32];
  if (log) {
    std::snprintf(buf, sizeof(buf), "1e%d", static_cast<int>(std::lround(std::log10(v))));
  } else {
    std::snprintf(buf, sizeof(buf), "%.3g", v);
  }
  return buf;
}

ScaleBar ChooseScaleBar(double metres_per_pixel, double target_px) {
  const double target_m = target_px * metres_per_pixel;
  double best = 1;
  for (int e = -3; e <= 4; ++e) {
    for (double m : {1.0, 2.0, 5.0}) {
      const double v = m * std::pow(10.0, e);
      if (std::abs(std::log(v / target_m)) < std::abs(std::log(best / target_m))) best = v;
    }
  }
  return {best, best / metres_per_pixel};
}

}  // namespace safevln
