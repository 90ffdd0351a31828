#pragma once
// The kernels of paper Eqs. (38)-(39) written out again, independently of Kernel_*.hpp, for
// the tests that evaluate a pair law or a kernel sum by hand.
#include <cmath>
#include <numbers>
#include <string>

namespace sphdem::fluid::test {

struct KernelByHand {
  std::string name;
  double h;
  /// W(r) [1/m²].
  double w(double r) const {
    const double q = r / h;
    if (q >= 2) return 0.0;
    if (name == "wendland")  // Eq. (39): 7/(64π h²) (2 − q)⁴ (1 + 2q)
      return 7.0 / (64.0 * std::numbers::pi * h * h) * std::pow(2 - q, 4) * (1 + 2 * q);
    const double c = 5.0 / (14.0 * std::numbers::pi * h * h);  // Eq. (38), normalised
    return q >= 1 ? c * std::pow(2 - q, 3) : c * (std::pow(2 - q, 3) - 4 * std::pow(1 - q, 3));
  }
  /// (dW/dr)/r [1/m⁴], from dW/dq.
  double f(double r) const {
    const double q = r / h;
    if (q >= 2) return 0.0;
    double dwdq;
    if (name == "wendland")  // d/dq (2 − q)⁴(1 + 2q) = −10 q (2 − q)³
      dwdq = 7.0 / (64.0 * std::numbers::pi * h * h) * (-10.0 * q * std::pow(2 - q, 3));
    else {
      const double c = 5.0 / (14.0 * std::numbers::pi * h * h);
      dwdq = q >= 1 ? -3 * c * std::pow(2 - q, 2)
                    : c * (-3 * std::pow(2 - q, 2) + 12 * std::pow(1 - q, 2));
    }
    return dwdq / (h * r);  // dW/dr = dW/dq / h
  }
};

}  // namespace sphdem::fluid::test
