#include "acceleration/ConstantRelaxation.hpp"

#include "acceleration/ParameterCheck.hpp"

namespace sphdem::coupling::acceleration {

ConstantRelaxation::ConstantRelaxation(Params p) : p_(p) {
  requireOpenClosed(name(), "relaxation", p_.relaxation, 0.0, 1.0);
}

void ConstantRelaxation::doUpdate(std::span<const double> input, std::span<const double> output,
                                  std::span<double> next) {
  // Element by element, so `next` may alias `input` or `output`.
  const double w = p_.relaxation;
  for (std::size_t i = 0; i < next.size(); ++i) {
    const double x = input[i], r = output[i] - x;
    next[i] = x + w * r;
  }
}

}  // namespace sphdem::coupling::acceleration
