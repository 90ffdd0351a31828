#pragma once
// The run loops' guard against a numerical blow-up, run after every step: a non-finite value,
// a fluid particle that left the domain, or a density past [fluid] max_density_deviation stops
// the run with a NumericalError naming the step, the particle (id and position) and the
// quantity; the loop then writes the last frame for inspection.
#include "fluid_sph/FluidSolver.hpp"

namespace sphdem::fluid {

/// Throws NumericalError if the state is not healthy (see above). Cost: one pass over the
/// particles, well under 1 % of a step.
void checkFluidHealth(const FluidSolver& solver);

}  // namespace sphdem::fluid
