// Order statistics of a sample, shared by odometry, perception, the flight loop and the CLI.
#pragma once

#include <vector>

namespace thicket::core {

// Nearest-rank quantile: the value of rank round(q (n - 1)) (halves up) among the n sorted
// values, q clamped to [0, 1]; 0 when there are no values. quantile(v, 0.5) is the upper of
// the two middle values for an even n.
double quantile(std::vector<double> values, double q);

// The middle value, or the mean of the two middle values for an even count; 0 for none.
double median(std::vector<double> values);

}  // namespace thicket::core
