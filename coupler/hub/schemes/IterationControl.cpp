#include "schemes/IterationControl.hpp"

#include <spdlog/spdlog.h>

#include <cstdio>

#include "Protocol.hpp"
#include "common/Error.hpp"

namespace sphdem::coupling {
namespace {

std::vector<acceleration::BlockLimit> limitsOf(const ImplicitOptions& o) {
  std::vector<acceleration::BlockLimit> limits;
  if (o.displacement) limits.push_back(*o.displacement);
  if (o.force) limits.push_back(*o.force);
  if (limits.empty())
    throw ConfigError("[coupling.implicit]: neither the displacement nor the force has a "
                      "convergence limit (all four limits are 0), so no window could converge");
  return limits;
}

/// "displacement |r| = 1.2e-06 m against 1e-09 m or 0.001 x 4.1e-04 m; force ..."
std::string residualsText(const acceleration::ConvergenceReport& report,
                          const ImplicitOptions& o) {
  std::string text;
  for (const auto& b : report.blocks) {
    const bool force = b.block == "force";
    const auto& limit = force ? o.force : o.displacement;
    const char* unit = force ? "N" : "m";
    char line[200];
    if (limit)
      std::snprintf(line, sizeof line, "%s |r| = %.3g %s against %.3g %s or %.3g x %.3g %s%s",
                    b.block.c_str(), b.residualNorm, unit, limit->absolute, unit, limit->relative,
                    b.valueNorm, unit, b.converged ? " (met)" : "");
    else
      std::snprintf(line, sizeof line, "%s |r| = %.3g %s (not tested)", b.block.c_str(),
                    b.residualNorm, unit);
    text += (text.empty() ? "" : "; ") + std::string(line);
  }
  return text;
}

}  // namespace

void checkImplicitOptions(const ImplicitOptions& o) { IterationControl check(o); }

IterationControl::IterationControl(const ImplicitOptions& options)
    : options_(options), measure_(limitsOf(options)),
      acceleration_(acceleration::makeAcceleration(options.acceleration)) {
  if (options_.maxIterations < 1)
    throw ConfigError("[coupling.implicit] max_iterations must be at least 1");
}

IterationControl::~IterationControl() = default;

void IterationControl::beginWindow(const acceleration::BlockLayout& layout, bool sameInterface) {
  if (!sameInterface) acceleration_->discardHistory();
  acceleration_->beginWindow(layout);
}

Judgement IterationControl::judge(std::uint64_t n, double t, std::uint32_t k,
                                  const acceleration::BlockLayout& measured,
                                  std::span<const double> input, std::span<const double> output) {
  const auto report = measure_.measure(measured, input, output);
  Judgement j;
  j.converged = report.converged;
  j.displacementResidual = report.blocks[0].residualNorm;
  j.forceResidual = report.blocks[1].residualNorm;
  spdlog::debug("window {} iteration {}: {}", n, k, residualsText(report, options_));
  if (report.converged) {
    j.accept = true;
    return j;
  }
  if (k + 1 < options_.maxIterations) return j;
  char head[160];
  std::snprintf(head, sizeof head, "window %llu (t = %.9g s) did not converge in %u iterations",
                static_cast<unsigned long long>(n), t, options_.maxIterations);
  const std::string what = std::string(head) + " ([coupling.implicit] max_iterations): " +
                           residualsText(report, options_);
  if (!options_.acceptAtMaxIterations)
    throw NumericalError("coupler: " + what +
                        "; on_max_iterations = \"stop\" ends the run (\"accept\" would go on)");
  spdlog::warn("{}; accepted (on_max_iterations = \"accept\")", what);
  j.accept = true;
  return j;
}

void IterationControl::next(std::span<const double> input, std::span<const double> output,
                            std::span<double> next) {
  acceleration_->update(input, output, next);
}

void IterationControl::endWindow(std::span<const double> input, std::span<const double> output) {
  acceleration_->endWindow(input, output);
}

}  // namespace sphdem::coupling
