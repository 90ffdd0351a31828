// An implicit scheme's window redone from the in-memory state saved at its start
// (FluidSolver::saveState / restoreState into the same solver, as fluid_sph's coupled loop
// does): after an iteration with another structure motion, the window with the first motion
// again gives the first iteration's bits: forces, reaction and every particle, with a re-sort
// of the particles inside the window.
#include <gtest/gtest.h>

#include "common/checkpoint/StateArchive.hpp"
#include "fluid_sph/FluidSolver.hpp"

using namespace sphdem;
using namespace sphdem::fluid;

namespace {
FluidParams damBreak() {
  FluidParams p;
  p.spacing = 0.0025;
  p.artificialViscosity = 0.02;
  p.blocks.push_back({{0.0, 0.0}, {0.05, 0.1}, false});
  p.segments.push_back({{-0.01, 0.0}, {0.21, 0.0}, false});
  p.segments.push_back({{0.2, 0.0}, {0.2, 0.2}, false});
  p.segments.push_back({{0.0, 0.2}, {0.0, 0.0}, false});
  p.sortInterval = 7;  // a re-sort inside each 8-step window
  return p;
}

/// A window of 8 steps with a column of structure particles against the water's face, from
/// x = 0.05125 + x0 moving right at `v` (what the coupler gives the fluid in an iteration).
std::vector<double> window(FluidSolver& s, double x0, double v) {
  std::vector<std::int64_t> ids;
  std::vector<double> x, y, vx, vy, r;
  for (int k = 0; k < 20; ++k) {
    ids.push_back(1000 + k);
    x.push_back(0.05125 + x0);
    y.push_back(0.0025 + 0.0025 * k);
    vx.push_back(v);
    vy.push_back(0.0);
    r.push_back(0.00125);
  }
  s.setStructureParticles(ids, x, y, vx, vy, r);
  for (int k = 0; k < 8; ++k) s.step(2e-4);
  std::vector<double> fx, fy;
  s.structureForces(fx, fy);
  const auto reaction = s.takeStructureReaction();
  fx.insert(fx.end(), fy.begin(), fy.end());
  fx.push_back(reaction[0]);
  fx.push_back(reaction[1]);
  return fx;
}

std::vector<double> state(const FluidSolver& s) {
  const auto& p = s.particles();
  std::vector<double> v;
  for (const auto* a : {&p.x, &p.y, &p.vx, &p.vy, &p.rho, &p.p, &p.ax, &p.ay})
    v.insert(v.end(), a->begin(), a->end());
  for (auto id : p.id) v.push_back(static_cast<double>(id));
  v.push_back(s.time());
  v.push_back(static_cast<double>(s.stepCount()));
  v.push_back(s.stableTimeStep());
  return v;
}

std::size_t differing(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return std::max(a.size(), b.size());
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += a[i] != b[i];
  return n;
}
}  // namespace

TEST(FluidWindowRedo, AWindowRedoneFromItsSavedStartRepeatsItsBits) {
  FluidSolver s(damBreak(), {0.0, -9.81}, "test");
  for (int n = 0; n < 5; ++n) window(s, 0.0, 0.1);
  checkpoint::StateArchive start;
  s.saveState(start);
  const auto forces0 = window(s, 0.0, 0.1);  // iteration 0
  const auto state0 = state(s);
  s.restoreState(start);
  const auto forces1 = window(s, 0.0, -0.4);  // iteration 1: the structure moves otherwise
  EXPECT_NE(differing(forces1, forces0), 0u);
  s.restoreState(start);
  const auto forces2 = window(s, 0.0, 0.1);  // iteration 2: the motion of iteration 0 again
  EXPECT_EQ(differing(forces2, forces0), 0u);
  EXPECT_EQ(differing(state(s), state0), 0u);
  double load = 0;
  for (double f : forces0) load += std::abs(f);
  EXPECT_GT(load, 0.0);  // the structure was in the water's way
  // And the next window from there runs as it does without the redo.
  s.saveState(start);
  const auto next0 = window(s, 0.0008, 0.1);
  const auto nextState = state(s);
  s.restoreState(start);
  EXPECT_EQ(differing(window(s, 0.0008, 0.1), next0), 0u);
  EXPECT_EQ(differing(state(s), nextState), 0u);
}
