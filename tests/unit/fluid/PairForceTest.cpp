// Newton's third law in the SPH pair forces (Eqs. 48, 50-52): momentum is conserved to
// round-off in a box of fluid with no walls and no gravity, two particles feel equal and
// opposite forces, and structure particles receive exactly the reaction of what they exert.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fluid_sph/FluidSolver.hpp"

using namespace sphdem::fluid;

namespace {

FluidParams freeParams(const std::string& kernel) {
  FluidParams p;
  p.spacing = 0.01;
  p.kernel = kernel;
  p.referenceVelocity = 1.0;  // c_s = 10 m/s
  p.dynamicViscosity = 1e-2;  // larger than water so the viscous term matters in the balance
  p.xsphEpsilon = 0.5;
  p.sortInterval = 3;         // exercise the re-sorting
  return p;
}

// A jittered nx × ny block with random velocities and densities (fixed seed).
ParticleSet jitteredBlock(int nx, int ny, double dp, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ParticleSet ps;
  std::int64_t id = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double rho = 1000.0 * (1.0 + 0.005 * u(gen));
      ps.add(Kind::Fluid, (i + 0.2 * u(gen)) * dp, (j + 0.2 * u(gen)) * dp, rho, 0.0,
             1000.0 * dp * dp, id++);
      ps.vx.back() = 0.3 * u(gen);
      ps.vy.back() = 0.3 * u(gen);
    }
  return ps;
}

}  // namespace

class EveryKernelPairs : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryKernelPairs, MomentumConservedInFreeBox) {
  FluidSolver s(freeParams(GetParam()), {0.0, 0.0}, jitteredBlock(16, 12, 0.01, 7));
  const auto p0 = s.totalMomentum();
  double scale = 0;  // Σ m |v|: the size of the terms whose round-off could show
  for (std::size_t i = 0; i < s.particles().size(); ++i)
    scale += s.particles().m[i] * std::hypot(s.particles().vx[i], s.particles().vy[i]);
  for (int k = 0; k < 40; ++k) s.step(0.5 * s.stableTimeStep());
  const auto p1 = s.totalMomentum();
  // Each pair contributes +g and −g bitwise; only the summation order differs, so the total
  // changes by round-off: ~1e-16 per term × 192 particles × ~20 neighbours × 80 half-kicks,
  // i.e. well under 1e-11 of Σ m|v|. A one-sided term (e.g. a missing m_j) gives ~1e-2.
  EXPECT_LT(std::fabs(p1[0] - p0[0]), 1e-11 * scale);
  EXPECT_LT(std::fabs(p1[1] - p0[1]), 1e-11 * scale);
  // The test is not vacuous: the particles did move and interact.
  double moved = 0;
  for (std::size_t i = 0; i < s.particles().size(); ++i)
    moved = std::max(moved, std::fabs(s.particles().ax[i]));
  EXPECT_GT(moved, 1.0);
}

TEST_P(EveryKernelPairs, TwoParticlesFeelEqualAndOppositeForces) {
  ParticleSet ps;
  ps.add(Kind::Fluid, 0.0, 0.0, 1002.0, 0.0, 0.11, 0);
  ps.add(Kind::Fluid, 0.007, 0.004, 999.0, 0.0, 0.09, 1);  // different masses and densities
  ps.vx[0] = 0.2, ps.vy[1] = -0.1;
  FluidSolver s(freeParams(GetParam()), {0.0, 0.0}, ps);
  const ParticleSet& q = s.particles();
  const double fx0 = q.m[0] * q.ax[0], fx1 = q.m[1] * q.ax[1];
  const double fy0 = q.m[0] * q.ay[0], fy1 = q.m[1] * q.ay[1];
  ASSERT_GT(std::fabs(fx0), 0.0);
  // m_i (m_j g_ij) against m_j (m_i g_ji) with g_ji = −g_ij: two roundings apart.
  EXPECT_NEAR(fx0, -fx1, 1e-14 * std::fabs(fx0));
  EXPECT_NEAR(fy0, -fy1, 1e-14 * std::fabs(fy0));
}

