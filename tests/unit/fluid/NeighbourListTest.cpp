// NeighbourList (fluid_sph/NeighbourList.cpp) against a brute-force O(n²) search: its own
// binning, the AVX2 candidate test (listParticleAvx2) and the scalar one (listRun, forced with
// allowAvx2(false)), on 1 and 2 threads, must give every particle the same neighbours in the
// documented order — cell order (cells of side `radius` from the lower-left corner of the
// bounding box, row-major), then index — with r² < radius² (a particle exactly at the cutoff
// is not a neighbour), wall and structure particles listing fluid neighbours only, and wall
// particles none at all when wallLists is false. Lists are integers: the comparison is exact.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "fluid_sph/NeighbourList.hpp"

using namespace sphdem::fluid;

namespace {

using Lists = std::vector<std::vector<std::int32_t>>;

constexpr std::int32_t kFluid = static_cast<std::int32_t>(Kind::Fluid);
constexpr std::int32_t kBoundary = static_cast<std::int32_t>(Kind::Boundary);

// The cell of a particle as the header defines it: cells of side `radius` from the lower-left
// corner of the bounding box, numbered row by row.
class CellOf {
 public:
  CellOf(const ParticleSet& ps, double radius) : ps_(ps), radius_(radius) {
    x0_ = *std::min_element(ps.x.begin(), ps.x.end());
    y0_ = *std::min_element(ps.y.begin(), ps.y.end());
    const double x1 = *std::max_element(ps.x.begin(), ps.x.end());
    nx_ = static_cast<int>((x1 - x0_) / radius) + 1;
  }
  long long operator()(std::int32_t j) const {
    const auto k = static_cast<std::size_t>(j);
    const int cx = static_cast<int>((ps_.x[k] - x0_) / radius_);
    const int cy = static_cast<int>((ps_.y[k] - y0_) / radius_);
    return static_cast<long long>(cy) * nx_ + cx;
  }

 private:
  const ParticleSet& ps_;
  double radius_, x0_, y0_;
  int nx_;
};

// The reference: every pair tested, with the distance computed by the same operations as the
// list test (dx = x_i − x_j, dx² + dy² < radius²), then ordered by (cell of j, j).
Lists bruteForce(const ParticleSet& ps, double radius, bool wallLists) {
  const std::size_t n = ps.size();
  Lists lists(n);
  if (n == 0) return lists;
  const CellOf cell(ps, radius);
  const double r2max = radius * radius;
  for (std::size_t i = 0; i < n; ++i) {
    const bool fluid = ps.kind[i] == kFluid;
    if (!fluid && !wallLists && ps.kind[i] == kBoundary) continue;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i || (!fluid && ps.kind[j] != kFluid)) continue;
      const double dx = ps.x[i] - ps.x[j], dy = ps.y[i] - ps.y[j];
      if (dx * dx + dy * dy < r2max) lists[i].push_back(static_cast<std::int32_t>(j));
    }
    std::stable_sort(lists[i].begin(), lists[i].end(),
                     [&](std::int32_t a, std::int32_t b) { return cell(a) < cell(b); });
  }
  return lists;
}

std::string show(std::span<const std::int32_t> v) {
  std::ostringstream o;
  for (auto j : v) o << j << ' ';
  return o.str();
}

// Builds with `threads` OpenMP threads and the AVX2 test allowed or not, and compares every
// list and the totals with the reference.
void expectMatches(const ParticleSet& ps, double radius, bool wallLists, int threads, bool avx2,
                   const std::string& what) {
  SCOPED_TRACE(what + ", " + std::to_string(threads) + " thread(s), " +
               (avx2 ? "AVX2 allowed" : "scalar") + (wallLists ? ", wall lists" : ""));
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  NeighbourList list;
  list.allowAvx2(avx2);
  list.build(ps, radius, wallLists);
  omp_set_num_threads(before);
  const Lists ref = bruteForce(ps, radius, wallLists);
  long long pairs = 0, listedFluid = 0;
  int longest = 0;
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const auto got = list.of(i);
    if (!std::equal(got.begin(), got.end(), ref[i].begin(), ref[i].end()) && wrong++ < 3)
      ADD_FAILURE() << "particle " << i << " (kind " << ps.kind[i] << ") lists [" << show(got)
                    << "], brute force [" << show(ref[i]) << "]";
    longest = std::max(longest, static_cast<int>(ref[i].size()));
    if (ps.kind[i] == kFluid) pairs += static_cast<long long>(ref[i].size()), ++listedFluid;
  }
  EXPECT_EQ(wrong, 0u);
  EXPECT_EQ(list.pairs(), pairs);
  EXPECT_EQ(list.maxCount(), longest);
  if (listedFluid > 0) {
    EXPECT_EQ(list.meanCount(), static_cast<double>(pairs) / static_cast<double>(listedFluid));
  }
  // The thread split: contiguous ranges covering every particle.
  const auto& b = list.threadBounds();
  ASSERT_EQ(b.size(), static_cast<std::size_t>(threads) + 1);
  EXPECT_EQ(b.front(), 0u);
  EXPECT_EQ(b.back(), ps.size());
  EXPECT_TRUE(std::is_sorted(b.begin(), b.end()));
}

