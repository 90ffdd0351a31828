#pragma once
// The 2-norm of a block without overflow or underflow: |v| = m sqrt(sum (v_i/m)^2), m = max|v_i|.
// A plain sum of squares overflows to inf from |v_i| ~ 1e154, and inf <= rel * inf would pass
// a relative convergence test on a diverged iteration. A non-finite value gives a non-finite
// norm (inf, or NaN for NaN).
#include <algorithm>
#include <cmath>
#include <span>

namespace sphdem::coupling::acceleration {

inline double norm2(std::span<const double> v) {
  double m = 0.0;
  for (double x : v) {
    if (!std::isfinite(x)) return std::abs(x);
    m = std::max(m, std::abs(x));
  }
  if (m == 0.0) return 0.0;
  double sum = 0.0;
  for (double x : v) sum += (x / m) * (x / m);
  return m * std::sqrt(sum);
}

}  // namespace sphdem::coupling::acceleration
