#pragma once
// What the implicit schemes are configured with ([coupling.implicit], [coupling.acceleration]
// of the case file; coupler/main.cpp fills it and checks it before the first window).
#include <cstdint>
#include <optional>

#include "acceleration/AccelerationRegistry.hpp"
#include "acceleration/ConvergenceMeasure.hpp"

namespace sphdem::coupling {

struct ImplicitOptions {
  std::uint32_t maxIterations = 30;
  /// A window still not converged after maxIterations: stop the run, or warn and accept it.
  bool acceptAtMaxIterations = false;
  /// Limits of the "displacement" [m] and "force" [N] blocks; a block without limits is
  /// measured and recorded but not tested.
  std::optional<acceleration::BlockLimit> displacement =
      acceleration::BlockLimit{"displacement", 1e-9, 1e-3};
  std::optional<acceleration::BlockLimit> force = acceleration::BlockLimit{"force", 1e-6, 1e-3};
  acceleration::AccelerationSettings acceleration;
};

/// Throws ConfigError (naming the limit or the acceleration parameter) unless the options make
/// a convergence measure and an acceleration: what a scheme would build at its first window.
void checkImplicitOptions(const ImplicitOptions& o);

}  // namespace sphdem::coupling
