#include "solid_dem/geometry/HexPacking.hpp"

#include <cmath>

namespace sphdem::solid {

int HexPacking::rowsFor(double height, double r) {
  const double spare = (height - 2.0 * r) / (std::sqrt(3.0) * r);
  return spare < -0.01 ? 0 : 1 + static_cast<int>(std::floor(spare + 0.01));
}

int HexPacking::columnsFor(double width, double r, double shift) {
  const double spare = (width - 2.0 * r - shift) / (2.0 * r);
  return spare < -0.01 ? 0 : 1 + static_cast<int>(std::floor(spare + 0.01));
}

std::vector<HexPacking::Point> HexPacking::rectangle(std::array<double, 2> origin,
                                                     std::array<double, 2> size, double r) {
  std::vector<Point> out;
  const int rows = rowsFor(size[1], r);
  for (int j = 0; j < rows; ++j) {
    const double shift = (j % 2) ? r : 0.0;
    const int cols = columnsFor(size[0], r, shift);
    const double y = origin[1] + r + j * std::sqrt(3.0) * r;
    for (int i = 0; i < cols; ++i) out.push_back({origin[0] + r + shift + 2.0 * r * i, y, j, i});
  }
  return out;
}

}  // namespace sphdem::solid
