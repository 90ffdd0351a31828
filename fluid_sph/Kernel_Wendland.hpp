#pragma once
// Wendland C2 kernel (Wendland 1995), paper Eq. (39):
//   W(r, h) = C_h (2 − q)^4 (1 + 2q)   for 0 ≤ q ≤ 2,   0 for q > 2,   q = r/h,
//   C_h = 7 / (64 π h²) in 2D.
// Derivative, used by the neighbour loop without a division by r:
//   dW/dr = −10 C_h q (2 − q)³ / h,   (dW/dr)/r = −10 C_h (2 − q)³ / h².
#include <numbers>

#include "fluid_sph/Kernel.hpp"

namespace sphdem::fluid {

class Kernel_Wendland final : public Kernel {
 public:
  explicit Kernel_Wendland(double h)
      : h_(h), invH_(1.0 / h), c_(7.0 / (64.0 * std::numbers::pi * h * h)),
        g_(-10.0 * c_ / (h * h)) {}

  // Branch-free (value computed, then selected) so that the neighbour loops vectorise.
  /// W(r); r >= 0.
  double w(double r) const {
    const double q = r * invH_;
    const double a = 2.0 - q, a2 = a * a;
    const double v = c_ * a2 * a2 * (1.0 + 2.0 * q);
    return q >= 2.0 ? 0.0 : v;
  }
  /// W(r) without the support test, for r within the support (r < 2h); a caller whose term
  /// is also multiplied by gradFactor(r) (0 beyond the support) gets exactly 0 there anyway.
  double wInside(double r) const {
    const double q = r * invH_;
    const double a = 2.0 - q, a2 = a * a;
    return c_ * a2 * a2 * (1.0 + 2.0 * q);
  }
  /// (dW/dr)/r.
  double gradFactor(double r) const {
    const double q = r * invH_;
    const double a = 2.0 - q;
    const double v = g_ * a * a * a;
    return q >= 2.0 ? 0.0 : v;
  }

  std::string name() const override { return "wendland"; }
  double h() const override { return h_; }
  double support() const override { return 2.0 * h_; }
  double value(double r) const override { return w(r); }
  double derivative(double r) const override { return gradFactor(r) * r; }
  double gradientFactor(double r) const override { return gradFactor(r); }

 private:
  double h_, invH_, c_, g_;
};

}  // namespace sphdem::fluid
