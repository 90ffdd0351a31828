// The fluid with moving structure particles, run as the coupled stack runs it (structure set
// at every window start, forces taken at every window end), gives the same bits on 1 and 2
// OpenMP threads: every sum is a gather in list order, the cell grid and the lists are the
// same for any team, and the reaction sums are serial. Compared: every particle's state, the
// next time step, structureForces() and takeStructureReaction() of every window.
#include <gtest/gtest.h>

#include "CoupledFluidCase.hpp"

using namespace sphdem::fluid;
using namespace sphdem::fluid::test;

class ThreadCount
    : public ::testing::TestWithParam<std::tuple<std::string, std::string, std::string>> {};

TEST_P(ThreadCount, OneAndTwoThreadsGiveTheSameBitsWithAMovingStructure) {
  CaseVariant v;
  v.kernel = std::get<0>(GetParam());
  v.density = std::get<1>(GetParam());
  v.boundaryPressure = std::get<2>(GetParam());
  const CaseRecord one = runCoupledCase(v, 1);
  const CaseRecord two = runCoupledCase(v, 2);
  EXPECT_EQ(bitsDiffering(one.state, two.state), 0u);
  EXPECT_EQ(bitsDiffering(one.forces, two.forces), 0u);
  EXPECT_EQ(one.fusedSteps, two.fusedSteps);
  double load = 0;
  for (double f : one.forces) load += std::fabs(f);
  EXPECT_GT(load, 0.0);  // the structure was in the water: the reaction sums were exercised
}

INSTANTIATE_TEST_SUITE_P(Cases, ThreadCount,
                         ::testing::Values(std::make_tuple("wendland", "continuity", "fixed"),
                                           std::make_tuple("wendland", "continuity",
                                                           "extrapolated"),
                                           std::make_tuple("wendland", "shepard", "extrapolated"),
                                           std::make_tuple("cubic_spline", "continuity", "fixed")),
                         [](const auto& param) {
                           return std::get<0>(param.param) + "_" + std::get<1>(param.param) + "_" +
                                  std::get<2>(param.param);
                         });
