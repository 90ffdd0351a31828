#pragma once
// Aitken's dynamic relaxation (Irons & Tuck 1969, "A version of the Aitken accelerator for
// computer iteration", IJNME 1; in the vector form of Kuttler & Wall 2008, "Fixed-point
// fluid-structure interaction solvers with dynamic relaxation", Comput. Mech. 43):
//
//     x_{k+1} = x_k + omega_k r_k,   r_k = H(x_k) - x_k,
//     omega_0 = the initial relaxation (every window starts from it),
//     omega_k = -omega_{k-1} (r_{k-1}^T (r_k - r_{k-1})) / |r_k - r_{k-1}|^2,   k >= 1,
//
// with the inner products taken on the block-scaled residuals (BlockScaling), so that the
// force block [N] does not decide omega alone. It is the secant method along the last
// residual: for a scalar linear map H(x) = l x + b it gives omega_1 = 1 / (1 - l) and the fixed
// point in the second update.
//
// Clamp. The formula divides by |r_k - r_{k-1}|^2, which goes to round-off as the iteration
// converges or when the solvers' answers are noisy; a huge omega then throws the iterate far
// away. The magnitude is therefore clamped, the sign kept:
//
//     min_relaxation <= |omega_k| <= max_relaxation.
//
// - The sign is kept: a negative omega is Aitken's correct answer for a Jacobian eigenvalue
//   above 1 (omega = 1/(1 - l) < 0); the added-mass eigenvalues of FSI are negative and give
//   0 < omega < 1.
// - max_relaxation (default 2) allows over-relaxation, which a slowly contracting map with
//   positive eigenvalues wants (l = 0.8: omega = 5 would be optimal; 2 already cuts the
//   factor per iteration from 0.8 to 0.6), and stops the blow-up above.
// - min_relaxation (default 1e-4) keeps omega off 0: with omega = 0 the next residual repeats
//   and the formula is 0/0. It is far below the 1/(1 + m_a/m_s) that a heavy added mass needs
//   (m_a/m_s = 1000: omega ~ 1e-3).
// - r_k = r_{k-1} exactly (0/0), or a non-finite omega: omega_{k-1} is kept.
// Nothing carries over between windows (each starts again from the initial relaxation).
//
// Serial schemes only. For a parallel scheme the map [d, f] -> [S(f), F(d)] has eigenvalue
// pairs +-i s: one real omega damps them poorly, and the secant may find r_{k-1} nearly
// orthogonal to r_k - r_{k-1}, so omega sticks at min_relaxation and the iteration stalls
// (measured on the tests' added-mass problem: m_a/m_s = 2 converges in 136 evaluations with
// omega_0 = 0.5 but stalls with 0.1 or 0.3; m_a/m_s = 10 stalls; IQN-ILS needs 11). preCICE's
// documentation gives the same advice.
#include <vector>

#include "acceleration/Acceleration.hpp"
#include "acceleration/BlockScaling.hpp"

namespace sphdem::coupling::acceleration {

class Aitken_Kuttler2008 final : public Acceleration {
 public:
  struct Params {
    double relaxation = 0.5;      ///< omega_0, in (0, 1]
    double minRelaxation = 1e-4;  ///< floor of |omega_k|, > 0
    double maxRelaxation = 2.0;   ///< cap of |omega_k|, >= max(min_relaxation, relaxation)
    BlockScaling::Mode scaling = BlockScaling::Mode::Value;
  };

  /// Throws ConfigError naming the parameter that is out of range.
  explicit Aitken_Kuttler2008(Params p);

  std::string_view name() const override { return "aitken"; }
  /// The omega used by the last update() (omega_0 before the first).
  double relaxation() const { return omega_; }

 private:
  void doBeginWindow() override;
  void doUpdate(std::span<const double> input, std::span<const double> output,
                std::span<double> next) override;
  void doEndWindow(std::span<const double>, std::span<const double>) override {}
  void doDiscardHistory() override;

  /// omega_k from the scaled residuals (above), clamped.
  double nextOmega();

  Params p_;
  BlockScaling scaling_;
  double omega_;
  bool havePrevious_ = false;     // previousResidual_ holds r_{k-1} of this window
  std::vector<double> residual_;  // r_k, unscaled
  std::vector<double> previousResidual_;
  std::vector<double> scaled_, previousScaled_;  // both / s_b, workspace of nextOmega()
};

}  // namespace sphdem::coupling::acceleration
