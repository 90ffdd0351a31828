// Reduced cantilever (the paper's §2.3 test, shortened): 7 rows of r = 0.5 mm discs, L = 100 mm,
// left column clamped, 500 N tip load on the bottom-right disc, solved to equilibrium. Compared
// with Timoshenko beam theory for the section the packing represents (see the tolerance note).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "solid_dem/solver/Solver.hpp"

using namespace sphdem::solid;

namespace {

struct Beam {
  double length, rows, r, load;
};

double tipDeflection(const Beam& b, double& ratio) {
  SolidConfig c;
  c.density = 2800;
  c.youngsModulus = 70e9;
  c.poissonRatio = 0.33;
  c.tensileStrength = 310e6;
  BodyConfig body;
  body.size = {b.length, 2 * b.r + (b.rows - 1) * std::sqrt(3.0) * b.r};
  body.radius = b.r;
  c.bodies.push_back(body);
  BoundaryConfig clamp;
  clamp.kind = "clamp";
  clamp.min = {-1, -1};
  clamp.max = {2.2 * b.r, 1};
  BoundaryConfig tip;
  tip.kind = "force";
  tip.region = "nearest";
  tip.point = {b.length, 0};
  tip.force = {0, b.load};
  c.boundaries = {clamp, tip};
  // Critical mass-proportional damping of the lowest mode, ω₁ = 3.516 √(EI/(m' L⁴)).
  const double h = b.rows * std::sqrt(3.0) * b.r;
  const double mPerLength = b.rows * 2800 * M_PI * b.r * b.r / (2 * b.r);
  const double omega1 = 3.516 * std::sqrt(70e9 * h * h * h / 12 / mPerLength) / (b.length * b.length);
  c.damping.model = "viscous";
  c.damping.viscousRate = 2 * omega1;
  Solver s(c, {0, 0});
  const double dt = s.stableTimeStep();
  ratio = 1;
  for (int k = 1; k <= 400000; ++k) {
    s.step(dt);
    if (k % 200 == 0 && (ratio = s.unbalancedForceRatio()) < 1e-6) break;
  }
  return s.boundaryDisplacement(1)[1];
}

}  // namespace

TEST(CantileverReduced, TipDeflectionMatchesBeamTheory) {
  const Beam b{0.1, 7, 5e-4, 500};  // half the paper's beam, its full 7-row section
  double ratio = 0;
  const double delta = tipDeflection(b, ratio);
  EXPECT_LT(ratio, 1e-6);  // reached equilibrium; the deflection is then converged to ~1e-6
  // Section the packing represents: each disc stands for a hexagonal cell 2r wide and √3 r
  // high (the area behind Eq. 17), so n rows make a beam of height h = n √3 r; length L.
  const double e = 70e9, nu = 0.33, g = e / (2 * (1 + nu));
  const double h = b.rows * std::sqrt(3.0) * b.r, inertia = h * h * h / 12;
  const double eulerBernoulli = b.load * std::pow(b.length, 3) / (3 * e * inertia);
  const double timoshenko = eulerBernoulli + b.load * b.length / (5.0 / 6.0 * g * h);
  RecordProperty("tip_deflection_m", std::to_string(delta));
  RecordProperty("timoshenko_m", std::to_string(timoshenko));
  std::printf("reduced cantilever: DEM %.6e m, Euler-Bernoulli %.6e m, Timoshenko %.6e m, "
              "error vs Timoshenko %.3f %%\n",
              delta, eulerBernoulli, timoshenko, 100 * (delta / timoshenko - 1));
  // Tolerance 2.5 %: the discrete beam differs from beam theory mainly by where its clamp and
  // load act. The clamped discs have centres at x = r and 2r and the load sits on a disc
  // centre at x = L − r, so the lever arm is uncertain by about ±1.5 r, i.e. ±3·1.5r/L =
  // ±2.25 % in δ ∝ L³ at L = 100 mm (the full 201 mm beam: ±1.1 %); Timoshenko's shear term
  // (0.3 % here) is uncertain by its κ = 5/6 by well under 0.1 %. Linear load range: δ/L =
  // 1e-3, so geometric nonlinearity is ~1e-6.
  EXPECT_NEAR(delta / timoshenko, 1.0, 0.025);
}
