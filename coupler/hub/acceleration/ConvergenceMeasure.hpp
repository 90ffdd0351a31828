#pragma once
// Whether a window's iterations have converged, block by block, and the norms the hub records.
//
// For each block b that has a limit, with r = x~ - x (output - input) and x~ = H(x):
//
//     converged_b  <=>  |r_b|_2 <= absolute_b   or   |r_b|_2 <= relative_b |x~_b|_2
//
// (2-norms over the block's values, in the block's unit, computed without overflow; a
// non-finite |r_b| never converges). The window has converged when every
// block with a limit has. A block without a limit is measured and reported but does not take
// part. A limit of 0 is never met unless r_b = 0 exactly, so {absolute = 0, relative = 1e-5}
// is a purely relative test. The relative limit is against the new value x~_b, as preCICE's
// relative measure is; an absolute limit is what keeps a block whose values are near zero (no
// load yet) from never converging.
#include <span>
#include <string>
#include <vector>

#include "acceleration/BlockLayout.hpp"

namespace sphdem::coupling::acceleration {

/// The limits of one block, named as in the BlockLayout.
struct BlockLimit {
  std::string block;
  double absolute = 0.0;  ///< in the block's unit, >= 0
  double relative = 0.0;  ///< dimensionless, >= 0; not both 0
};

/// One block's figures of one iteration.
struct BlockResidual {
  std::string block;
  double residualNorm = 0.0;  ///< |r_b|_2
  double valueNorm = 0.0;     ///< |x~_b|_2
  bool measured = false;      ///< has a limit
  bool converged = true;      ///< meets its limit (true when not measured)
};

struct ConvergenceReport {
  std::vector<BlockResidual> blocks;  ///< in layout order
  bool converged = false;             ///< every measured block converged
};

class ConvergenceMeasure {
 public:
  /// Throws ConfigError for no limit at all, a block named twice, a negative or non-finite
  /// limit, or a block whose two limits are both 0 (it could never converge).
  explicit ConvergenceMeasure(std::vector<BlockLimit> limits);

  /// The figures of one iteration. Throws ConfigError when a limit names a block that `layout`
  /// does not have (listing the blocks it has), std::invalid_argument on lengths other than
  /// layout.size().
  ConvergenceReport measure(const BlockLayout& layout, std::span<const double> input,
                            std::span<const double> output) const;

  const std::vector<BlockLimit>& limits() const { return limits_; }

 private:
  std::vector<BlockLimit> limits_;
};

}  // namespace sphdem::coupling::acceleration
