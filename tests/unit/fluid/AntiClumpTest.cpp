// The anti-clump term of Monaghan (2000), paper Eqs. (51)-(52), AntiClump_Monaghan2000.hpp,
// on a pair closer than Δp, against the formula evaluated by hand:
//   a_i = −m_j (P_i/ρ_i² + P_j/ρ_j² + R_ij) ∇_i W_ij,
//   R_ij = (v_max/c_s)² |P_i/ρ_i² + P_j/ρ_j²| (W_ij / W(Δp))^n,
// compressed (P > 0) and stretched (P < 0: R stays repulsive), for the unrolled n = 4 and the
// general exponent. The momentum tests (PairForceTest) see only its symmetry.
#include <gtest/gtest.h>

#include <cmath>

#include "KernelByHand.hpp"
#include "fluid_sph/FluidSolver.hpp"

using namespace sphdem::fluid;
using namespace sphdem::fluid::test;

class AntiClump : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(AntiClump, PairCloserThanTheSpacingMatchesEquations51And52ByHand) {
  const std::string kernel = std::get<0>(GetParam());
  const int n = std::get<1>(GetParam());
  const double rho0 = 1000.0, dp = 0.01, r = 0.6 * dp;
  for (double compression : {+0.01, -0.005}) {
    SCOPED_TRACE("ρ/ρ0 − 1 = " + std::to_string(compression));
    FluidParams p;
    p.spacing = dp;
    p.kernel = kernel;
    p.referenceVelocity = 1.0;
    p.soundSpeedFactor = 10.0;  // c_s = 10 v_max: (v_max/c_s)² = 0.01 (Eq. 52)
    p.dynamicViscosity = 0.0;   // the pressure and anti-clump terms alone
    p.antiClumpExponent = n;
    const double rhoA = rho0 * (1 + compression), rhoB = rho0 * (1 + 0.8 * compression);
    ParticleSet ps;
    ps.add(Kind::Fluid, 0.0, 0.0, rhoA, 0.0, 0.1, 0);
    ps.add(Kind::Fluid, r, 0.0, rhoB, 0.0, 0.1, 1);
    const FluidSolver s(p, {0.0, 0.0}, ps);
    const ParticleSet& q = s.particles();
    const std::size_t a = q.id[0] == 0 ? 0 : 1;
    const KernelByHand k{kernel, p.h()};
    const double B = rho0 * 10.0 * 10.0 / 7.0;  // Eq. (47) with γ = 7: B = ρ0 c_s² / γ
    const double pA = B * (std::pow(rhoA / rho0, 7) - 1), pB = B * (std::pow(rhoB / rho0, 7) - 1);
    const double pij = pA / (rhoA * rhoA) + pB / (rhoB * rhoB);
    const double R = 0.01 * std::fabs(pij) * std::pow(k.w(r) / k.w(dp), n);
    const double expected = -0.1 * (pij + R) * k.f(r) * (0.0 - r);
    // R is a sizeable part of the force (W(0.6 Δp)/W(Δp) ≈ 1.9: R/|P term| ≈ 0.14 for n = 4),
    // so a wrong prefactor (v_max/c_s instead of its square: ×10), exponent or W(Δp) shows.
    ASSERT_GT(R, 0.05 * std::fabs(pij));
    // A handful of roundings in another order (pow against repeated products): 1e-12 relative.
    EXPECT_NEAR(q.ax[a], expected, 1e-12 * std::fabs(expected));
    EXPECT_EQ(q.ay[a], 0.0);  // the pair lies along x
    EXPECT_NEAR(q.ax[1 - a] * q.m[1 - a], -q.ax[a] * q.m[a], 1e-14 * std::fabs(q.ax[a] * 0.1));
  }
}

INSTANTIATE_TEST_SUITE_P(Registry, AntiClump,
                         ::testing::Combine(::testing::ValuesIn(kernelNames()),
                                            ::testing::Values(4, 3)),
                         [](const auto& param) {
                           return std::get<0>(param.param) + "_n" +
                                  std::to_string(std::get<1>(param.param));
                         });
