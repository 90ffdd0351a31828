#include "fluid_sph/HealthCheck.hpp"

#include <cmath>
#include <sstream>

#include "common/Error.hpp"

namespace sphdem::fluid {

void checkFluidHealth(const FluidSolver& solver) {
  solver.checkState();  // non-finite values, a particle outside the domain
  const double bound = solver.params().maxDensityDeviation;
  if (!(bound > 0)) return;
  const ParticleSet& p = solver.particles();
  const double rho0 = solver.params().referenceDensity;
  const auto fluid = static_cast<std::int32_t>(Kind::Fluid);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != fluid) continue;
    const double deviation = std::abs(p.rho[i] - rho0) / rho0;
    if (deviation <= bound) continue;
    std::ostringstream m;
    m.precision(6);
    m << "fluid particle " << p.id[i] << " at step " << solver.stepCount() << " (t = "
      << solver.time() << " s): density rho = " << p.rho[i] << " kg/m^3 at x = " << p.x[i]
      << ", y = " << p.y[i] << " m, v = (" << p.vx[i] << ", " << p.vy[i]
      << ") m/s: |rho - rho0|/rho0 = " << deviation << " is past [fluid] max_density_deviation = "
      << bound << " (a weakly compressible fluid stays within a few per cent); try a smaller "
      << "time step (cfl_factor) or a larger sound_speed_factor";
    throw NumericalError(m.str());
  }
}

}  // namespace sphdem::fluid
