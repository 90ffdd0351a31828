#include "acceleration/ConvergenceMeasure.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "acceleration/Norm.hpp"
#include "common/Error.hpp"

namespace sphdem::coupling::acceleration {
namespace {

void requireLimit(const BlockLimit& l, const char* key, double value) {
  if (!(value >= 0.0 && std::isfinite(value))) {
    std::ostringstream s;
    s << "convergence limit of block \"" << l.block << "\": " << key << " = " << value
      << " must be finite and >= 0";
    throw ConfigError(s.str());
  }
}

}  // namespace

ConvergenceMeasure::ConvergenceMeasure(std::vector<BlockLimit> limits)
    : limits_(std::move(limits)) {
  if (limits_.empty()) throw ConfigError("convergence: no block has a limit");
  for (std::size_t i = 0; i < limits_.size(); ++i) {
    const auto& l = limits_[i];
    for (std::size_t j = 0; j < i; ++j)
      if (limits_[j].block == l.block)
        throw ConfigError("convergence: block \"" + l.block + "\" has two limits");
    requireLimit(l, "absolute", l.absolute);
    requireLimit(l, "relative", l.relative);
    if (l.absolute == 0.0 && l.relative == 0.0)
      throw ConfigError("convergence limit of block \"" + l.block +
                        "\": absolute and relative are both 0, so it could never converge; "
                        "set at least one > 0");
  }
}

ConvergenceReport ConvergenceMeasure::measure(const BlockLayout& layout,
                                              std::span<const double> input,
                                              std::span<const double> output) const {
  if (input.size() != layout.size() || output.size() != layout.size())
    throw std::invalid_argument("convergence: input has " + std::to_string(input.size()) +
                                " values and output " + std::to_string(output.size()) +
                                ", the layout " + std::to_string(layout.size()));
  ConvergenceReport report;
  report.blocks.resize(layout.blockCount());
  std::vector<double> r;
  for (std::size_t b = 0; b < layout.blockCount(); ++b) {
    const auto x = layout.slice(input, b), xt = layout.slice(output, b);
    r.resize(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) r[i] = xt[i] - x[i];
    auto& out = report.blocks[b];
    out.block = layout.blocks()[b].name;
    out.residualNorm = norm2(r);
    out.valueNorm = norm2(xt);
  }
  report.converged = true;
  for (const auto& l : limits_) {
    const auto b = layout.find(l.block);
    if (!b)
      throw ConfigError("convergence limit names block \"" + l.block +
                        "\", which the interface does not have; its blocks: " + layout.namesText());
    auto& out = report.blocks[*b];
    out.measured = true;
    // A non-finite residual (a diverged or broken iteration) is never converged: without the
    // first test, inf <= relative * inf would pass.
    out.converged =
        std::isfinite(out.residualNorm) &&
        (out.residualNorm <= l.absolute || out.residualNorm <= l.relative * out.valueNorm);
    report.converged = report.converged && out.converged;
  }
  return report;
}

}  // namespace sphdem::coupling::acceleration
