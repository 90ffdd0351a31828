// A solver saved mid-run and restored into a fresh solver of the same case continues bit for
// bit: bonds breaking, contacts with shear history and the damping included.
#include <gtest/gtest.h>

#include "SolidTestUtil.hpp"
#include "common/Error.hpp"
#include "common/checkpoint/StateArchive.hpp"
#include "solid_dem/solver/Solver.hpp"
#include "tests/support/TempDir.hpp"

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
  // The bottom-right disc is torn off: bonds break and contacts form, so the break record and
  // the contact list with its shear history are part of the state.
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
  v.push_back(static_cast<double>(s.brokenBonds()));
  v.push_back(static_cast<double>(s.contactPairs()));
  return v;
}
}  // namespace

TEST(SolidCheckpoint, RestoredSolverContinuesBitForBit) {
  const SolidConfig c = tearingPlate();
  Solver a(c, {0, -9.81});
  for (int k = 0; k < 150; ++k) a.step(a.stableTimeStep());
  checkpoint::StateArchive saved;
  a.saveState(saved);
  const testutil::TempDir tmp("sphdem_solid_checkpoint");
  const std::string path = tmp.file("checkpoint.h5");
  saved.write(path);
  for (int k = 0; k < 150; ++k) a.step(a.stableTimeStep());

  Solver b(c, {0, -9.81});
  b.restoreState(checkpoint::StateArchive::read(path));
  for (int k = 0; k < 150; ++k) b.step(b.stableTimeStep());
  EXPECT_GT(a.brokenBonds(), 0);  // the break path was exercised
  EXPECT_EQ(a.steps(), b.steps());
  const auto sa = state(a), sb = state(b);
  ASSERT_EQ(sa.size(), sb.size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < sa.size(); ++i) differing += sa[i] != sb[i];
  EXPECT_EQ(differing, 0u);
  ASSERT_TRUE(a.firstBreak() && b.firstBreak());
  EXPECT_EQ(a.firstBreak()->bond, b.firstBreak()->bond);
  EXPECT_EQ(a.firstBreak()->time, b.firstBreak()->time);
}

TEST(SolidCheckpoint, ACheckpointOfAnotherCaseIsRefused) {
  Solver a(tearingPlate(), {0, -9.81});
  checkpoint::StateArchive saved;
  a.saveState(saved);
  SolidConfig other = tearingPlate();
  other.bodies[0].size = {0.03, 0.01};
  Solver b(other, {0, -9.81});
  EXPECT_THROW(b.restoreState(saved), IoError);
}
