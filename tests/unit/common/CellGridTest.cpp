// The cell list finds exactly the pairs a brute-force search finds.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "common/neighbours/CellGrid.hpp"

using sphdem::neighbours::CellGrid;

TEST(CellGrid, MatchesBruteForce) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 3.0);
  std::vector<double> x(500), y(500);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = u(rng);
    y[i] = 0.5 * u(rng);
  }
  const double r = 0.17;
  CellGrid g;
  g.build(x, y, r);
  std::set<std::pair<std::size_t, std::size_t>> found, expected;
  for (std::size_t i = 0; i < x.size(); ++i) {
    g.forEachCandidate(i, [&](std::size_t j) {
      double dx = x[i] - x[j], dy = y[i] - y[j];
      if (j != i && dx * dx + dy * dy < r * r) found.insert({i, j});
    });
    for (std::size_t j = 0; j < x.size(); ++j) {
      double dx = x[i] - x[j], dy = y[i] - y[j];
      if (j != i && dx * dx + dy * dy < r * r) expected.insert({i, j});
    }
  }
  EXPECT_EQ(found, expected);
  EXPECT_FALSE(expected.empty());
  // External queries see the same neighbours.
  std::set<std::size_t> near;
  g.forEachCandidateNear(x[7], y[7], [&](std::size_t j) {
    double dx = x[7] - x[j], dy = y[7] - y[j];
    if (j != 7 && dx * dx + dy * dy < r * r) near.insert(j);
  });
  std::set<std::size_t> exp7;
  for (auto& [i, j] : expected)
    if (i == 7) exp7.insert(j);
  EXPECT_EQ(near, exp7);
}
