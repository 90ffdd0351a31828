#include "acceleration/Aitken_Kuttler2008.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "acceleration/ParameterCheck.hpp"

namespace sphdem::coupling::acceleration {

Aitken_Kuttler2008::Aitken_Kuttler2008(Params p)
    : p_(p), scaling_(p.scaling), omega_(p.relaxation) {
  requireOpenClosed(name(), "relaxation", p_.relaxation, 0.0, 1.0);
  requireAbove(name(), "min_relaxation", p_.minRelaxation, 0.0);
  requireAtLeast(name(), "max_relaxation", p_.maxRelaxation,
                 std::max(p_.minRelaxation, p_.relaxation));
}

void Aitken_Kuttler2008::doBeginWindow() {
  omega_ = p_.relaxation;
  havePrevious_ = false;
  scaling_.beginWindow(layout());
}

void Aitken_Kuttler2008::doDiscardHistory() {
  havePrevious_ = false;
  scaling_.forget();
  if (inWindow()) scaling_.beginWindow(layout());
}

void Aitken_Kuttler2008::doUpdate(std::span<const double> input, std::span<const double> output,
                                  std::span<double> next) {
  const std::size_t n = input.size();
  residual_.resize(n);
  for (std::size_t i = 0; i < n; ++i) residual_[i] = output[i] - input[i];
  scaling_.observe(layout(), output);

  if (havePrevious_) omega_ = nextOmega();
  // x_{k+1} = x_k + omega_k r_k; the residual was copied out first (next may alias input).
  for (std::size_t i = 0; i < n; ++i) next[i] = input[i] + omega_ * residual_[i];

  std::swap(previousResidual_, residual_);
  havePrevious_ = true;
}

double Aitken_Kuttler2008::nextOmega() {
  // r_k and r_{k-1}, both divided by the current s_b.
  scaled_.resize(residual_.size());
  previousScaled_.resize(residual_.size());
  scaling_.apply(layout(), residual_, scaled_);
  scaling_.apply(layout(), previousResidual_, previousScaled_);
  double numerator = 0.0, denominator = 0.0;
  for (std::size_t i = 0; i < scaled_.size(); ++i) {
    const double dr = scaled_[i] - previousScaled_[i];
    numerator += previousScaled_[i] * dr;
    denominator += dr * dr;
  }
  if (!(denominator > 0.0)) return omega_;  // r_k = r_{k-1}: the secant says nothing
  const double w = -omega_ * numerator / denominator;
  if (!std::isfinite(w)) return omega_;  // overflow of the products: keep the last omega
  // The sign kept; w = 0 (or -0: r_{k-1} orthogonal to r_k - r_{k-1}) counts as positive.
  const double magnitude = std::clamp(std::abs(w), p_.minRelaxation, p_.maxRelaxation);
  return w < 0.0 ? -magnitude : magnitude;
}

}  // namespace sphdem::coupling::acceleration