// Every combination the solver can run: both candidate tests, 1 and 2 threads, with and
// without wall lists.
void expectAllPathsMatch(const ParticleSet& ps, double radius, const std::string& what) {
  for (bool wallLists : {false, true})
    for (int threads : {1, 2})
      for (bool avx2 : {true, false}) expectMatches(ps, radius, wallLists, threads, avx2, what);
}

// n particles uniform in [0, w) × [0, h) (w, h in units of radius), kinds mixed: 70 % fluid,
// 20 % wall, 10 % structure.
ParticleSet randomSet(std::size_t n, double w, double h, double radius, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ParticleSet ps;
  for (std::size_t k = 0; k < n; ++k) {
    const double r = u(gen);
    const Kind kind = r < 0.7 ? Kind::Fluid : (r < 0.9 ? Kind::Boundary : Kind::Structure);
    ps.add(kind, w * radius * u(gen), h * radius * u(gen), 1000.0, 0.0, 1.0,
           static_cast<std::int64_t>(k));
  }
  return ps;
}

}  // namespace

TEST(NeighbourList, TheAvx2TestIsTheOneTakenWhereTheCpuHasIt) {
  // Otherwise the comparisons below would test the scalar path twice on an AVX2 machine.
  NeighbourList list;
#if defined(SPHDEM_FLUID_CLONES) || defined(__AVX2__)
  const bool cpu = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("popcnt");
#else
  const bool cpu = false;  // a build without the AVX2 test compiled in
#endif
  EXPECT_EQ(list.usesAvx2(), cpu);
  list.allowAvx2(false);
  EXPECT_FALSE(list.usesAvx2());
}

TEST(NeighbourList, RandomParticlesMatchBruteForce) {
  const double radius = 0.025;  // 2h for h = 1.25 Δp, Δp = 0.01
  // ~20 particles per cell (dense, lists longer than the AVX2 run of 8 and the 64 of a block),
  // and a sparse set with empty cells.
  expectAllPathsMatch(randomSet(1500, 12.0, 8.0, radius, 1), radius, "dense random");
  expectAllPathsMatch(randomSet(300, 30.0, 20.0, radius, 2), radius, "sparse random");
  // Coincident particles (r = 0) are neighbours of each other, never of themselves.
  ParticleSet ps = randomSet(200, 6.0, 4.0, radius, 3);
  for (std::size_t k = 0; k < 20; ++k)
    ps.add(k % 3 ? Kind::Fluid : Kind::Boundary, ps.x[k], ps.y[k], 1000.0, 0.0, 1.0,
           static_cast<std::int64_t>(1000 + k));
  expectAllPathsMatch(ps, radius, "random with coincident pairs");
  // Negative coordinates and an outlier far away (a wide grid of empty cells).
  ParticleSet shifted = randomSet(400, 8.0, 8.0, radius, 4);
  for (auto& x : shifted.x) x -= 0.1;
  for (auto& y : shifted.y) y -= 0.3;
  shifted.add(Kind::Fluid, 3.0, -0.4, 1000.0, 0.0, 1.0, 5000);
  expectAllPathsMatch(shifted, radius, "shifted random with an outlier");
}

TEST(NeighbourList, FewParticles) {
  // Fewer than the 8 candidates the AVX2 test takes at a time: its tail loop alone.
  const double radius = 0.025;
  for (std::size_t n : {1u, 2u, 3u, 7u, 8u, 9u, 15u, 17u})
    expectAllPathsMatch(randomSet(n, 1.5, 1.5, radius, 10 + static_cast<unsigned>(n)), radius,
                        std::to_string(n) + " particles");
}

