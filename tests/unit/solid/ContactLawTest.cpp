// Linear contact (Eqs. 1–9): force values, slip limit, dashpot, and a disc settling on a wall.
#include <gtest/gtest.h>

#include <cmath>

#include "SolidTestUtil.hpp"
#include "solid_dem/models/Contact_Linear.hpp"
#include "solid_dem/solver/Solver.hpp"

using namespace sphdem::solid;
using namespace sphdem::solid::test;

TEST(ContactLinear, NormalForceIsStiffnessTimesOverlap) {
  Contact_Linear::Params p{1e7, 2e6, 0.5, 0.0, 0.0};
  double shear = 0;
  auto r = Contact_Linear::evaluate(p, 3e-6, 0.0, 0.0, 0.0, 1e-3, shear);
  EXPECT_DOUBLE_EQ(r.fn, 30.0);  // Eq. 2: 1e7 N/m × 3e-6 m
  EXPECT_DOUBLE_EQ(r.fs, 0.0);
  EXPECT_FALSE(r.sliding);
}

TEST(ContactLinear, ShearIsIncrementalAndLimitedByFriction) {
  Contact_Linear::Params p{1e7, 2e6, 0.5, 0.0, 0.0};
  double shear = 0;
  // Eqs. 3–5: each increment ΔU = 1e-6 m adds −K^s ΔU = −2 N.
  auto r = Contact_Linear::evaluate(p, 3e-6, 0.0, 1e-6, 0.0, 1e-3, shear);
  EXPECT_DOUBLE_EQ(r.fs, -2.0);
  r = Contact_Linear::evaluate(p, 3e-6, 0.0, 1e-6, 0.0, 1e-3, shear);
  EXPECT_DOUBLE_EQ(r.fs, -4.0);
  // Eq. 6: |F^s| ≤ μ F^n = 15 N; after 10 more increments it slides at exactly 15 N.
  for (int k = 0; k < 10; ++k) r = Contact_Linear::evaluate(p, 3e-6, 0.0, 1e-6, 0.0, 1e-3, shear);
  EXPECT_TRUE(r.sliding);
  EXPECT_DOUBLE_EQ(r.fs, -15.0);
  EXPECT_DOUBLE_EQ(shear, -15.0);
  // Reversing the motion unloads elastically from the slip limit.
  r = Contact_Linear::evaluate(p, 3e-6, 0.0, -1e-6, 0.0, 1e-3, shear);
  EXPECT_FALSE(r.sliding);
  EXPECT_DOUBLE_EQ(r.fs, -13.0);
}

TEST(ContactLinear, DashpotFollowsEq7AndNeverPulls) {
  Contact_Linear::Params p{1e7, 2e6, 0.5, 0.2, 0.0};
  double shear = 0;
  const double m = 1e-3, rate = 0.01;
  auto r = Contact_Linear::evaluate(p, 3e-6, rate, 0.0, 0.0, m, shear);
  EXPECT_NEAR(r.fn, 30.0 + 2 * 0.2 * std::sqrt(m * 1e7) * rate, 1e-12);  // Eq. 7
  // Separating fast: spring + dashpot would be negative; the contact does not pull.
  r = Contact_Linear::evaluate(p, 3e-6, -1.0, 0.0, 0.0, m, shear);
  EXPECT_DOUBLE_EQ(r.fn, 0.0);
}

TEST(ContactLinear, UnbondedPairPushesEqualAndOpposite) {
  SolidConfig c = twoDiscs(false);
  c.boundaries = {clampNearest(kR, kR), velocityNearest(3 * kR, kR, -0.01, 0.0)};
  Solver s(c, {0, 0});
  ASSERT_EQ(s.bonds().size(), 0u);
  const double dt = s.stableTimeStep();
  for (int k = 0; k < 100; ++k) s.step(dt);
  const double overlap = 99 * 0.01 * dt;  // positions the 100th force saw
  const auto& clamp = s.boundaries()[0].reaction;
  const auto& driver = s.boundaries()[1].reaction;
  EXPECT_NEAR(clamp[0], s.contactParams().kn * overlap, 1e-9 * s.contactParams().kn * overlap);
  EXPECT_DOUBLE_EQ(driver[0], -clamp[0]);
  EXPECT_DOUBLE_EQ(driver[1], -clamp[1]);
}

TEST(ContactLinear, DiscSettlesOnAWallAtOverlapMgOverK) {
  // A free disc touching a horizontal wall at y = 0, under gravity, with viscous damping: at
  // rest K^n U^n = m g. A soft contact (scale 1e-6) keeps the overlap well above round-off.
  SolidConfig c = aluminium();
  BodyConfig b;
  b.size = {2 * kR, 2 * kR};
  b.radius = kR;
  b.bonded = false;
  c.bodies.push_back(b);
  c.walls.push_back({"floor", {-1, 0}, {1, 0}});
  c.contact.stiffnessScale = 1e-6;
  c.damping.model = "viscous";
  Solver probe(c, {0, -9.81});
  const double m = probe.particles().mass[0];
  const double omega = std::sqrt(probe.contactParams().kn / m);
  c.damping.viscousRate = 2 * omega;  // critical for the disc on its contact spring
  Solver s(c, {0, -9.81});
  const double dt = s.stableTimeStep();
  for (int k = 0; k < 5000; ++k) s.step(dt);
  const double expected = m * 9.81 / s.contactParams().kn;
  // Critical damping decays as exp(−ω t): after ω t ≈ 200 only round-off is left.
  EXPECT_NEAR(-s.particles().uy[0], expected, 1e-6 * expected);
  EXPECT_NEAR(s.particles().ux[0], 0.0, 1e-15);
}
