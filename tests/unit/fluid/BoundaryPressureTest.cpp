// boundary_pressure = "extrapolated" (Adami, Hu & Adams 2012, Eq. 27; FluidSolver.hpp):
//   P_b = max(0, Σ_f (P_f + ρ_f g · (x_b − x_f)) W_bf / Σ_f W_bf),   ρ_b = EOS⁻¹(P_b),
// in a hydrostatic column (water 0.06 m × 0.12 m in a tank of two-layer walls, Δp = 1 cm):
//  - at the hydrostatic start, every wall particle's pressure is ρ0 g (H − y_b), the depth of
//    the wall particle itself below the surface (0 above it), within the error derived below;
//  - after steps (the one-region step, whose boundary pass runs inside it), every wall
//    particle's pressure is the formula evaluated by hand on the state the step left.
#include <gtest/gtest.h>

#include <cmath>

#include "KernelByHand.hpp"
#include "fluid_sph/FluidSolver.hpp"

using namespace sphdem::fluid;
using namespace sphdem::fluid::test;

namespace {
constexpr double kG = 9.81, kRho0 = 1000.0, kH = 0.12, kDp = 0.01;

FluidParams column(const std::string& kernel) {
  FluidParams p;
  p.spacing = kDp;
  p.kernel = kernel;
  p.boundaryPressure = "extrapolated";
  p.artificialViscosity = 0.02;
  p.blocks.push_back({{0.0, 0.0}, {0.06, kH}, false});
  p.segments.push_back({{-0.02, 0.0}, {0.08, 0.0}, false});
  p.segments.push_back({{0.06, 0.0}, {0.06, 0.2}, false});
  p.segments.push_back({{0.0, 0.2}, {0.0, 0.0}, false});
  return p;
}

// The formula by hand, over every fluid particle (brute force), on the solver's current state.
// Returns {P_b, Σ|terms| W / Σ W (the scale of its round-off), Σ W}.
std::array<double, 3> extrapolatedByHand(const FluidSolver& s, std::size_t b) {
  const ParticleSet& q = s.particles();
  const KernelByHand k{s.kernel().name(), s.kernel().h()};
  double num = 0, den = 0, scale = 0;
  for (std::size_t f = 0; f < q.size(); ++f) {
    if (q.kind[f] != 0) continue;
    const double w = k.w(std::hypot(q.x[b] - q.x[f], q.y[b] - q.y[f]));
    const double term = q.p[f] + q.rho[f] * -kG * (q.y[b] - q.y[f]);  // g = (0, −g)
    num += term * w, den += w, scale += std::fabs(term) * w;
  }
  return {den > 0 ? std::max(0.0, num / den) : 0.0, den > 0 ? scale / den : 0.0, den};
}
}  // namespace

class ExtrapolatedWallPressure : public ::testing::TestWithParam<std::string> {};

TEST_P(ExtrapolatedWallPressure, IsTheHydrostaticPressureAtTheWallParticleAtTheStart) {
  const FluidSolver s(column(GetParam()), {0.0, -kG}, "column");
  const ParticleSet& q = s.particles();
  // The start: P_f = ρ0 g (H − y_f) and ρ_f = EOS⁻¹(P_f), so each term of the sum is
  //   P_f + ρ_f g (y_f − y_b) = ρ0 g (H − y_b) + (ρ_f − ρ0) g (y_f − y_b),
  // the wall's own depth but for the second part, which is at most (ρ_max − ρ0) g 2h
  // (|y_f − y_b| < 2h within the support), with ρ_max − ρ0 ≤ ρ0 g H / c_s² (Tait:
  // (1 + P/B)^{1/γ} ≤ 1 + P/(γB) and γB = ρ0 c_s²): 0.1 % of ρ0 g H here. Plus the EOS round
  // trip (EosTest: 1e-9 B). Without the hydrostatic term a bed wall particle is off by the
  // kernel average of ρ g (y_f − y_b), 74 Pa = 6 % of ρ0 g H (measured), reversed by twice that.
  const double cs = s.eos().soundSpeed();
  const double tol =
      kRho0 * kG * kH / (cs * cs) * kG * 2 * s.kernel().h() + 1e-9 * s.eos().pressureConstant();
  ASSERT_LT(tol, 2e-3 * kRho0 * kG * kH);
  int wetWalls = 0, dryWalls = 0, clamped = 0;
  for (std::size_t b = 0; b < q.size(); ++b) {
    if (q.kind[b] == 0) continue;
    const auto byHand = extrapolatedByHand(s, b);
    if (byHand[2] == 0) {  // no fluid within reach: P = 0 and ρ0, as the paper's walls
      ++dryWalls;
      EXPECT_EQ(q.p[b], 0.0);
      EXPECT_EQ(q.rho[b], kRho0);
      continue;
    }
    ++wetWalls;
    const double depth = kH - q.y[b];
    clamped += depth < 0 ? 1 : 0;
    EXPECT_NEAR(q.p[b], std::max(0.0, kRho0 * kG * depth), tol)
        << "wall particle at (" << q.x[b] << ", " << q.y[b] << ")";
    EXPECT_EQ(q.rho[b], q.p[b] > 0 ? s.eos().density(q.p[b]) : kRho0);
  }
  EXPECT_GT(wetWalls, 50);
  EXPECT_GT(dryWalls, 10);
  EXPECT_GT(clamped, 2);  // wall particles above the surface but within reach: P = 0, not < 0
}

TEST_P(ExtrapolatedWallPressure, AfterStepsIsTheFormulaOnTheStateTheStepLeft) {
  FluidSolver s(column(GetParam()), {0.0, -kG}, "column");
  for (int k = 0; k < 30; ++k) s.step(s.stableTimeStep());
  ASSERT_GT(s.fusedSteps(), 0);
  const ParticleSet& q = s.particles();
  int wet = 0;
  for (std::size_t b = 0; b < q.size(); ++b) {
    if (q.kind[b] == 0) continue;
    const auto byHand = extrapolatedByHand(s, b);
    wet += byHand[2] > 0 ? 1 : 0;
    // The same sum in another order: round-off of ~20 terms, 1e-13 of their size.
    EXPECT_NEAR(q.p[b], byHand[0], 1e-13 * byHand[1])
        << "wall particle at (" << q.x[b] << ", " << q.y[b] << ")";
    EXPECT_EQ(q.rho[b], q.p[b] > 0 ? s.eos().density(q.p[b]) : kRho0);
  }
  EXPECT_GT(wet, 50);
}

INSTANTIATE_TEST_SUITE_P(Registry, ExtrapolatedWallPressure, ::testing::ValuesIn(kernelNames()));
