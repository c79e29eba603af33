// The median of a sample (the mean of the two middle values for an even count; 0 when empty).
#pragma once

#include <vector>

namespace safevln {

double Median(std::vector<double> values);

}  // namespace safevln
