#pragma once
// fluid_sph as the fluid participant of a coupled run (`fluid_sph CASE.toml --coupled`): the
// adapter loop of DESIGN.md §1 — at each window start read the solid's interface particles and
// make them the moving boundary (structure) particles, step at the stable step to the window
// end, send the window-averaged force on each of them.
#include "fluid_sph/FluidRun.hpp"

namespace sphdem::fluid {

/// Runs the case at `path` coupled through the coupler named by its [coupling]. Writes
/// fluid.h5/.xmf and summary.json in the run directory. A failure is reported to the coupler
/// before it is rethrown.
RunResult runCoupled(const std::string& path, const RunOptions& options);

}  // namespace sphdem::fluid
