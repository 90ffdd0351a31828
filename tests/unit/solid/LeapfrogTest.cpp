// Leapfrog (Eqs. 12–16) on an undamped two-particle bond: the discrete period, the conserved
// leapfrog energy, and the physical energy within the scheme's O((ωΔt)²) bound.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "SolidTestUtil.hpp"
#include "solid_dem/solver/Solver.hpp"

using namespace sphdem::solid;
using namespace sphdem::solid::test;

TEST(Leapfrog, TwoParticleSpringPeriodAndEnergy) {
  SolidConfig c = twoDiscs();
  Solver s(c, {0, 0});
  auto& p = s.state();
  const double v0 = 1e-3;  // each particle, apart: relative velocity 2 v0 along the bond
  p.vx[0] = -v0;
  p.vx[1] = v0;
  const double m = p.mass[0], mu = 0.5 * m, k = s.bondParams().kn;
  const double omega = std::sqrt(k / mu), dt = s.stableTimeStep();
  const double wdt = omega * dt;
  // Exact leapfrog frequency for a linear spring: cos(ω_d Δt) = 1 − (ωΔt)²/2 (ω_d > ω).
  const double omegaD = std::acos(1 - 0.5 * wdt * wdt) / dt;
  const double periodD = 2 * M_PI / omegaD, period = 2 * M_PI / omega;

  auto ext = [&] { return p.ux[1] - p.ux[0]; };
  auto vrel = [&] { return p.vx[1] - p.vx[0]; };
  const double e0 = 0.5 * mu * (2 * v0) * (2 * v0);
  std::vector<double> upCrossings;
  double maxShadowDrift = 0, maxEnergyError = 0;
  const int steps = static_cast<int>(12 * period / dt);
  for (int n = 0; n < steps; ++n) {
    const double x = ext(), vBefore = vrel();
    s.step(dt);
    const double vAfter = vrel();
    // The leapfrog invariant ½μ v_{n−½} v_{n+½} + ½ k x_n² (shadow energy) is exact.
    const double shadow = 0.5 * mu * vBefore * vAfter + 0.5 * k * x * x;
    maxShadowDrift = std::max(maxShadowDrift, std::abs(shadow - e0) / e0);
    const double vMid = 0.5 * (vBefore + vAfter);
    maxEnergyError = std::max(maxEnergyError, std::abs(0.5 * mu * vMid * vMid + 0.5 * k * x * x - e0) / e0);
    const double xNew = ext();
    if (x < 0 && xNew >= 0) upCrossings.push_back(s.time() - dt + dt * (-x) / (xNew - x));
  }
  ASSERT_GE(upCrossings.size(), 10u);
  const double measured = (upCrossings.back() - upCrossings.front()) /
                          static_cast<double>(upCrossings.size() - 1);
  // Linear interpolation of a crossing errs by O((ωΔt)² Δt); over ≥ 9 periods this is < 1e-3.
  EXPECT_NEAR(measured, periodD, 1e-3 * periodD);
  // Against the continuous period the scheme shortens it by (ωΔt)²/24 (plus the above).
  EXPECT_NEAR(measured, period, (wdt * wdt / 24 + 1e-3) * period);
  EXPECT_LT(measured, period);
  // Shadow energy: ½μ v_{-½} v_{½} = e0 at x0 = 0, then constant up to round-off.
  EXPECT_LT(maxShadowDrift, 1e-9);
  // Physical energy with the averaged velocity: bounded, within (ωΔt)²/2, no drift.
  EXPECT_LT(maxEnergyError, 0.5 * wdt * wdt);
}
