// The same run on 1 and 2 threads gives bitwise-identical states: every force is written per
// bond/pair and gathered per particle in a fixed order, and no floating-point sum depends on
// how the loops are split.
#include <gtest/gtest.h>
#include <omp.h>

#include <vector>

#include "SolidTestUtil.hpp"
#include "solid_dem/solver/Solver.hpp"

using namespace sphdem::solid;
using namespace sphdem::solid::test;

namespace {
std::vector<double> runPlate(int threads) {
  omp_set_num_threads(threads);
  SolidConfig c = aluminium();
  BodyConfig b;
  b.size = {0.1, 0.08};  // 93 rows of 100/99 discs (9254): above the size at which the step
                         // goes parallel (8192)
  b.radius = kR;
  c.bodies.push_back(b);
  BoundaryConfig clamp;
  clamp.min = {-1, -1};
  clamp.max = {2.2 * kR, 1};
  // Tear the bottom-right disc off (its bonds break in shear after ~20 steps), so the break
  // path and the contact list are exercised too.
  c.boundaries = {clamp, velocityNearest(0.1, 0.0, 0.0, -2.0)};
  c.damping.model = "local";
  Solver s(c, {0, -9.81});
  for (int k = 0; k < 200; ++k) s.step(s.stableTimeStep());
  std::vector<double> state(s.particles().ux);
  state.insert(state.end(), s.particles().uy.begin(), s.particles().uy.end());
  state.insert(state.end(), s.particles().omega.begin(), s.particles().omega.end());
  state.insert(state.end(), s.bonds().fs.begin(), s.bonds().fs.end());
  state.push_back(static_cast<double>(s.brokenBonds()));
  return state;
}
}  // namespace

TEST(Determinism, OneAndTwoThreadsGiveIdenticalStates) {
  const auto one = runPlate(1);
  const auto two = runPlate(2);
  ASSERT_EQ(one.size(), two.size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < one.size(); ++i) differing += one[i] != two[i];
  EXPECT_EQ(differing, 0u);
  EXPECT_GT(one.back(), 0.0);  // bonds broke, so the break path and contacts were exercised
  EXPECT_EQ(runPlate(2), two);  // and repeatable
}
