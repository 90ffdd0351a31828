#pragma once
// Constant under-relaxation of the fixed-point iteration:
//
//     x_{k+1} = x_k + omega r_k = (1 - omega) x_k + omega H(x_k),   r_k = H(x_k) - x_k,
//     0 < omega <= 1.
//
// For a linear map H(x) = A x + b the error obeys e_{k+1} = (I + omega (A - I)) e_k, so the
// iteration converges iff every eigenvalue lambda of A has |1 + omega (lambda - 1)| < 1, at the
// rate max |1 + omega (lambda - 1)|. omega = 1 is the plain fixed-point iteration. Nothing
// carries over between windows.
#include "acceleration/Acceleration.hpp"

namespace sphdem::coupling::acceleration {

class ConstantRelaxation final : public Acceleration {
 public:
  struct Params {
    double relaxation = 0.5;  ///< omega, in (0, 1]
  };

  /// Throws ConfigError naming `relaxation` when it is outside (0, 1].
  explicit ConstantRelaxation(Params p);

  std::string_view name() const override { return "constant"; }
  double relaxation() const { return p_.relaxation; }

 private:
  void doBeginWindow() override {}
  void doUpdate(std::span<const double> input, std::span<const double> output,
                std::span<double> next) override;
  void doEndWindow(std::span<const double>, std::span<const double>) override {}
  void doDiscardHistory() override {}

  Params p_;
};

}  // namespace sphdem::coupling::acceleration
