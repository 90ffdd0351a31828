#include "fluid_sph/CaseCheck.hpp"

#include "CaseParticipant.hpp"
#include "common/config/CaseCheck.hpp"
#include "common/config/RunDirectory.hpp"
#include "fluid_sph/FluidSolver.hpp"

namespace sphdem::fluid {

std::string checkCase(const std::string& path, const RunOptions& options, bool coupled) {
  FluidCase fc = loadFluidCase(path);
  if (options.endTime >= 0) fc.caseSettings.endTime = options.endTime;
  const std::string dir = config::checkRunDirectory(fc.output, fc.caseSettings, options.outDir);
  FluidSolver solver(fc.fluid, fc.caseSettings.gravity, path);
  config::RunEstimate e;
  e.program = "fluid_sph";
  e.casePath = path;
  e.particles = solver.particles().size();
  e.timeStep = solver.stableTimeStep();
  e.steps = config::stepsTo(fc.caseSettings.endTime, e.timeStep);
  e.bytesPerParticle = kBytesPerParticle;
  e.particleStepsPerSecond = kParticleStepsPerSecond;
  e.detail = "run directory " + dir;
  if (coupled) {
    config::CouplingSettings s;
    const auto o =
        coupling::participantOptions(fc.file, coupling::Role::Fluid, "fluid_sph", dir, &s);
    config::checkEndpointSyntax(o.endpoint, path + ": [coupling] endpoint");
    // Coupled, the fluid ends each step at the window's end: ceil(window / dt) steps a window.
    const double perWindow = config::coupledStepsPerWindow(s.window, e.timeStep);
    e.steps = perWindow * config::stepsTo(fc.caseSettings.endTime, s.window);
    e.detail += ", coupler at " + o.endpoint + ", " +
                std::to_string(static_cast<long>(perWindow)) + " step(s) a window";
  }
  return e.text();
}

}  // namespace sphdem::fluid
