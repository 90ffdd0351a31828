// A short, coarse hydrostatic column (dp = 0.01 m, water 0.06 m wide × 0.12 m deep, 0.4 s)
// with the default wall model, for each kernel: the mean pressure at mid-depth stays
// ρ g (H − y), the water stays in the tank and stays (nearly) still.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fluid_sph/FluidSolver.hpp"

using namespace sphdem::fluid;

namespace {

FluidParams column(const std::string& kernel) {
  FluidParams p;
  p.spacing = 0.01;
  p.kernel = kernel;
  p.artificialViscosity = 0.02;  // as the cases in configs/
  p.blocks.push_back({{0.0, 0.0}, {0.06, 0.12}, false});
  p.segments.push_back({{-0.02, 0.0}, {0.08, 0.0}, false});
  p.segments.push_back({{0.06, 0.0}, {0.06, 0.2}, false});
  p.segments.push_back({{0.0, 0.2}, {0.0, 0.0}, false});
  return p;
}

}  // namespace

class HydrostaticColumn : public ::testing::TestWithParam<std::string> {};

TEST_P(HydrostaticColumn, KeepsHydrostaticPressureAndStaysInTheTank) {
  const double g = 9.81, rho0 = 1000, H = 0.12, dp = 0.01;
  FluidSolver s(column(GetParam()), {0.0, -g}, "column");
  // Average over the last 0.1 s: the acoustic period 2H/c_s ≈ 0.016 s, so ~6 periods.
  double sumErr = 0;
  int samples = 0;
  while (s.time() < 0.4) {
    s.step(s.stableTimeStep());
    if (s.time() < 0.3 || s.stepCount() % 10) continue;
    const ParticleSet& q = s.particles();
    double pSum = 0, ySum = 0;
    int n = 0;
    for (std::size_t i = 0; i < q.size(); ++i)
      if (q.kind[i] == 0 && std::fabs(q.y[i] - 0.5 * H) <= 0.5 * dp) {
        pSum += q.p[i], ySum += q.y[i], ++n;
      }
    ASSERT_GT(n, 3);
    sumErr += (pSum / n - rho0 * g * (H - ySum / n)) / (rho0 * g * H);
    ++samples;
  }
  const double err = sumErr / samples;
  std::printf("%s: mid-depth pressure error %.2f %% of rho g H, max speed %.4f m/s\n",
              GetParam().c_str(), 100 * err, s.maxSpeed());
  // Mid-depth pressure: the weakly compressible model holds the hydrostatic state to the
  // density fluctuation of Eq. (45), ~M² = 1 % of ρ0 c_s² ~ a few % of ρgH in noise, which the
  // time average removes; the mean must be within 3 % of ρgH (measured at this resolution:
  // see the report; a wrong EOS constant, gravity sign or pressure-term sign gives > 50 %).
  EXPECT_LT(std::fabs(err), 0.03) << GetParam() << ": mid-depth pressure error " << 100 * err
                                  << " % of rho g H";
  // No fluid particle may leave the tank (walls at x = 0, 0.06 and y = 0).
  const ParticleSet& q = s.particles();
  for (std::size_t i = 0; i < q.size(); ++i)
    if (q.kind[i] == 0) {
      EXPECT_GT(q.y[i], 0.0) << i;
      EXPECT_GT(q.x[i], 0.0) << i;
      EXPECT_LT(q.x[i], 0.06) << i;
    }
  // Still water: speeds stay far below the free-fall speed √(2gH) = 1.5 m/s (a column that
  // sinks into the wall or sloshes reaches a sizeable fraction of it); 10 % of it is generous
  // for the residual acoustic motion.
  EXPECT_LT(s.maxSpeed(), 0.1 * std::sqrt(2 * g * H)) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Registry, HydrostaticColumn, ::testing::ValuesIn(kernelNames()));
