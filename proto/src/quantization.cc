#include "planet/proto/quantization.h"

#include <algorithm>
#include <cmath>

namespace planet::proto {

double PositionStep(int leaf_level) { return std::ldexp(1.0, -(leaf_level + 8)); }

int QuantizationBits(double extent, double step) {
  if (!(extent > 0) || !(step > 0)) return 1;
  return std::max(1, static_cast<int>(std::ceil(std::log2(extent / step + 1.0))));
}

}  // namespace planet::proto
