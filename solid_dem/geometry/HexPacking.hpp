#pragma once
// Hexagonal (triangular-lattice) packing of equal discs filling a rectangle: rows of touching
// discs (centre spacing 2r) whose heights step by √3 r, odd rows shifted by r (paper Fig. 3).
// A row or column is kept when it overshoots the rectangle by less than 1 % of r, so rounded
// dimensions such as the paper's h = 0.006196 m (= 2r + 6√3 r − 1.5e-7 m) give the intended
// 7 rows.
#include <array>
#include <vector>

namespace sphdem::solid {

struct HexPacking {
  struct Point {
    double x, y;
    int row, column;
  };
  /// Centres of the discs of radius `r` inside [origin, origin + size]. Bottom-left disc touches
  /// the bottom and left sides. Empty if the rectangle is smaller than one disc.
  static std::vector<Point> rectangle(std::array<double, 2> origin, std::array<double, 2> size,
                                      double r);
  /// Rows that fit in height h: 1 + floor((h − 2r)/(√3 r) + 0.01).
  static int rowsFor(double height, double r);
  /// Discs in a row of width w with the given shift (0 or r): 1 + floor((w − 2r − shift)/(2r) +
  /// 0.01).
  static int columnsFor(double width, double r, double shift);
};

}  // namespace sphdem::solid
