// What the coupling adapter relies on: external forces by id, the interface particle list
// (changes when bonds break), and bad input to both.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "SolidTestUtil.hpp"
#include "common/Error.hpp"
#include "solid_dem/coupled/CoupledRun.hpp"
#include "solid_dem/solver/Solver.hpp"

using namespace sphdem::solid;
using namespace sphdem::solid::test;

TEST(CouplingApi, ExternalForceAcceleratesAFreeDisc) {
  SolidConfig c = twoDiscs(false);
  Solver s(c, {0, 0});
  const std::vector<std::int64_t> ids{1};
  const std::vector<double> fx{0.0}, fy{2.0};
  s.setExternalForces(ids, fx, fy);
  const double dt = s.stableTimeStep();
  for (int k = 0; k < 10; ++k) s.step(dt);  // held constant over the window
  // Eq. 14: v = F/m t exactly for a constant force from rest.
  EXPECT_NEAR(s.particles().vy[1], 2.0 / s.particles().mass[1] * 10 * dt, 1e-12);
  EXPECT_DOUBLE_EQ(s.particles().vy[0], 0.0);
  s.clearExternalForces();
  const double v = s.particles().vy[1];
  s.step(dt);
  EXPECT_DOUBLE_EQ(s.particles().vy[1], v);
}

TEST(CouplingApi, BadExternalForcesAreRefused) {
  SolidConfig c = twoDiscs();
  Solver s(c, {0, 0});
  const std::vector<std::int64_t> bad{7};
  const std::vector<double> one{1.0}, two{1.0, 2.0};
  try {
    s.setExternalForces(bad, one, one);
    FAIL() << "no error";
  } catch (const sphdem::UserError& e) {
    EXPECT_NE(std::string(e.what()).find("id 7"), std::string::npos) << e.what();
  }
  const std::vector<std::int64_t> ok{0};
  EXPECT_THROW(s.setExternalForces(ok, one, two), sphdem::UserError);
}

TEST(CouplingApi, InterfaceIsTheSurfaceAndGrowsWhenBondsBreak) {
  SolidConfig c = aluminium();
  BodyConfig b;
  b.size = {0.01, 0.006196};  // 7 rows of 10/9 discs
  b.radius = kR;
  c.bodies.push_back(b);
  BoundaryConfig clamp;
  clamp.min = {-1, -1};
  clamp.max = {2.2 * kR, 1};
  c.boundaries = {clamp, velocityNearest(0.01, 0.0, 0.0, -2.0)};  // tear the corner off
  Solver s(c, {0, 0});
  InterfaceParticles view;
  s.interfaceParticles(view);
  const std::size_t n = s.particles().size();
  std::size_t interior = 0;
  for (std::size_t i = 0; i < n; ++i) interior += s.intactBonds(i) == 6;
  EXPECT_EQ(view.ids.size(), n - interior);
  EXPECT_GT(interior, 0u);
  EXPECT_EQ(view.x.size(), view.ids.size());
  EXPECT_EQ(view.radius.size(), view.ids.size());
  const double dt = s.stableTimeStep();
  while (s.brokenBonds() == 0 && s.steps() < 100000) s.step(dt);
  for (int k = 0; k < 2000; ++k) s.step(dt);
  ASSERT_GT(s.brokenBonds(), 0);
  InterfaceParticles after;
  s.interfaceParticles(after);
  std::size_t interiorAfter = 0;
  for (std::size_t i = 0; i < n; ++i) interiorAfter += s.intactBonds(i) == 6;
  EXPECT_EQ(after.ids.size(), n - interiorAfter);
  EXPECT_GE(after.ids.size(), view.ids.size());
}

// The adapter's subcycling: a window is split into equal steps no longer than the stable step
// (the breaking gate, window 1e-5 s and stable step 2.344e-6 s, blew up with four full steps and
// a 0.62e-6 s remainder in every window).
TEST(CouplingApi, WindowIsSplitIntoEqualStablesteps) {
  for (double stable : {2.344e-6, 2.532e-6, 2.0e-6, 1.0e-5, 3.0e-5}) {
    const double window = 1.0e-5;
    double remaining = window;
    std::vector<double> steps;
    while (remaining > 1e-18 && steps.size() < 100) {
      const double dt = coupledSubstep(remaining, stable);
      steps.push_back(dt);
      remaining -= dt;
    }
    const auto n = static_cast<std::size_t>(std::ceil(window / stable - 1e-9));
    ASSERT_EQ(steps.size(), n) << "stable " << stable;
    for (double dt : steps) {
      EXPECT_LE(dt, stable * (1 + 1e-12));
      EXPECT_NEAR(dt, window / static_cast<double>(n), 1e-12 * window);
    }
  }
  EXPECT_EQ(coupledSubstep(0.0, 1e-6), 0.0);
}
