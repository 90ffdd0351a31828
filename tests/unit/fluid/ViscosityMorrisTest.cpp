// The magnitude of the laminar viscosity of Morris, Fox & Zhu (1997), paper Eq. (50),
// Viscosity_Morris1997.hpp (the momentum tests in PairForceTest see only its symmetry):
//  - two particles: the solver's acceleration is Eqs. (48) + (50) evaluated by hand;
//  - a lattice in the shear flow v_x = U + b y + a y² (∇²v_x = 2a): Morris' operator
//    approximates μ ∇²v / ρ, so the interior particles accelerate at 2 a μ / ρ0 within the
//    discretisation error derived below.
#include <gtest/gtest.h>

#include <cmath>

#include "KernelByHand.hpp"
#include "fluid_sph/FluidSolver.hpp"

using namespace sphdem::fluid;
using namespace sphdem::fluid::test;

namespace {

FluidParams viscousParams(const std::string& kernel, double ratio, double mu) {
  FluidParams p;
  p.spacing = 0.01;
  p.smoothingRatio = ratio;
  p.kernel = kernel;
  p.referenceVelocity = 1.0;  // c_s = 10 m/s
  p.dynamicViscosity = mu;
  p.antiClump = false;  // Eqs. (48) and (50) alone (AntiClumpTest has Eq. 51-52)
  return p;
}

std::size_t indexOf(const ParticleSet& ps, std::int64_t id) {
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.id[i] == id) return i;
  ADD_FAILURE() << "no particle " << id;
  return 0;
}

}  // namespace

class ViscosityMorris : public ::testing::TestWithParam<std::string> {};

TEST_P(ViscosityMorris, TwoParticlesMatchEquations48And50ByHand) {
  // Honey-like μ = 1 Pa s, so that the viscous term is as large as the pressure term of the
  // slightly compressed pair (both ~10 m/s² here); different masses and densities.
  const double mu = 1.0, rho0 = 1000.0;
  const FluidParams p = viscousParams(GetParam(), 1.25, mu);
  ParticleSet ps;
  ps.add(Kind::Fluid, 0.0, 0.0, 1001.0, 0.0, 0.11, 0);
  ps.add(Kind::Fluid, 0.007, 0.004, 999.5, 0.0, 0.09, 1);
  ps.vx[0] = 0.5, ps.vy[0] = 0.1, ps.vx[1] = -0.2, ps.vy[1] = -0.3;
  FluidSolver s(p, {0.0, 0.0}, ps);
  const ParticleSet& q = s.particles();
  const KernelByHand k{GetParam(), p.h()};
  const double c = 10.0, B = rho0 * c * c / 7.0;  // Eqs. (46)-(47), γ = 7
  const std::size_t a = indexOf(q, 0), b = indexOf(q, 1);
  const double dx = -0.007, dy = -0.004, r2 = dx * dx + dy * dy, f = k.f(std::sqrt(r2));
  const double rhoA = 1001.0, rhoB = 999.5;
  const double pA = B * (std::pow(rhoA / rho0, 7) - 1), pB = B * (std::pow(rhoB / rho0, 7) - 1);
  // Eq. (48): −m_j (P_i/ρ_i² + P_j/ρ_j²) ∇_i W; Eq. (50): m_j 2μ (r·∇W) v_ij / (ρ_i ρ_j
  // (r² + 0.01 h²)), with r·∇W = f r².
  const double pressure = -(pA / (rhoA * rhoA) + pB / (rhoB * rhoB)) * f;
  const double viscous = 2 * mu * f * r2 / (rhoA * rhoB * (r2 + 0.01 * p.h() * p.h()));
  const double axA = 0.09 * (pressure * dx + viscous * (0.5 - -0.2));
  const double ayA = 0.09 * (pressure * dy + viscous * (0.1 - -0.3));
  const double axB = 0.11 * (pressure * -dx + viscous * (-0.2 - 0.5));
  ASSERT_GT(std::fabs(viscous * 0.7), 0.5 * std::fabs(pressure * dx));  // the viscous term counts
  // Both evaluate the same formula in other orders: a few roundings (1e-16 each) of terms of
  // the size of the result; 1e-12 relative. A wrong factor anywhere in Eq. (50) is ~0.3 or more.
  EXPECT_NEAR(q.ax[a], axA, 1e-12 * std::fabs(axA));
  EXPECT_NEAR(q.ay[a], ayA, 1e-12 * std::fabs(ayA));
  EXPECT_NEAR(q.ax[b], axB, 1e-12 * std::fabs(axB));
}

