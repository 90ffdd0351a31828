#include "solid_dem/CaseCheck.hpp"

#include "CaseParticipant.hpp"
#include "common/config/CaseCheck.hpp"
#include "common/config/RunDirectory.hpp"
#include "solid_dem/solver/Solver.hpp"

namespace sphdem::solid {

std::string checkCase(const SolidCase& c, const config::CaseFile& file, const std::string& outDir,
                      bool coupled) {
  const std::string dir = config::checkRunDirectory(c.output, c.caseSettings, outDir);
  Solver solver(c.solid, c.caseSettings.gravity, c.path);
  config::RunEstimate e;
  e.program = "solid_dem";
  e.casePath = c.path;
  e.particles = solver.particles().size();
  e.timeStep = solver.stableTimeStep();
  e.steps = config::stepsTo(c.caseSettings.endTime, e.timeStep);
  e.bytesPerParticle = kBytesPerParticle;
  e.particleStepsPerSecond = kParticleStepsPerSecond;
  e.detail = std::to_string(solver.bonds().size()) + " bonds, run directory " + dir;
  if (coupled) {
    config::CouplingSettings s;
    const auto o =
        coupling::participantOptions(file, coupling::Role::Solid, "solid_dem", dir, &s);
    config::checkEndpointSyntax(o.endpoint, c.path + ": [coupling] endpoint");
    // Coupled, the solid takes equal substeps of at most its stable step in each window.
    const double perWindow = config::coupledStepsPerWindow(s.window, e.timeStep);
    e.steps = perWindow * config::stepsTo(c.caseSettings.endTime, s.window);
    e.detail += ", coupler at " + o.endpoint + ", " + std::to_string(static_cast<long>(perWindow)) +
                " step(s) a window";
  }
  return e.text();
}

}  // namespace sphdem::solid
