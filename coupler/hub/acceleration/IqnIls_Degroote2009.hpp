#pragma once
// Interface quasi-Newton with an approximation of the inverse Jacobian from a least-squares
// model (IQN-ILS; Degroote, Bathe & Vierendeels 2009, "Performance of a new partitioned
// procedure versus a monolithic procedure in fluid-structure interaction", Comput. Struct. 87;
// Anderson acceleration in the numerical-analysis literature):
//
//     r_k  = x~_k - x_k,  x~_k = H(x_k)
//     V_k  = [dr_{k-1}, ..., dr_0],   dr_i  = r_{i+1} - r_i      (newest column first)
//     W_k  = [dx~_{k-1}, ..., dx~_0], dx~_i = x~_{i+1} - x~_i
//     a    = argmin_a |S (V_k a + r_k)|_2   (S: BlockScaling, solved by QR of S V_k = Q R:
//                                             R a = -Q^T S r_k)
//     x_{k+1} = x~_k + W_k a.
//
// With no column (the window's first iteration, no reuse) it relaxes: x_{k+1} = x_k + w0 r_k.
// For a linear map H(x) = A x + b, dr_i = (A - I) dx_i and dx~_i = A dx_i, so once V_k spans
// R^n the update is the exact fixed point: at most n + 1 updates (one relaxation, then n
// columns), the bound the tests check.
//
// Columns carry over: those of the last `reused_windows` windows stay in V and W (0: none),
// each window's last evaluation (endWindow) included; nothing is differenced across a window
// boundary. A change of layout drops them all (Acceleration::beginWindow). At most
// min(max_columns, n) columns are kept, the oldest dropped first: more than n columns in R^n
// are necessarily dependent.
//
// Filter (QR2 in Haelterman et al. 2016, "Improving the performance of the partitioned QN-ILS
// procedure for fluid-structure interaction problems: filtering", Comput. Struct. 171; preCICE
// names its filter of this form QR2 too). The QR is built column by column by Gram-Schmidt,
// newest first; column i is dropped from V and W, for good, when what is left of it after
// removing its components along the newer (kept) columns is small against the column itself:
//
//     |R_ii| <= filter_limit |S v_i|_2.
//
// Relative to the column, not absolute (QR1's |R_ii| < eps): the scaled columns shrink as the
// iterations converge, and an absolute limit would drop the newest, most accurate ones first.
// Newest first, it keeps new information and drops the old columns that the new ones make
// redundant. The newest column is kept unless it is zero (r_k = r_{k-1}: a repeated
// evaluation); filter_limit = 0 drops only columns with nothing left at all.
//
// Defaults. relaxation 0.1: preCICE's robust first step (0.5 amplifies the first residual
// 4.4 times at m_a/m_s = 10 in the tests' added-mass problem). reused_windows 8: on that
// problem, 40 windows cost 436 evaluations without reuse, 171 with 8. filter_limit 1e-3:
// preCICE's advice for this form (1e-3 to 1e-2). On exact model data a smaller limit is cheaper
// (1e-8: 112 evaluations for the same 40 windows), but columns reused from past windows of a
// nonlinear problem are inconsistent with each other, and the limit bounds how far the least
// squares amplifies that (|a| grows like 1/filter_limit); tune it on the real case.
// max_columns 50: preCICE's order of magnitude, and a bound on the cost below.
//
// Cost of one update: the QR from scratch, modified Gram-Schmidt run twice (Kahan and
// Parlett's "twice is enough" for orthogonality), about 4 n m^2 flops for m columns, plus 2 m n
// for the step; 2 m n doubles of storage (n = 10^4, m = 50: 10^8 flops, 8 MB). Deterministic:
// plain loops in a fixed order, no threads.
#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <vector>

#include "acceleration/Acceleration.hpp"
#include "acceleration/BlockScaling.hpp"

namespace sphdem::coupling::acceleration {

class IqnIls_Degroote2009 final : public Acceleration {
 public:
  struct Params {
    double relaxation = 0.1;    ///< w0 of the iterations without columns, in (0, 1]
    int reusedWindows = 8;      ///< past windows whose columns stay, >= 0
    int maxColumns = 50;        ///< cap on columns (and never more than n), >= 1
    double filterLimit = 1e-3;  ///< epsilon of the filter, in [0, 1)
    BlockScaling::Mode scaling = BlockScaling::Mode::Value;
  };

  /// Throws ConfigError naming the parameter that is out of range.
  explicit IqnIls_Degroote2009(Params p);

  std::string_view name() const override { return "iqn_ils"; }
  /// Columns of V and W after the last update() (or endWindow()).
  std::size_t columnCount() const { return columns_.size(); }
  /// Columns the filter dropped in the last update().
  std::size_t filteredLastUpdate() const { return filtered_; }
  const Params& params() const { return p_; }

 private:
  /// One secant pair, unscaled (physical units), from window `window`.
  struct Column {
    Eigen::VectorXd dr;
    Eigen::VectorXd dxt;
    std::uint64_t window = 0;
  };

  void doBeginWindow() override;
  void doUpdate(std::span<const double> input, std::span<const double> output,
                std::span<double> next) override;
  void doEndWindow(std::span<const double> input, std::span<const double> output) override;
  void doDiscardHistory() override;

  /// Pushes the secant pair of (input, output) against iteration k-1 (newest first, capped)
  /// and makes (input, output) iteration k-1; on the window's first evaluation, measures S.
  void record(std::span<const double> input, std::span<const double> output);
  /// QR of S V newest first into q_, r_, dropping the columns the filter rejects.
  void factorizeFiltered();
  /// a from R a = -Q^T S r_k, then next = x~_k + W a.
  void quasiNewtonStep(std::span<const double> output, std::span<double> next);

  Params p_;
  BlockScaling scaling_;
  std::deque<Column> columns_;  // newest first
  std::uint64_t window_ = 0;    // windows ended so far: the tag of this window's columns
  bool havePrevious_ = false;   // previous*_ hold iteration k-1 of this window
  Eigen::VectorXd residual_, previousResidual_, previousOutput_;
  Eigen::VectorXd scaledResidual_;
  Eigen::MatrixXd q_, r_;  // workspace of the QR, n x m and m x m
  std::size_t filtered_ = 0;
};

}  // namespace sphdem::coupling::acceleration
