#pragma once
// The SPH smoothing-kernel family (paper §3.2). A kernel is an object that owns its smoothing
// length h; every kernel here has compact support 2h and is normalised so that ∫ W dA = 1 in 2D.
//
// Two ways in: the virtual interface below (tests, diagnostics, anything generic), and the
// non-virtual inline members `w(r)` and `gradFactor(r)` of each concrete, final kernel, which the
// neighbour loop is instantiated on once per kernel (see KernelRegistry.hpp), so the inner loop
// has no virtual call.
//
//   ∇_i W(r_ij) = gradFactor(r) · (x_i − x_j),   gradFactor(r) = (dW/dr) / r  (≤ 0)
#include <string>

namespace sphdem::fluid {

class Kernel {
 public:
  virtual ~Kernel() = default;
  /// Registry name ("wendland", "cubic_spline").
  virtual std::string name() const = 0;
  /// Smoothing length h [m].
  virtual double h() const = 0;
  /// Support radius (W = 0 for r >= support()) [m]; 2h for every kernel here.
  virtual double support() const = 0;
  /// W(r) [1/m^2].
  virtual double value(double r) const = 0;
  /// dW/dr [1/m^3].
  virtual double derivative(double r) const = 0;
  /// (dW/dr)/r [1/m^4], finite at r = 0.
  virtual double gradientFactor(double r) const = 0;
};

}  // namespace sphdem::fluid