TEST_P(ViscosityMorris, ShearFlowOnALatticeAcceleratesAtMuLaplacianOverRho) {
  // 21 × 21 particles at Δp = 1 cm, ρ = ρ0 (so P = 0: viscosity alone), h = 1.5 Δp (the
  // paper's largest ratio, where the lattice sums are closest to their integrals).
  const double mu = 1e-3, rho0 = 1000.0, dp = 0.01;
  const double U = 0.05, bShear = 2.0, aCurv = 50.0;  // v_x = U + b y + a y² [m/s]
  const FluidParams p = viscousParams(GetParam(), 1.5, mu);
  ParticleSet ps;
  const int n = 21;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double y = j * dp;
      ps.add(Kind::Fluid, i * dp, y, rho0, 0.0, rho0 * dp * dp, j * n + i);
      ps.vx.back() = U + bShear * y + aCurv * y * y;
    }
  FluidSolver s(p, {0.0, 0.0}, ps);
  const ParticleSet& q = s.particles();
  // The continuum: with r·∇W = (dW/dr) r and ∫ (dW/dr) r² dr = −2∫ W r dr = −1/π, Morris'
  // sum tends to μ ∇²v_x / ρ0 = 2 a μ / ρ0 (the odd terms of b y cancel on the lattice).
  // Discretisation, for an interior particle (its whole support, 2h = 3Δp, in the lattice):
  //  - the guard r² / (r² + 0.01 h²) lowers every term, by at most 0.01 h² / (Δp² + 0.01 h²)
  //    = 2.2 % (nearest neighbour at r = Δp): the sum lies within [−2.2 %, 0] of it;
  //  - the lattice sum of the kernel's second moment against its integral: at h = 1.5 Δp
  //    the lattice partition of unity Σ Δp² W errs by 0.5 % (Wendland; KernelTest), and the
  //    second moment alike; allow ±1 %.
  // So a_x / (2 a μ / ρ0) ∈ [0.978 · 0.99, 1.01]; measured 0.985 (Wendland), 0.995 (cubic
  // spline). Measured with Eq. (50) perturbed: μ for 2μ gives 0.49, a guard of 0.1 h² 0.89
  // and 0.91.
  const double expected = 2 * aCurv * mu / rho0;
  int interior = 0;
  double lo = 1e300, hi = -1e300;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const auto ix = q.id[i] % n, iy = q.id[i] / n;
    if (ix < 3 || ix > n - 4 || iy < 3 || iy > n - 4) continue;
    ++interior;
    const double ratio = q.ax[i] / expected;
    lo = std::min(lo, ratio), hi = std::max(hi, ratio);
    EXPECT_EQ(q.ay[i], 0.0);  // v_y = 0 and P = 0: nothing acts across the flow
  }
  ASSERT_EQ(interior, (n - 6) * (n - 6));
  EXPECT_GE(lo, 0.978 * 0.99) << GetParam();
  EXPECT_LE(hi, 1.01) << GetParam();
  // Every interior particle has the same neighbourhood, and the odd terms (U, b y, 2 a y_i δy)
  // cancel between mirror neighbours to round-off (~1e-13 of the result here): one value.
  EXPECT_LT(hi - lo, 1e-9) << "the interior should see one value, up to round-off";
}

INSTANTIATE_TEST_SUITE_P(Registry, ViscosityMorris, ::testing::ValuesIn(kernelNames()));
