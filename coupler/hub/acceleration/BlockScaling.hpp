#pragma once
// Per-block scaling of the interface vector ("value" preconditioner, as preCICE calls it) for
// the accelerations whose coefficients come from inner products (Aitken, IQN-ILS).
//
// The vector concatenates blocks of very different magnitudes (displacement ~1e-4 m, force
// ~1e2 N). Unscaled, every inner product and IQN's least squares min |V a + r| see only the
// force block, and the displacement block's columns look dependent to the filter. Each block b
// is therefore divided by a norm s_b of its values, measured once per window:
//
//     s_b = |x~_b|_2, x~ = H(x_k) of the window's first iteration k in which x~_b != 0
//                     (k = 0 unless the block is still all zeros, as a resting solid's
//                     displacement is in the first window),
//     scaled(v)_i = v_i / s_b        for i in block b.
//
// Until a block is measured it keeps the previous window's s_b (1, in its own unit, in the
// first window or after forget()).
//
// Why the value norm, measured once per window:
// - It is what ConvergenceMeasure's relative limit compares |r_b| with, so the least squares
//   weighs each block's residual by the same yardstick the convergence test uses.
// - Values do not vanish as the iterations converge; residual norms do (preCICE's "residual"
//   and "residual-sum" preconditioners must then be frozen or smoothed over past windows).
// - It is fixed once measured, so the inner products of iteration k and k-1 of one window
//   (Aitken's formula, IQN's columns) are taken in the same units.
// The users keep their history unscaled (physical units) and scale it with the current s_b at
// every update, so a change of s_b (between windows, or when a zero block is first measured)
// needs no correction of what is stored.
#include <cstddef>
#include <span>
#include <vector>

#include "acceleration/BlockLayout.hpp"

namespace sphdem::coupling::acceleration {

class BlockScaling {
 public:
  enum class Mode {
    None,   ///< s_b = 1 for every block (the vector as the hub gives it)
    Value,  ///< s_b = |x~_b|_2, measured once per window (above)
  };

  explicit BlockScaling(Mode mode = Mode::Value) : mode_(mode) {}

  /// A new window of `layout`: every block is to be measured again; the last s_b stay until.
  void beginWindow(const BlockLayout& layout);
  /// Measures s_b from this iteration's output for each block not yet measured in this window
  /// whose values are not all zero.
  void observe(const BlockLayout& layout, std::span<const double> output);
  /// Drops every s_b (a new interface set: they describe other values).
  void forget();

  /// out_i = v_i / s_b(i). `out` may alias `v`.
  void apply(const BlockLayout& layout, std::span<const double> v, std::span<double> out) const;
  /// The current s_b.
  double norm(std::size_t block) const { return norms_[block]; }
  Mode mode() const { return mode_; }

 private:
  Mode mode_;
  std::vector<double> norms_;   // s_b per block
  std::vector<bool> measured_;  // s_b measured in this window
};

}  // namespace sphdem::coupling::acceleration
