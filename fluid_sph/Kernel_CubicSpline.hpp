#pragma once
// Cubic B-spline kernel (Monaghan & Lattanzio 1985), paper Eq. (38):
//   W(r, h) = C_h [(2 − q)³ − 4(1 − q)³]   for 0 ≤ q < 1,
//           = C_h (2 − q)³                 for 1 ≤ q < 2,   0 for q ≥ 2,   q = r/h.
// Normalisation in 2D: ∫ W dA = 2π h² C_h · 7/5 = 1 gives C_h = 5 / (14 π h²)
// (the usual 10/(7π h²) · 1/4). The paper prints 15/(14π h²), which integrates to 3, not 1;
// the normalisation test (tests/unit/fluid/KernelTest.cpp) holds this constant to ∫W = 1.
// Derivative: (dW/dr)/r = C_h (9q − 12) / h²            for q < 1,
//                       = −3 C_h (2 − q)² / (h² q)       for 1 ≤ q < 2.
#include <numbers>

#include "fluid_sph/Kernel.hpp"

namespace sphdem::fluid {

class Kernel_CubicSpline final : public Kernel {
 public:
  explicit Kernel_CubicSpline(double h)
      : h_(h), invH_(1.0 / h), c_(5.0 / (14.0 * std::numbers::pi * h * h)),
        g_(c_ / (h * h)) {}

  // Branch-free (both pieces computed, then selected) so that the neighbour loops vectorise.
  double w(double r) const {
    const double q = r * invH_;
    const double a = 2.0 - q, b = 1.0 - q;
    const double outer = c_ * a * a * a;
    const double inner = c_ * (a * a * a - 4.0 * b * b * b);
    return q >= 2.0 ? 0.0 : (q >= 1.0 ? outer : inner);
  }
  /// W(r) without the support test (see Kernel_Wendland::wInside).
  double wInside(double r) const {
    const double q = r * invH_;
    const double a = 2.0 - q, b = 1.0 - q;
    return q >= 1.0 ? c_ * a * a * a : c_ * (a * a * a - 4.0 * b * b * b);
  }
  double gradFactor(double r) const {
    const double q = r * invH_;
    const double a = 2.0 - q;
    const double inner = g_ * (9.0 * q - 12.0);
    const double outer = -3.0 * g_ * a * a / q;  // not selected at q = 0
    return q >= 2.0 ? 0.0 : (q < 1.0 ? inner : outer);
  }

  std::string name() const override { return "cubic_spline"; }
  double h() const override { return h_; }
  double support() const override { return 2.0 * h_; }
  double value(double r) const override { return w(r); }
  double derivative(double r) const override { return gradFactor(r) * r; }
  double gradientFactor(double r) const override { return gradFactor(r); }

 private:
  double h_, invH_, c_, g_;
};

}  // namespace sphdem::fluid