TEST_P(EveryKernelPairs, StructureParticlesGetTheReaction) {
  FluidSolver s(freeParams(GetParam()), {0.0, 0.0}, jitteredBlock(12, 10, 0.01, 11));
  // A short row of structure particles through the block, moving.
  std::vector<std::int64_t> ids{101, 102, 103, 104};
  std::vector<double> x{0.03, 0.045, 0.06, 0.075}, y(4, 0.047), vx(4, 0.1), vy(4, -0.05),
      r(4, 0.0025);
  s.setStructureParticles(ids, x, y, vx, vy, r);
  s.step(0.5 * s.stableTimeStep());
  std::vector<double> fx, fy;
  s.structureForces(fx, fy);
  ASSERT_EQ(fx.size(), 4u);
  double sfx = 0, sfy = 0, ffx = 0, ffy = 0, scale = 0;
  for (std::size_t k = 0; k < 4; ++k) sfx += fx[k], sfy += fy[k];
  const ParticleSet& q = s.particles();
  for (std::size_t i = 0; i < q.size(); ++i)
    if (q.kind[i] == static_cast<std::int32_t>(Kind::Fluid)) {
      ffx += q.m[i] * q.ax[i], ffy += q.m[i] * q.ay[i];
      scale += q.m[i] * std::hypot(q.ax[i], q.ay[i]);
    }
  ASSERT_GT(std::hypot(sfx, sfy), 1e-3 * scale);  // the structure does feel the fluid
  // Fluid–fluid pairs cancel; what remains of the fluid's total force is exactly minus the
  // structure's, up to round-off (1e-12 of Σ m|a|).
  EXPECT_NEAR(ffx, -sfx, 1e-12 * scale);
  EXPECT_NEAR(ffy, -sfy, 1e-12 * scale);
  // The second call starts a new window.
  s.structureForces(fx, fy);
  EXPECT_EQ(fx[0], 0.0);
}

// The fluid's own sum of what the structure did to it (takeStructureReaction) is the third-law
// partner of structureForces(); and when fracture changes the interface set, the structure
// particles are replaced, not refused.
TEST_P(EveryKernelPairs, ReactionSumAndChangingInterfaceSet) {
  FluidSolver s(freeParams(GetParam()), {0.0, 0.0}, jitteredBlock(12, 10, 0.01, 5));
  const std::size_t fluid = s.particles().size();
  std::vector<std::int64_t> ids{7, 8, 9};
  std::vector<double> x{0.03, 0.045, 0.06}, y(3, 0.047), vx(3, 0.1), vy(3, 0.0), r(3, 0.0025);
  s.setStructureParticles(ids, x, y, vx, vy, r);
  for (int k = 0; k < 5; ++k) s.step(0.5 * s.stableTimeStep());
  std::vector<double> fx, fy;
  s.structureForces(fx, fy);
  const auto reaction = s.takeStructureReaction();
  double sfx = fx[0] + fx[1] + fx[2], sfy = fy[0] + fy[1] + fy[2];
  const double scale = std::hypot(sfx, sfy);
  ASSERT_GT(scale, 0.0);
  // Pairwise equal and opposite, summed in another order: round-off only (1e-12 relative).
  EXPECT_NEAR(reaction[0], -sfx, 1e-12 * scale);
  EXPECT_NEAR(reaction[1], -sfy, 1e-12 * scale);

  // A bond broke: particle 8 left the interface, 10 and 11 joined it.
  std::vector<std::int64_t> ids2{7, 9, 10, 11};
  std::vector<double> x2{0.03, 0.06, 0.07, 0.08}, y2(4, 0.05), v2(4, 0.0), r2(4, 0.0025);
  s.setStructureParticles(ids2, x2, y2, v2, v2, r2);
  EXPECT_EQ(s.structureIds(), ids2);
  EXPECT_EQ(s.particles().size(), fluid + 4);
  EXPECT_EQ(s.particles().count(Kind::Structure), 4u);
  s.step(0.5 * s.stableTimeStep());
  s.structureForces(fx, fy);
  ASSERT_EQ(fx.size(), 4u);
  const auto reaction2 = s.takeStructureReaction();
  const double sum2 = fx[0] + fx[1] + fx[2] + fx[3];
  EXPECT_NEAR(reaction2[0], -sum2, 1e-12 * std::max(std::fabs(sum2), 1e-9));
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryKernelPairs, ::testing::ValuesIn(kernelNames()));