TEST(NeighbourList, LatticeWithNeighboursExactlyAtTheCutoffAndOnCellBoundaries) {
  // Dyadic numbers, so every coordinate, difference, square and cell quotient below is exact:
  // radius 1.25 = 5 Δp with Δp = 0.25. Lattice neighbours at (5, 0), (0, 5), (3, 4) and (4, 3)
  // Δp are exactly at the cutoff (r² = radius², not neighbours), and every fifth row and
  // column lies exactly on a cell boundary (x − x0 = k radius: cell k, not k − 1).
  const double radius = 1.25, dp = 0.25;
  ParticleSet ps;
  std::int64_t id = 0;
  for (int j = 0; j < 21; ++j)
    for (int i = 0; i < 26; ++i) ps.add(Kind::Fluid, i * dp, j * dp, 1000.0, 0.0, 1.0, id++);
  // Two layers of wall particles at Δp/2 below the lattice, as Geometry.cpp lays them, and a
  // row of structure particles inside it (between the fluid nodes).
  for (int layer = 0; layer < 2; ++layer)
    for (int i = 0; i < 52; ++i)
      ps.add(Kind::Boundary, (i + 0.5) * 0.5 * dp - 0.25 * dp, -(layer + 0.5) * 0.5 * dp, 1000.0,
             0.0, 1.0, id++);
  for (int i = 0; i < 10; ++i)
    ps.add(Kind::Structure, 1.0 + (i + 0.5) * dp, 2.5 + 0.5 * dp, 1000.0, 0.0, 1.0, id++);
  // Check the premise on one particle: (3Δp, 4Δp) from the origin is at exactly r² = radius².
  const double dx = 0.0 - 3 * dp, dy = 0.0 - 4 * dp;
  ASSERT_EQ(dx * dx + dy * dy, radius * radius);
  expectAllPathsMatch(ps, radius, "lattice");

  // The same lattice with the fluid columns (all but x = 0) one ulp to the left or right: pairs
  // with the x = 0 column cross the cutoff (x = 1.25 − ulp is a neighbour, 1.25 + ulp not),
  // nodes leave the cell boundaries, and elsewhere rounding decides; the lists must decide as
  // the brute force does.
  ParticleSet in = ps, out = ps;
  for (std::size_t k = 0; k < ps.size(); ++k)
    if (ps.kind[k] == kFluid && ps.x[k] > 0) {
      in.x[k] = std::nextafter(ps.x[k], 0.0);
      out.x[k] = std::nextafter(ps.x[k], 100.0);
    }
  expectAllPathsMatch(in, radius, "lattice, columns one ulp nearer");
  expectAllPathsMatch(out, radius, "lattice, columns one ulp farther");
}

TEST(NeighbourList, PhasedRebuildInsideOneRegionMatchesBruteForce) {
  // FluidSolver::step's fused path: prepare(kindsMoved = false) keeps the last thread split,
  // then bin() and buildLists() run on the team of one parallel region.
  const double radius = 0.025;
  ParticleSet ps = randomSet(1200, 10.0, 10.0, radius, 21);
  for (bool avx2 : {true, false})
    for (int threads : {1, 2}) {
      SCOPED_TRACE(std::to_string(threads) + " thread(s), " + (avx2 ? "AVX2 allowed" : "scalar"));
      const int before = omp_get_max_threads();
      omp_set_num_threads(threads);
      NeighbourList list;
      list.allowAvx2(avx2);
      list.build(ps, radius, true);
      ParticleSet moved = ps;
      std::mt19937 gen(22);
      std::uniform_real_distribution<double> u(-0.3 * radius, 0.3 * radius);
      for (std::size_t k = 0; k < moved.size(); ++k) moved.x[k] += u(gen), moved.y[k] += u(gen);
      list.prepare(moved, true, threads, /*kindsMoved=*/false);
#pragma omp parallel
      {
        list.bin(moved, radius);
        list.buildLists();
      }
      list.finish();
      omp_set_num_threads(before);
      const Lists ref = bruteForce(moved, radius, true);
      std::size_t wrong = 0;
      for (std::size_t i = 0; i < moved.size(); ++i) {
        const auto got = list.of(i);
        wrong += !std::equal(got.begin(), got.end(), ref[i].begin(), ref[i].end());
      }
      EXPECT_EQ(wrong, 0u);
      // The cell order itself: every particle once, by cell, then by index.
      const auto order = list.cellOrder();
      std::vector<std::int32_t> expected(moved.size());
      for (std::size_t k = 0; k < expected.size(); ++k) expected[k] = static_cast<std::int32_t>(k);
      const CellOf cell(moved, radius);
      std::stable_sort(expected.begin(), expected.end(),
                       [&](std::int32_t a, std::int32_t b) { return cell(a) < cell(b); });
      EXPECT_TRUE(std::equal(order.begin(), order.end(), expected.begin(), expected.end()));
    }
}
