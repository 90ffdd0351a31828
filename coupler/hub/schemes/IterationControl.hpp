#pragma once
// The fixed-point iterations of an implicit scheme's windows, in one place: whether an
// iteration converged (ConvergenceMeasure on [displacement, force]), what to do at the
// iteration limit, and the next iterate (the configured Acceleration; it lives only here, in
// the coupler). A scheme calls, per window:
//
//   beginWindow(accelerated layout, same interface as the last window?)
//   for k = 0, 1, ...:  run the sides;  j = judge(n, t, k, measured layout, input, output);
//                       if (j.accept) { endWindow(x, x~); break; }   next(x, x~, x_next);
//
// judge() throws NumericalError at the limit when the case says stop (a run-time failure, exit
// 1, not a peer's), naming the window and its residuals, and warns when it says accept.
#include <memory>
#include <span>
#include <string>

#include "acceleration/Acceleration.hpp"
#include "acceleration/ConvergenceMeasure.hpp"
#include "schemes/ImplicitOptions.hpp"

namespace sphdem::coupling {

struct Judgement {
  bool accept = false;     // the window is done (converged, or accepted at the limit)
  bool converged = false;
  double displacementResidual = 0, forceResidual = 0;  // |r| of the two blocks [m], [N]
};

class IterationControl {
 public:
  /// Throws ConfigError on limits or acceleration parameters that are not valid.
  explicit IterationControl(const ImplicitOptions& options);
  ~IterationControl();

  const ImplicitOptions& options() const { return options_; }
  std::string_view accelerationName() const { return acceleration_->name(); }

  /// A window's iterations start, the accelerated vector of `layout`. `sameInterface`: the
  /// interface particles are the last window's (else what the acceleration kept is dropped).
  void beginWindow(const acceleration::BlockLayout& layout, bool sameInterface);
  /// Iteration k of window n (starting at t): the sides were given `input` and answered
  /// `output`, both of `measured` = [displacement, force].
  Judgement judge(std::uint64_t n, double t, std::uint32_t k,
                  const acceleration::BlockLayout& measured, std::span<const double> input,
                  std::span<const double> output);
  /// The next iterate from (input, output) of the accelerated layout.
  void next(std::span<const double> input, std::span<const double> output, std::span<double> next);
  /// The window's last evaluation (see Acceleration::endWindow).
  void endWindow(std::span<const double> input, std::span<const double> output);

 private:
  ImplicitOptions options_;
  acceleration::ConvergenceMeasure measure_;
  std::unique_ptr<acceleration::Acceleration> acceleration_;
};

}  // namespace sphdem::coupling
