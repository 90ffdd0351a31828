// XSPH (Monaghan 1989, paper Eq. 53, Xsph_Monaghan1989.hpp) and the continuity equation
// (Eq. 41) on three particles, against the equations evaluated by hand: two fluid particles
// with known velocities and densities and a wall particle near one of them. The momentum tests
// (PairForceTest) cannot see XSPH at all: it moves positions, not momentum.
#include <gtest/gtest.h>

#include <cmath>

#include "KernelByHand.hpp"
#include "fluid_sph/FluidSolver.hpp"

using namespace sphdem::fluid;
using namespace sphdem::fluid::test;

namespace {
std::size_t indexOf(const ParticleSet& ps, std::int64_t id) {
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.id[i] == id) return i;
  ADD_FAILURE() << "no particle " << id;
  return 0;
}
}  // namespace

class Xsph : public ::testing::TestWithParam<std::string> {};

TEST_P(Xsph, DisplacementAndDensityRateMatchEquations53And41ByHand) {
  FluidParams p;
  p.spacing = 0.01;
  p.kernel = GetParam();
  p.referenceVelocity = 1.0;
  p.xsphEpsilon = 0.5;
  ParticleSet ps;
  ps.add(Kind::Fluid, 0.0, 0.0, 1002.0, 0.0, 0.10, 0);           // A
  ps.add(Kind::Fluid, 0.006, 0.008, 998.0, 0.0, 0.12, 1);        // B, 1 Δp from A
  ps.add(Kind::Boundary, -0.002, -0.007, 1000.0, 0.0, 0.05, 2);  // W, a wall particle
  ps.vx[0] = 0.3, ps.vy[0] = -0.1, ps.vx[1] = -0.2, ps.vy[1] = 0.4;
  FluidSolver s(p, {0.0, 0.0}, ps);
  const double mW = 0.05;
  // The step's first half kick, v^{n+1/2} = v^n + dt/2 a^n, from the forces at the start (the
  // same operations as the solver's, so the same bits): XSPH and Dρ/Dt are taken at x^n,
  // v^{n+1/2}.
  const double dt = 1e-4;
  const ParticleSet& q0 = s.particles();
  const std::size_t a0 = indexOf(q0, 0), b0 = indexOf(q0, 1);
  const double vxA = q0.vx[a0] + 0.5 * dt * q0.ax[a0], vyA = q0.vy[a0] + 0.5 * dt * q0.ay[a0];
  const double vxB = q0.vx[b0] + 0.5 * dt * q0.ax[b0], vyB = q0.vy[b0] + 0.5 * dt * q0.ay[b0];
  ASSERT_NE(q0.ax[a0], 0.0);  // A does feel B and the wall
  s.step(dt);
  const ParticleSet& q = s.particles();
  const std::size_t a = indexOf(q, 0), b = indexOf(q, 1);
  const KernelByHand k{GetParam(), p.h()};
  const double rAB = 0.01, rAW = std::hypot(0.002, 0.007);
  // Eq. (53): δv_i = ε Σ_j m_j (v_j − v_i) W_ij / ρ̄_ij over fluid neighbours (not the wall).
  const double wAB = 0.5 * k.w(rAB) / (0.5 * (1002.0 + 998.0));
  const double xsxA = wAB * 0.12 * (vxB - vxA), xsyA = wAB * 0.12 * (vyB - vyA);
  const double xsxB = wAB * 0.10 * (vxA - vxB);
  // Two products and a quotient in another order: 1e-14 relative. Counting the wall would add
  // ε m_W W_AW (0 − v_A) / ρ̄ (a sizeable term: asserted below); a wrong ε or ρ̄ is a factor.
  EXPECT_NEAR(q.xsx[a], xsxA, 1e-14 * std::fabs(xsxA));
  EXPECT_NEAR(q.xsy[a], xsyA, 1e-14 * std::fabs(xsyA));
  EXPECT_NEAR(q.xsx[b], xsxB, 1e-14 * std::fabs(xsxB));
  ASSERT_GT(mW * k.w(rAW), 0.2 * 0.12 * k.w(rAB));  // the wall term would show
  // The drift: x^{n+1} = x^n + dt (v^{n+1/2} + δv).
  EXPECT_NEAR(q.x[a], 0.0 + dt * (vxA + xsxA), 1e-15 * 0.01);
  EXPECT_NEAR(q.y[a], 0.0 + dt * (vyA + xsyA), 1e-15 * 0.01);
  // Eq. (41): Dρ_i/Dt = Σ_j m_j v_ij · ∇_i W_ij over every neighbour, the wall (v = 0) too.
  const double drhoA = 0.12 * k.f(rAB) * ((vxA - vxB) * -0.006 + (vyA - vyB) * -0.008) +
                       mW * k.f(rAW) * (vxA * 0.002 + vyA * 0.007);
  const double scale = 0.12 * std::fabs(k.f(rAB)) * 0.01 * std::hypot(vxA - vxB, vyA - vyB) +
                       mW * std::fabs(k.f(rAW)) * rAW * std::hypot(vxA, vyA);
  EXPECT_NEAR(q.drho[a], drhoA, 1e-13 * scale);  // two terms, a few roundings each
  EXPECT_NEAR(q.rho[a], 1002.0 + dt * drhoA, 1e-12 * 1002.0);
}

INSTANTIATE_TEST_SUITE_P(Registry, Xsph, ::testing::ValuesIn(kernelNames()));
