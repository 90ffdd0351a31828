// Re-sorting the particles into cell order is bookkeeping: a coupled fluid whose windows start on
// sort steps (every step here) must follow the one that never re-sorts, to round-off. This is the
// bug that moved the breaking gate's first break from 0.0896 to 0.0818 s and the elastic gate's
// RMS from 6.72 to 6.49 mm (fixed in 06d5bd3, found by the bisect of issue #18): a step that
// starts after setStructureParticles and re-sorts evaluated its forces with the P/ρ² of the old
// order, i.e. every particle with another particle's pressure.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "fluid_sph/FluidSolver.hpp"

using namespace sphdem::fluid;

namespace {

FluidParams params(int sortInterval) {
  FluidParams p;
  p.spacing = 0.01;
  p.referenceVelocity = 1.0;  // c_s = 10 m/s
  p.dynamicViscosity = 1e-3;
  p.xsphEpsilon = 0.5;
  p.sortInterval = sortInterval;
  return p;
}

// A jittered block whose densities spread ±0.5 % around ρ0, so pressures differ from particle
// to particle (a permuted P/ρ² is then a wrong force, not the same one).
ParticleSet block(unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ParticleSet ps;
  std::int64_t id = 0;
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 12; ++i) {
      ps.add(Kind::Fluid, (i + 0.2 * u(gen)) * 0.01, (j + 0.2 * u(gen)) * 0.01,
             1000.0 * (1.0 + 0.005 * u(gen)), 0.0, 0.1, id++);
      ps.vx.back() = 0.1 * u(gen);
      ps.vy.back() = 0.1 * u(gen);
    }
  return ps;
}

struct WindowRun {
  std::map<std::int64_t, std::array<double, 5>> state;  // id -> x, y, vx, vy, rho
  std::vector<double> fx, fy;                           // the last window's structure forces
};

// Six windows of one step each; at each window start the structure row has moved.
WindowRun windows(int sortInterval) {
  FluidSolver s(params(sortInterval), {0.0, 0.0}, block(3));
  const double dt = 1e-4;  // below C_cfl h / (c_s + v) = 0.2 × 0.0125 / 15 = 1.7e-4 s
  WindowRun out;
  for (int w = 0; w < 6; ++w) {
    const double shift = 0.001 * w;
    std::vector<std::int64_t> ids{201, 202, 203, 204};
    std::vector<double> x{0.03 + shift, 0.045 + shift, 0.06 + shift, 0.075 + shift}, y(4, 0.047),
        vx(4, 5.0), vy(4, 0.0), r(4, 0.0025);
    s.setStructureParticles(ids, x, y, vx, vy, r);
    s.step(dt);
    s.structureForces(out.fx, out.fy);
  }
  const ParticleSet& q = s.particles();
  for (std::size_t i = 0; i < q.size(); ++i)
    if (q.kind[i] == static_cast<std::int32_t>(Kind::Fluid))
      out.state[q.id[i]] = {q.x[i], q.y[i], q.vx[i], q.vy[i], q.rho[i]};
  return out;
}

}  // namespace

TEST(Resort, WindowStartsOnSortStepsChangeOnlyRoundOff) {
  const WindowRun sorted = windows(1);  // re-sorts in every step, including each window's first
  const WindowRun unsorted = windows(0);
  ASSERT_EQ(sorted.state.size(), unsorted.state.size());
  // Scales: the fluid's speeds (~0.1 m/s) and density changes over six steps.
  double dv = 0, dx = 0, drho = 0, vmax = 0, rhoChange = 0;
  for (const auto& [id, a] : unsorted.state) {
    const auto& b = sorted.state.at(id);
    dx = std::max({dx, std::fabs(a[0] - b[0]), std::fabs(a[1] - b[1])});
    dv = std::max({dv, std::fabs(a[2] - b[2]), std::fabs(a[3] - b[3])});
    drho = std::max(drho, std::fabs(a[4] - b[4]));
    vmax = std::max({vmax, std::fabs(a[2]), std::fabs(a[3])});
    rhoChange = std::max(rhoChange, std::fabs(a[4] - 1000.0));
  }
  // Only the order of the neighbour sums differs: ~1e-16 relative per term, ~20 terms, six
  // steps: far below 1e-10 of the speeds. A force with another particle's P/ρ² is off by the
  // pressure spread, γ × 0.5 % × B = 7 × 0.005 × ρ0 c_s²/7 = 500 Pa over h = 1.25 cm:
  // ~40 m/s² for a step of 1e-4 s, a change of ~4e-3 m/s.
  EXPECT_LT(dv, 1e-10 * vmax);
  EXPECT_LT(dx, 1e-12);  // far below the ~4e-7 m such a velocity error moves a particle
  EXPECT_LT(drho, 1e-10 * rhoChange);
  ASSERT_EQ(sorted.fx.size(), 4u);
  double fscale = 0, df = 0;
  for (std::size_t k = 0; k < 4; ++k) {
    fscale = std::max({fscale, std::fabs(unsorted.fx[k]), std::fabs(unsorted.fy[k])});
    df = std::max(
        {df, std::fabs(sorted.fx[k] - unsorted.fx[k]), std::fabs(sorted.fy[k] - unsorted.fy[k])});
  }
  ASSERT_GT(fscale, 0.0);  // the row does push the fluid
  EXPECT_LT(df, 1e-10 * fscale);
}
