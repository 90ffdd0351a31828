#pragma once
// Acceleration of the fixed-point iterations inside one implicit coupling window.
//
// Within window n the hub looks for the fixed point x* = H(x*) of the map H that runs the
// solvers once: x holds the interface values the hub sends (e.g. displacement and force, one
// block each, see BlockLayout) and H(x) what the solvers send back. Plain fixed-point iteration
// x_{k+1} = H(x_k) diverges when the solid is light against the fluid it moves (added mass).
// An Acceleration chooses x_{k+1} from what the iterations have seen so far, with the residual
//
//     r_k = H(x_k) - x_k = x~_k - x_k.
//
// The hub's loop, one window (every call in this order; nothing here measures convergence,
// ConvergenceMeasure does). Every evaluation is shown to the acceleration exactly once, by
// update() or, the last one, by endWindow():
//
//   acc.beginWindow(layout);             // this window's blocks (their sizes may have changed)
//   x = initial guess (e.g. last window's converged values);
//   for (k = 0; ; ++k) {
//     x~ = H(x);                         // send x, run the solvers, receive x~
//     if (measure.measure(layout, x, x~).converged || k + 1 == maxIterations) break;
//     acc.update(x, x~, next);           // x_{k+1}
//     x = next;
//   }
//   acc.endWindow(x, x~);                // the last evaluation; keep what carries over
//
// endWindow() takes the last evaluation because its secant pair is the best information the
// window has (closest to the fixed point). Without it, a window that converges after one
// update would leave nothing behind, and IQN-ILS's reuse would die out after `reused_windows`
// windows (measured on the linear map with reuse 1: 12, 2, 12, 2, ... evaluations per window;
// with it: 12, 2, 2, 2, ...). preCICE's quasi-Newton adds the converged iterate too.
//
// The implementations (one file each, named after their papers; made by name in
// AccelerationRegistry.hpp): ConstantRelaxation, Aitken_Kuttler2008, IqnIls_Degroote2009.
// They are deterministic: no threads, a fixed order of operations, so the same sequence of
// inputs gives the same bits.
#include <span>
#include <string_view>

#include "acceleration/BlockLayout.hpp"

namespace sphdem::coupling::acceleration {

/// The contract every acceleration shares: the window's state machine and the checks of each
/// iteration's vectors live here, once; an implementation supplies the four do...() steps.
class Acceleration {
 public:
  virtual ~Acceleration() = default;

  /// The registry name ("constant", "aitken", "iqn_ils").
  virtual std::string_view name() const = 0;

  /// A new window's iterations start with vectors of this layout. If the layout differs from
  /// the last window's (another length, or other block sizes), everything carried over from
  /// past windows is dropped first (discardHistory()). Calling it again without endWindow()
  /// abandons the unfinished window (e.g. the hub restarts it) and drops everything too.
  void beginWindow(const BlockLayout& layout);

  /// One iteration: `input` is x_k (what the solvers were given), `output` is H(x_k) (what they
  /// gave back), `next` receives x_{k+1}. All three have the window's layout size(); `next` may
  /// alias `input` or `output`. Throws std::invalid_argument on a length other than the
  /// layout's, std::logic_error outside beginWindow() ... endWindow(), and NumericalError
  /// (naming block and index) on a non-finite value in `input` or `output`.
  void update(std::span<const double> input, std::span<const double> output,
              std::span<double> next);

  /// The window converged (or the hub gave up on it): `input` is the last x_k the solvers were
  /// given and `output` their H(x_k) (the pair the convergence measure passed, if it did).
  /// Keeps what carries over to the next window. Throws as update() does.
  void endWindow(std::span<const double> input, std::span<const double> output);

  /// Forget everything carried over from past windows. For an interface set that changed at
  /// equal block sizes (other particle ids), which beginWindow() cannot see.
  void discardHistory();

  /// This window's layout (the last window's between windows).
  const BlockLayout& layout() const { return layout_; }
  bool inWindow() const { return inWindow_; }
  /// update() calls in this window so far.
  std::size_t iteration() const { return iteration_; }

 private:
  /// The lengths and finiteness checks of update() and endWindow(), and that a window is open.
  void check(std::string_view call, std::span<const double> input,
             std::span<const double> output) const;

  /// layout() is the new window's; history was dropped before if it changed.
  virtual void doBeginWindow() = 0;
  /// The checked iteration; iteration() is 0 on the window's first call.
  virtual void doUpdate(std::span<const double> input, std::span<const double> output,
                        std::span<double> next) = 0;
  /// The checked last evaluation of the window.
  virtual void doEndWindow(std::span<const double> input, std::span<const double> output) = 0;
  virtual void doDiscardHistory() = 0;

  BlockLayout layout_;
  bool hasLayout_ = false;
  bool inWindow_ = false;
  std::size_t iteration_ = 0;
};

}  // namespace sphdem::coupling::acceleration
