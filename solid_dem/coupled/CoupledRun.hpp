#pragma once
// solid_dem as the solid participant of a coupled run (`solid_dem CASE.toml --coupled`): the
// adapter loop of DESIGN.md §1 — at each window start send the interface particles, read the
// fluid's forces and hold them over the window, subcycle at the stable step to the window end.
#include "common/config/CaseFile.hpp"
#include "solid_dem/solver/StandaloneRun.hpp"

namespace sphdem::solid {

/// Runs `c` coupled through the coupler named by [coupling] of `file`. Writes solid.h5/.xmf,
/// result.json and solid_series.json (time, broken bonds, interface size, fluid force) in the
/// run directory. A failure is reported to the coupler before it is rethrown.
RunSummary runCoupled(const SolidCase& c, const config::CaseFile& file, const RunOptions& options);

/// The solid's next step in a window with `remaining` seconds left: the window split into the
/// fewest EQUAL steps no longer than `stable` (n = ceil(remaining/stable), dt = remaining/n).
/// Stepping min(remaining, stable) instead ends each window with a short remainder step; the
/// semi-implicit Euler of Solver::integrate (v += a dt, x += v dt) with that periodic change of
/// dt is unstable for the bonded lattice (the breaking gate blew up within 4 ms).
double coupledSubstep(double remaining, double stable);

}  // namespace sphdem::solid
