// Shepard-normalised density summation, paper Eq. (43) (density = "shepard"):
//   ρ_i = Σ_j m_j W_ij / Σ_j (m_j/ρ_j) W_ij,   the particle itself included, ρ_j the previous
// densities. On a uniform lattice with m = ρ0 Δp² it gives ρ0 at every particle, the free
// surface and the corners included, where a plain summation Σ m_j W_ij falls to 60-64 % of
// ρ0 (the normalisation is what the test sees); and one particle's density
// perturbed changes its neighbours' by the amount the formula gives.
#include <gtest/gtest.h>

#include <cmath>

#include "KernelByHand.hpp"
#include "fluid_sph/FluidSolver.hpp"

using namespace sphdem::fluid;
using namespace sphdem::fluid::test;

namespace {
constexpr double kRho0 = 1000.0, kDp = 0.01;
constexpr int kNx = 12, kNy = 10;

FluidParams shepardParams(const std::string& kernel) {
  FluidParams p;
  p.spacing = kDp;
  p.kernel = kernel;
  p.density = "shepard";
  p.referenceVelocity = 1.0;
  return p;
}

// kNx × kNy fluid particles at Δp (id = j kNx + i), ρ0, m = ρ0 Δp²; with `wall`, two layers
// of wall particles at Δp/2 below it (as Geometry.cpp lays them), mass 0.56 ρ0 Δp².
ParticleSet lattice(bool wall) {
  ParticleSet ps;
  for (int j = 0; j < kNy; ++j)
    for (int i = 0; i < kNx; ++i)
      ps.add(Kind::Fluid, i * kDp, j * kDp, kRho0, 0.0, kRho0 * kDp * kDp, j * kNx + i);
  if (wall)
    for (int layer = 0; layer < 2; ++layer)
      for (int i = -4; i < 2 * kNx + 4; ++i)
        ps.add(Kind::Boundary, (i + 0.5) * 0.5 * kDp - 0.25 * kDp, -0.75 * kDp - layer * 0.5 * kDp,
               kRho0, 0.0, 0.56 * kRho0 * kDp * kDp, 10000 + layer * 1000 + i);
  return ps;
}
}  // namespace

class ShepardDensity : public ::testing::TestWithParam<std::string> {};

TEST_P(ShepardDensity, UniformLatticeGivesTheReferenceDensityEverywhere) {
  for (bool wall : {false, true}) {
    SCOPED_TRACE(wall ? "on a wall" : "free");
    const FluidSolver s(shepardParams(GetParam()), {0.0, 0.0}, lattice(wall));
    const ParticleSet& q = s.particles();
    // Every m_j/ρ_j is Δp² (fluid) or the wall's m/ρ0, every m_j the same multiple of it, so
    // the quotient is ρ0 exactly but for the round-off of two sums of ~30 terms (~1e-15).
    for (std::size_t i = 0; i < q.size(); ++i)
      if (q.kind[i] == 0) {
        EXPECT_NEAR(q.rho[i], kRho0, 1e-12 * kRho0) << "id " << q.id[i];
      }
    // The corner particle: what the normalisation corrects. Its plain sum Σ m_j W_ij (a
    // quarter of the support inside the lattice) is 0.64 ρ0 (Wendland), 0.60 ρ0 (cubic).
    const KernelByHand k{GetParam(), 1.25 * kDp};
    double plain = 0;
    for (int j = 0; j < kNy; ++j)
      for (int i = 0; i < kNx; ++i) plain += kRho0 * kDp * kDp * k.w(kDp * std::hypot(i, j));
    EXPECT_LT(plain, 0.7 * kRho0);
  }
}

TEST_P(ShepardDensity, OnePerturbedDensityChangesItsNeighboursAsEquation43Says) {
  // Particle k (interior) given ρ_k = (1 + δ) ρ0, its mass unchanged. Every other m_j/ρ_j is
  // Δp², so with S_i = Σ_j W_ij (self included):
  //   ρ_i = ρ0 S_i / (S_i − W_ik δ/(1 + δ))   for i ≠ k,   ρ_k = ρ0 S_k / (S_k − W(0) δ/(1 + δ)).
  const double delta = 0.05;
  const int ik = 5, jk = 4;
  const std::int64_t k = jk * kNx + ik;
  ParticleSet ps = lattice(false);
  ps.rho[static_cast<std::size_t>(k)] = (1 + delta) * kRho0;
  const FluidSolver s(shepardParams(GetParam()), {0.0, 0.0}, ps);
  const ParticleSet& q = s.particles();
  const KernelByHand w{GetParam(), 1.25 * kDp};
  int changed = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const int ix = static_cast<int>(q.id[i] % kNx), iy = static_cast<int>(q.id[i] / kNx);
    double sum = 0;
    for (int j = 0; j < kNy; ++j)
      for (int m = 0; m < kNx; ++m) sum += w.w(kDp * std::hypot(m - ix, j - iy));
    const double wik = w.w(kDp * std::hypot(ik - ix, jk - iy));
    const double expected = kRho0 * sum / (sum - wik * delta / (1 + delta));
    // The formula rearranged: round-off of sums of ~30 terms, 1e-12 relative. The change
    // itself is ~2e-4 to 1e-2 of ρ0: a denominator with the new densities, without the
    // particle itself, or with ρ_k's change dropped, misses it by far more.
    EXPECT_NEAR(q.rho[i], expected, 1e-12 * kRho0) << "id " << q.id[i];
    changed += std::fabs(expected - kRho0) > 1e-6 * kRho0 ? 1 : 0;
  }
  // k and its 20 lattice neighbours within 2h = 2.5 Δp changed measurably (the farthest, at
  // √5 Δp, by ~1e-5 of ρ0: 1e7 times the tolerance).
  EXPECT_EQ(changed, 21);
}

INSTANTIATE_TEST_SUITE_P(Registry, ShepardDensity, ::testing::ValuesIn(kernelNames()));
