// An implicit scheme's window redone from the in-memory state saved at its start
// (Solver::saveState / restoreState into the same solver, as solid_dem's coupled loop does):
// after an iteration with other fluid forces, the window with the first forces again gives the
// first iteration's bits — while bonds break and contacts form inside the window.
#include <gtest/gtest.h>

#include "SolidTestUtil.hpp"
#include "common/checkpoint/StateArchive.hpp"
#include "solid_dem/solver/Solver.hpp"

using namespace sphdem;
using namespace sphdem::solid;
using namespace sphdem::solid::test;

namespace {
SolidConfig tearingPlate() {
  SolidConfig c = aluminium();
  BodyConfig b;
  b.size = {0.02, 0.01};
  b.radius = kR;
  c.bodies.push_back(b);
  BoundaryConfig clamp;
  clamp.min = {-1, -1};
  clamp.max = {2.2 * kR, 1};
  c.boundaries = {clamp, velocityNearest(0.02, 0.0, 0.0, -2.0)};
  c.damping.model = "local";
  return c;
}

std::vector<double> state(const Solver& s) {
  const auto& p = s.particles();
  std::vector<double> v(p.ux);
  for (const auto* a : {&p.uy, &p.vx, &p.vy, &p.omega, &p.theta, &s.bonds().fn, &s.bonds().fs})
    v.insert(v.end(), a->begin(), a->end());
  v.push_back(s.time());
  v.push_back(static_cast<double>(s.steps()));
  v.push_back(static_cast<double>(s.brokenBonds()));
  v.push_back(static_cast<double>(s.contactPairs()));
  return v;
}

/// One window: a fluid force `scale` x (1, -0.5) N on every particle, held over `steps` steps.
void window(Solver& s, double scale, int steps = 300) {
  std::vector<std::int64_t> ids(s.particles().id.begin(), s.particles().id.end());
  std::vector<double> fx(ids.size(), scale), fy(ids.size(), -0.5 * scale);
  s.setExternalForces(ids, fx, fy);
  for (int k = 0; k < steps; ++k) s.step(s.stableTimeStep());
}

std::size_t differing(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return std::max(a.size(), b.size());
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += a[i] != b[i];
  return n;
}
}  // namespace

TEST(SolidWindowRedo, AWindowRedoneFromItsSavedStartRepeatsItsBits) {
  Solver s(tearingPlate(), {0, -9.81});
  window(s, 0.0, 50);
  checkpoint::StateArchive start;
  s.saveState(start);
  const auto brokenAtStart = s.brokenBonds();
  window(s, 1.0);  // iteration 0
  const auto first = state(s);
  s.restoreState(start);
  window(s, 40.0);  // iteration 1: other forces (another state at the window's end)
  EXPECT_NE(differing(state(s), first), 0u);
  s.restoreState(start);
  window(s, 1.0);  // iteration 2: the forces of iteration 0 again
  EXPECT_GT(s.brokenBonds(), brokenAtStart);  // bonds broke inside the window
  EXPECT_EQ(differing(state(s), first), 0u);
  // And the next window from there runs as it would have.
  s.saveState(start);
  window(s, 1.0);
  const auto next = state(s);
  s.restoreState(start);
  window(s, 1.0);
  EXPECT_EQ(differing(state(s), next), 0u);
}
