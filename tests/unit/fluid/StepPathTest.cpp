// FluidSolver::step has two copies of the step: the passes in one parallel region (continuity
// density, not a re-sort step) and a parallel region per pass (re-sort steps, Shepard
// density, and every step with allowFusedStep(false)). They must give the same bits: the same
// arithmetic in the same order, only the regions and barriers differ.
#include <gtest/gtest.h>

#include "CoupledFluidCase.hpp"

using namespace sphdem::fluid;
using namespace sphdem::fluid::test;

class StepPath : public ::testing::TestWithParam<std::tuple<std::string, std::string, int>> {};

TEST_P(StepPath, OneRegionAndPerPassStepsGiveTheSameBits) {
  CaseVariant v;
  v.kernel = std::get<0>(GetParam());
  v.boundaryPressure = std::get<1>(GetParam());
  const int threads = std::get<2>(GetParam());
  const CaseRecord fused = runCoupledCase(v, threads);
  v.fusedStep = false;
  const CaseRecord perPass = runCoupledCase(v, threads);
  // Both paths ran: every step of the second run per pass, all but the re-sort steps (every
  // 5th) of the first in one region.
  EXPECT_EQ(perPass.fusedSteps, 0);
  EXPECT_EQ(fused.fusedSteps, fused.steps - (fused.steps + 4) / 5);
  EXPECT_EQ(bitsDiffering(fused.state, perPass.state), 0u);
  EXPECT_EQ(bitsDiffering(fused.forces, perPass.forces), 0u);
  double load = 0;
  for (double f : fused.forces) load += std::fabs(f);
  EXPECT_GT(load, 0.0);  // the structure was in the water: the reaction sums were exercised
}

INSTANTIATE_TEST_SUITE_P(Cases, StepPath,
                         ::testing::Combine(::testing::Values("wendland", "cubic_spline"),
                                            ::testing::Values("fixed", "extrapolated"),
                                            ::testing::Values(1, 2)),
                         [](const auto& param) {
                           return std::get<0>(param.param) + "_" + std::get<1>(param.param) + "_" +
                                  std::to_string(std::get<2>(param.param)) + "threads";
                         });
