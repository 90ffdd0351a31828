// A fluid solver saved at a coupling-window start and restored into a fresh solver of the same
// case continues bit for bit — with moving structure particles, whose reset at the window start
// re-evaluates forces from the state of the previous step (the case that once lost P/ρ²).
#include <gtest/gtest.h>

#include "common/Error.hpp"
#include "common/checkpoint/StateArchive.hpp"
#include "fluid_sph/FluidSolver.hpp"
#include "tests/support/TempDir.hpp"

using namespace sphdem;
using namespace sphdem::fluid;

namespace {
FluidParams damBreak(double dp) {
  FluidParams p;
  p.spacing = dp;
  p.artificialViscosity = 0.02;
  p.blocks.push_back({{0.0, 0.0}, {0.05, 0.1}, false});
  p.segments.push_back({{-0.01, 0.0}, {0.21, 0.0}, false});
  p.segments.push_back({{0.2, 0.0}, {0.2, 0.2}, false});
  p.segments.push_back({{0.0, 0.2}, {0.0, 0.0}, false});
  p.sortInterval = 7;  // re-sorted inside the test's span, so the saved order matters
  return p;
}

// A column of structure particles against the water's right face, moving right at 0.1 m/s, as a solid would send.
void setGate(FluidSolver& s, double t) {
  std::vector<std::int64_t> ids;
  std::vector<double> x, y, vx, vy, r;
  for (int k = 0; k < 20; ++k) {
    ids.push_back(1000 + k);
    x.push_back(0.05125 + 0.1 * t);
    y.push_back(0.0025 + 0.0025 * k);
    vx.push_back(0.1);
    vy.push_back(0.0);
    r.push_back(0.00125);
  }
  s.setStructureParticles(ids, x, y, vx, vy, r);
}

// Windows of 3 steps: the gate is set at each window start, forces taken at each end.
void runWindows(FluidSolver& s, int windows, std::vector<double>& forces) {
  const double dt = 2e-4;
  for (int w = 0; w < windows; ++w) {
    setGate(s, s.time());
    for (int k = 0; k < 3; ++k) s.step(dt);
    std::vector<double> fx, fy;
    s.structureForces(fx, fy);
    forces.insert(forces.end(), fx.begin(), fx.end());
    auto r = s.takeStructureReaction();
    forces.push_back(r[0]);
  }
}

std::vector<double> state(const FluidSolver& s) {
  const auto& p = s.particles();
  std::vector<double> v;
  for (const auto* a : {&p.x, &p.y, &p.vx, &p.vy, &p.rho, &p.p, &p.ax, &p.ay})
    v.insert(v.end(), a->begin(), a->end());
  for (auto id : p.id) v.push_back(static_cast<double>(id));
  v.push_back(s.time());
  v.push_back(s.stableTimeStep());
  return v;
}
}  // namespace

TEST(FluidCheckpoint, RestoredSolverContinuesBitForBit) {
  const FluidParams params = damBreak(0.0025);
  FluidSolver a(params, {0.0, -9.81}, "test");
  std::vector<double> before, fa, fb;
  runWindows(a, 10, before);
  checkpoint::StateArchive saved;
  a.saveState(saved);
  const testutil::TempDir tmp("sphdem_fluid_checkpoint");
  const std::string path = tmp.file("checkpoint.h5");
  saved.write(path);
  runWindows(a, 10, fa);

  FluidSolver b(params, {0.0, -9.81}, "test");
  b.restoreState(checkpoint::StateArchive::read(path));
  runWindows(b, 10, fb);
  EXPECT_EQ(a.stepCount(), b.stepCount());
  EXPECT_EQ(fa, fb);  // the forces sent to the solid, window by window
  const auto sa = state(a), sb = state(b);
  ASSERT_EQ(sa.size(), sb.size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < sa.size(); ++i) differing += sa[i] != sb[i];
  EXPECT_EQ(differing, 0u);
  double load = 0;
  for (double f : fa) load += std::abs(f);
  EXPECT_GT(load, 0.0);  // the gate was in the water's way: the reaction path was exercised
}

TEST(FluidCheckpoint, ACheckpointOfAnotherCaseIsRefused) {
  FluidSolver a(damBreak(0.0025), {0.0, -9.81}, "test");
  checkpoint::StateArchive saved;
  a.saveState(saved);
  FluidSolver b(damBreak(0.002), {0.0, -9.81}, "test");
  EXPECT_THROW(b.restoreState(saved), IoError);
}
