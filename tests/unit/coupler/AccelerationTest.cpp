// The accelerations of the implicit coupling schemes (coupler/hub/acceleration) on fixed-point
// problems whose answers are known: linear maps with chosen spectra, where the rate of
// constant relaxation and IQN-ILS's n + 1 updates are theorems, and the added-mass model
// problem of Causin, Gerbeau & Nobile, where plain iteration provably diverges. Then the filter,
// a change of interface length, the contract of the interface, the convergence measure and
// the registry's messages.
//
// Counts below are H evaluations per window, the converged one included (what the hub calls
// coupling iterations); k updates mean k + 1 evaluations.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <numeric>

#include "FixedPointProblems.hpp"
#include "acceleration/AccelerationRegistry.hpp"
#include "acceleration/Aitken_Kuttler2008.hpp"
#include "acceleration/ConstantRelaxation.hpp"
#include "acceleration/IqnIls_Degroote2009.hpp"
#include "common/Error.hpp"

namespace sphdem::coupling::acceleration::testing {
namespace {

using Vec = std::vector<double>;

/// The relative limit every convergence test below uses. Round-off in r = H(x) - x is about
/// 1e-16 |x~| times the map's norm (<= 10 here), so 1e-10 is six orders above it and far
/// below any rate the tests compare.
constexpr double kTolerance = 1e-10;

ConvergenceMeasure relativeLimit(const BlockLayout& layout) {
  std::vector<BlockLimit> limits;
  for (const auto& b : layout.blocks()) limits.push_back({b.name, 0.0, kTolerance});
  return ConvergenceMeasure(limits);
}

/// |r_k| for k = 0 ... count-1 of `count` evaluations, no convergence test.
Vec residualHistory(Acceleration& acc, const BlockLayout& layout, const Map& h, Vec x, int count) {
  Vec out(x.size()), next(x.size()), norms;
  acc.beginWindow(layout);
  for (int k = 0; k < count; ++k) {
    h(x, out);
    double rr = 0;
    for (std::size_t i = 0; i < x.size(); ++i) rr += (out[i] - x[i]) * (out[i] - x[i]);
    norms.push_back(std::sqrt(rr));
    if (k + 1 == count) break;
    acc.update(x, out, next);
    x.swap(next);
  }
  acc.endWindow(x, out);
  return norms;
}

double relativeError(const Vec& x, const Eigen::VectorXd& exact) {
  return (Eigen::Map<const Eigen::VectorXd>(x.data(), exact.size()) - exact).norm() / exact.norm();
}

// The two spectra of the linear-map tests (n = 10, evenly spread eigenvalues):
// contracting, plain iteration converges at max|lambda| = 0.8;
const std::vector<double> kContracting = spread(-0.5, 0.8, 10);
// expanding, max|lambda| = 1.6: plain iteration diverges.
const std::vector<double> kExpanding = spread(-1.6, 0.6, 10);

/// The rate of constant relaxation on a symmetric linear map: max |1 + w (lambda - 1)|.
double relaxationRate(const std::vector<double>& lambda, double w) {
  double rate = 0;
  for (double l : lambda) rate = std::max(rate, std::abs(1 + w * (l - 1)));
  return rate;
}

// ---- Linear maps: constant relaxation -------------------------------------------------------

/// The ratio |r_{k+1}|/|r_k| at the first k where |r_k| < 1e-6 |r_0| (or the last k).
/// There the dominant mode has taken over (the tests' next modes fall by <= 0.92 per step:
/// (0.92)^(2 * 131) ~ 3e-10 at the latest k) while round-off in r, ~1e-15 |x|, is still
/// 1e-9 of |r|: the ratio is the rate to ~1e-9.
double asymptoticRatio(const Vec& norms) {
  std::size_t k = 0;
  while (k + 2 < norms.size() && norms[k] >= 1e-6 * norms[0]) ++k;
  return norms[k + 1] / norms[k];
}

/// |r_{k+1}| <= rate |r_k| at every step, up to the round-off of computing r (1e-13 |x*|, a
/// hundred times the ~n 1e-16 |A| |x| of evaluating H(x) - x).
void expectBoundedSteps(const Vec& norms, double rate, double roundOff) {
  for (std::size_t k = 1; k < norms.size(); ++k)
    ASSERT_LE(norms[k], rate * norms[k - 1] + roundOff) << "step " << k;
}

TEST(AccelerationLinearMap, ConstantRelaxationConvergesAtTheTheoreticalRate) {
  // r_{k+1} = (I + w (A - I)) r_k with A symmetric, so |r_{k+1}| <= rate |r_k| at every step
  // (the 2-norm of a symmetric matrix is its spectral radius) and the ratio tends to the rate
  // (asymptoticRatio: to ~1e-9; tolerance 1e-6 relative).
  const LinearMap map(kContracting, 1);
  const auto layout = BlockLayout::single("x", 10);
  const double roundOff = 1e-13 * map.fixedPoint().norm();
  for (double w : {1.0, 0.8, 0.5}) {
    ConstantRelaxation acc({.relaxation = w});
    const double rate = relaxationRate(kContracting, w);  // 0.8, 0.84, 0.9
    const Vec norms = residualHistory(acc, layout, map.map(), Vec(10, 0.0), 200);
    expectBoundedSteps(norms, rate, roundOff);
    EXPECT_NEAR(asymptoticRatio(norms), rate, 1e-6 * rate) << "w " << w;
  }
}

TEST(AccelerationLinearMap, PlainIterationDivergesOnAnExpandingMapAndRelaxationCuresIt) {
  // lambda in [-1.6, 0.6]: plain iteration (w = 1) multiplies the residual by 1.6 per step in
  // the limit (next mode 1.36/1.6 = 0.85; 0.85^120 ~ 4e-9 after 60 steps, and the residual
  // grows away from round-off: tolerance 1e-6); w = 0.5 maps the spectrum to [-0.3, 0.8]:
  // convergence at 0.8 (next mode 0.68/0.8).
  const LinearMap map(kExpanding, 2);
  const auto layout = BlockLayout::single("x", 10);
  ConstantRelaxation plain({.relaxation = 1.0});
  const Vec grows = residualHistory(plain, layout, map.map(), Vec(10, 0.0), 61);
  EXPECT_NEAR(grows[60] / grows[59], 1.6, 1.6e-6);
  EXPECT_GT(grows[60], 1e10 * grows[0]);  // 1.6^60 = 1.8e12, less the start-up transient

  ConstantRelaxation relaxed({.relaxation = 0.5});
  EXPECT_DOUBLE_EQ(relaxationRate(kExpanding, 0.5), 0.8);
  const Vec shrinks = residualHistory(relaxed, layout, map.map(), Vec(10, 0.0), 200);
  expectBoundedSteps(shrinks, 0.8, 1e-13 * map.fixedPoint().norm());
  EXPECT_NEAR(asymptoticRatio(shrinks), 0.8, 0.8e-6);
}

// ---- Linear maps: Aitken --------------------------------------------------------------------

TEST(AccelerationLinearMap, AitkenConvergesFasterThanItsInitialRelaxation) {
  // Aitken's omega has no closed-form rate on a vector problem; measured: 59 evaluations on the
  // contracting map, 35 on the expanding one, against 198 and 97 for constant relaxation with
  // Aitken's omega_0 = 0.5. The limits (2x measured) catch an omega that stops adapting.
  // The fixed point is checked too: e = (I - A)^{-1} r and |(I - A)^{-1}| = 1/min|1 - lambda|
  // = 5, so |x~ - x*| <= |A| 5 kTolerance |x~| ~ 1e-9 |x*|; 1e-8 leaves room.
  struct Case {
    const std::vector<double>* lambda;
    int limit;
  };
  for (const Case& c : {Case{&kContracting, 120}, Case{&kExpanding, 70}}) {
    const LinearMap map(*c.lambda, 3);
    const auto layout = BlockLayout::single("x", 10);
    Aitken_Kuttler2008 aitken({.relaxation = 0.5});
    ConstantRelaxation constant({.relaxation = 0.5});
    const auto a = runWindow(aitken, layout, map.map(), Vec(10, 0.0), relativeLimit(layout), 500);
    const auto k = runWindow(constant, layout, map.map(), Vec(10, 0.0), relativeLimit(layout), 500);
    ASSERT_TRUE(a.converged);
    ASSERT_TRUE(k.converged);
    EXPECT_LE(a.evaluations, c.limit);
    EXPECT_LT(2 * a.evaluations, k.evaluations);
    EXPECT_LT(relativeError(a.output, map.fixedPoint()), 1e-8);
  }
}

TEST(AccelerationLinearMap, AitkenClampsItsOmegaAndKeepsItWhenTheSecantIsEmpty) {
  // Hand-made residuals (input 0, so r = output), omega_0 = 0.5, scaling off:
  //   r_1 = (1 - 1e-6) r_0: omega_1 = -0.5 (r_0 . dr)/|dr|^2 = 5e5 -> max_relaxation 2;
  //   r_1 = r_0 + 1e6 e2 (dr orthogonal to r_0): omega_1 = 0 -> +min_relaxation 1e-4;
  //   r_1 = r_0 (0/0): omega_0 kept;
  //   r_1 = 1.5 r_0 (an eigenvalue above 1): omega_1 = -1, negative, inside the clamp.
  const auto layout = BlockLayout::single("x", 2);
  struct Case {
    Vec r1;
    double omega;
  };
  for (const Case& c : {Case{{1 - 1e-6, 0.0}, 2.0}, Case{{1.0, 1e6}, 1e-4}, Case{{1.0, 0.0}, 0.5},
                        Case{{1.5, 0.0}, -1.0}}) {
    Aitken_Kuttler2008 aitken({.relaxation = 0.5, .scaling = BlockScaling::Mode::None});
    Vec next(2);
    aitken.beginWindow(layout);
    aitken.update(Vec{0.0, 0.0}, Vec{1.0, 0.0}, next);
    EXPECT_EQ(next, (Vec{0.5, 0.0}));
    aitken.update(Vec{0.0, 0.0}, c.r1, next);
    EXPECT_DOUBLE_EQ(aitken.relaxation(), c.omega);
    EXPECT_DOUBLE_EQ(next[0], c.omega * c.r1[0]);
    aitken.endWindow(Vec{0.0, 0.0}, c.r1);
  }
}

TEST(AccelerationScaling, MeasuresEachBlockOnceAWindow) {
  // s_b = |x~_b| of the window's first iteration; a block still zero waits for its first
  // non-zero values and meanwhile keeps the last window's s_b (1 at first).
  const BlockLayout layout({{"displacement", 2}, {"force", 1}});
  BlockScaling s;
  s.beginWindow(layout);
  s.observe(layout, Vec{0.0, 0.0, -4.0});
  EXPECT_EQ(s.norm(0), 1.0);
  EXPECT_EQ(s.norm(1), 4.0);
  s.observe(layout, Vec{3e-4, 4e-4, 100.0});  // force already measured: stays 4
  EXPECT_DOUBLE_EQ(s.norm(0), 5e-4);
  EXPECT_EQ(s.norm(1), 4.0);
  Vec scaled(3);
  s.apply(layout, Vec{1e-4, 0.0, 2.0}, scaled);
  EXPECT_DOUBLE_EQ(scaled[0], 0.2);
  EXPECT_EQ(scaled[2], 0.5);
  s.beginWindow(layout);
  s.observe(layout, Vec{0.0, 0.0, 8.0});  // no displacement this time: last window's kept
  EXPECT_DOUBLE_EQ(s.norm(0), 5e-4);
  EXPECT_EQ(s.norm(1), 8.0);
  s.forget();
  s.beginWindow(layout);
  EXPECT_EQ(s.norm(0), 1.0);
  BlockScaling none(BlockScaling::Mode::None);
  none.beginWindow(layout);
  none.observe(layout, Vec{3.0, 4.0, 5.0});
  EXPECT_EQ(none.norm(0), 1.0);
  EXPECT_EQ(none.norm(1), 1.0);
}

// ---- Linear maps: IQN-ILS -------------------------------------------------------------------

TEST(AccelerationLinearMap, IqnIlsSolvesALinearMapInAtMostNPlusOneUpdates) {
  // One relaxation, then n columns dr_i = (A - I) dx_i span R^n (distinct eigenvalues, random
  // start) and x~_k + W a is the fixed point: n + 1 updates, n + 2 evaluations (the last one
  // finds r ~ round-off). Measured: 7 for n = 5 and 12 for n = 10 on both spectra, 21 and 22
  // for n = 20, with the default parameters (filter 1e-3). Fixed point as in the Aitken test.
  for (const auto* lambda : {&kContracting, &kExpanding}) {
    for (std::size_t n : {5u, 10u, 20u}) {
      const auto spectrum = spread(lambda->front(), lambda->back(), n);
      const LinearMap map(spectrum, 4);
      const auto layout = BlockLayout::single("x", n);
      IqnIls_Degroote2009 iqn({});
      const auto run = runWindow(iqn, layout, map.map(), Vec(n, 0.0), relativeLimit(layout), 100);
      ASSERT_TRUE(run.converged) << "n " << n;
      EXPECT_LE(run.evaluations, static_cast<int>(n) + 2) << "n " << n;
      EXPECT_LT(relativeError(run.output, map.fixedPoint()), 1e-8) << "n " << n;
    }
  }
}

TEST(AccelerationLinearMap, IqnIlsReusesColumnsAcrossWindows) {
  // Six windows of the same A with b drifting by 1 % a window, each starting from the last
  // solution. The Jacobian does not change, so the n columns of window 0 are exact secants
  // for every later window: its first update is the fixed point and it needs 2 evaluations
  // (measured: 12, 2, 2, 2, 2, 2). Without reuse each window starts from scratch (measured 12
  // every window): the saving comes from the reuse, not from the better start.
  const std::size_t n = 10;
  const LinearMap base(kExpanding, 5);
  Uniform u(6);
  const Eigen::VectorXd drift = 0.01 * u.vector(n);
  const auto layout = BlockLayout::single("x", n);
  auto windows = [&](int reuse) {
    IqnIls_Degroote2009 iqn({.reusedWindows = reuse});
    std::vector<int> evaluations;
    Vec x(n, 0.0);
    for (int w = 0; w < 6; ++w) {
      LinearMap map = base;
      map.b += double(w) * drift;
      const auto run = runWindow(iqn, layout, map.map(), x, relativeLimit(layout), 100);
      EXPECT_TRUE(run.converged) << "window " << w;
      EXPECT_LT(relativeError(run.output, map.fixedPoint()), 1e-8) << "window " << w;
      evaluations.push_back(run.evaluations);
      x = run.output;
    }
    return evaluations;
  };
  const auto reused = windows(4), fresh = windows(0);
  for (int w = 1; w < 6; ++w) {
    EXPECT_LT(reused[w], reused[0]) << "window " << w;
    EXPECT_LE(reused[w], 2) << "window " << w;
    EXPECT_GE(fresh[w], static_cast<int>(n)) << "window " << w;
  }
}

// ---- The added-mass problem -----------------------------------------------------------------

BlockLayout serialLayout(const AddedMassChain& c) {
  return BlockLayout::single("displacement", static_cast<std::size_t>(c.nodes));
}
BlockLayout parallelLayout(const AddedMassChain& c) {
  const auto n = static_cast<std::size_t>(c.nodes);
  return BlockLayout({{"displacement", n}, {"force", n}});
}
AddedMassChain chain(double massRatio) {
  AddedMassChain c;
  c.addedMass = massRatio * c.structureMass;
  c.setUp();
  return c;
}

TEST(AccelerationAddedMass, PlainIterationDivergesAtTheAddedMassRatio) {
  // Serial map d -> S(F(d)): the residual grows by |lambda_1| = (m_a/m_s)/(1 + kappa_1) per
  // iteration in the limit (1.976 for m_a/m_s = 2, 9.881 for 10; the next mode's ratio is
  // 0.48, so after 30 iterations the ratio is |lambda_1| to 0.48^60 ~ 1e-19: tolerance 1e-9
  // relative, round-off). Parallel map [d, f] -> [S(f), F(d)]: its square is the serial map,
  // so each block's residual grows by |lambda_1| every two iterations (from the predictor
  // start the blocks alternate: one of them has r = 0 at every other evaluation).
  for (double ratio : {2.0, 10.0}) {
    const auto c = chain(ratio);
    const double lambda1 = c.serialEigenvalue(1);
    EXPECT_GT(lambda1, 1.0);
    ConstantRelaxation plain({.relaxation = 1.0});
    const Vec serial =
        residualHistory(plain, serialLayout(c), c.serialMap(c.dt), toStd(c.predicted()), 31);
    EXPECT_NEAR(serial[30] / serial[29], lambda1, 1e-9 * lambda1) << "m_a/m_s " << ratio;
    for (std::size_t k = 1; k < serial.size(); ++k) ASSERT_GT(serial[k], serial[k - 1]);

    const auto layout = parallelLayout(c);
    const auto run = runWindow(plain, layout, c.parallelMap(c.dt), Vec(layout.size(), 0.0),
                               relativeLimit(layout), 41);
    ASSERT_FALSE(run.converged);
    const auto force = [&](int k) { return run.reports[std::size_t(k)].blocks[1].residualNorm; };
    EXPECT_NEAR(force(40) / force(38), lambda1, 1e-6 * lambda1) << "m_a/m_s " << ratio;
    EXPECT_GT(force(40), 1e5 * force(0));
  }
}

TEST(AccelerationAddedMass, AitkenConvergesWherePlainIterationDiverges) {
  // Serial map, Aitken with omega_0 = 0.5. Constant relaxation with that omega diverges at
  // m_a/m_s = 10 (|1 - 0.5 (1 + 9.88)| = 4.4), so converging there needs omega to adapt, to
  // about 1/(1 + |lambda_1|). Measured: 17 evaluations at m_a/m_s = 2, 21 at 10; limits 2x.
  struct Case {
    double ratio;
    int limit;
  };
  for (const Case& cs : {Case{2.0, 34}, Case{10.0, 42}}) {
    const auto c = chain(cs.ratio);
    const auto layout = serialLayout(c);
    Aitken_Kuttler2008 aitken({.relaxation = 0.5});
    const auto run = runWindow(aitken, layout, c.serialMap(c.dt), toStd(c.predicted()),
                               relativeLimit(layout), 200);
    ASSERT_TRUE(run.converged) << "m_a/m_s " << cs.ratio;
    EXPECT_LE(run.evaluations, cs.limit) << "m_a/m_s " << cs.ratio;
    // The fixed point is the monolithic step; |(I - J)^{-1}| <= 1 for J's negative spectrum.
    EXPECT_LT(relativeError(run.output, c.monolithic(c.dt)), 1e-8);
  }
  // Constant relaxation with omega_0 alone diverges at m_a/m_s = 10 (the claim above).
  const auto c = chain(10.0);
  ConstantRelaxation constant({.relaxation = 0.5});
  const Vec norms =
      residualHistory(constant, serialLayout(c), c.serialMap(c.dt), toStd(c.predicted()), 20);
  EXPECT_GT(norms.back(), 1e6 * norms.front());
}

TEST(AccelerationAddedMass, AitkenOnTheParallelFormIsFragile) {
  // The parallel map's eigenvalues are +-i sqrt(|lambda_j|): a real omega damps them at best
  // to sqrt(|l1|/(1 + |l1|)) = 0.81 per iteration (omega = 1/(1 + |l1|)), and Aitken's secant
  // along the last residual may find r_{k-1} nearly orthogonal to r_k - r_{k-1}, so omega
  // collapses to min_relaxation and the iteration stalls. Measured at m_a/m_s = 2: omega_0 =
  // 0.5 converges in 136 evaluations (IQN-ILS: 11); omega_0 = 0.3 or 0.1 stall with |omega| at
  // 1e-4 for 3000 evaluations, and so do 0.1, 0.5 and 1 at m_a/m_s = 10. Do not pair Aitken
  // with a parallel scheme (preCICE's documentation advises the same). Limit 300 for the
  // case that converges; without block scaling it diverges to inf (NumericalError).
  const auto c = chain(2.0);
  const auto layout = parallelLayout(c);
  Aitken_Kuttler2008 aitken({.relaxation = 0.5});
  const auto run = runWindow(aitken, layout, c.parallelMap(c.dt), Vec(layout.size(), 0.0),
                             relativeLimit(layout), 300);
  ASSERT_TRUE(run.converged);
  const Vec d(run.output.begin(), run.output.begin() + c.nodes);
  EXPECT_LT(relativeError(d, c.monolithic(c.dt)), 1e-8);

  Aitken_Kuttler2008 unscaled({.relaxation = 0.5, .scaling = BlockScaling::Mode::None});
  EXPECT_THROW(runWindow(unscaled, layout, c.parallelMap(c.dt), Vec(layout.size(), 0.0),
                         relativeLimit(layout), 3000),
               NumericalError);
}

TEST(AccelerationAddedMass, IqnIlsConvergesInTheDimensionOfTheExcitedModes) {
  // The uniform load excites only the 4 sine modes symmetric about the chain's middle
  // (j = 1, 3, 5, 7 of 8), and the residuals stay in that invariant subspace: IQN-ILS, like
  // GMRES, needs 4 columns, so 5 updates, 6 evaluations on the serial map (measured 6, every
  // filter limit tried). On the parallel map the subspace has 4 modes per block: 8 columns,
  // at most 10 evaluations in exact arithmetic (measured 10 with the filter at 1e-8). The
  // default filter (1e-3) drops near-dependent columns that exact data would still use:
  // measured 13 at m_a/m_s = 2 and 21 at 10 (limit 25).
  for (double ratio : {2.0, 10.0}) {
    const auto c = chain(ratio);
    {
      const auto layout = serialLayout(c);
      IqnIls_Degroote2009 iqn({});
      const auto run = runWindow(iqn, layout, c.serialMap(c.dt), toStd(c.predicted()),
                                 relativeLimit(layout), 100);
      ASSERT_TRUE(run.converged);
      EXPECT_LE(run.evaluations, 6) << "m_a/m_s " << ratio;
      EXPECT_LT(relativeError(run.output, c.monolithic(c.dt)), 1e-8);
    }
    const auto layout = parallelLayout(c);
    for (double filter : {1e-8, 1e-3}) {
      IqnIls_Degroote2009 iqn({.filterLimit = filter});
      const auto run = runWindow(iqn, layout, c.parallelMap(c.dt), Vec(layout.size(), 0.0),
                                 relativeLimit(layout), 100);
      ASSERT_TRUE(run.converged);
      EXPECT_LE(run.evaluations, filter < 1e-6 ? 10 : 18)
          << "m_a/m_s " << ratio << ", filter " << filter;
      const Vec d(run.output.begin(), run.output.begin() + c.nodes);
      EXPECT_LT(relativeError(d, c.monolithic(c.dt)), 1e-8);
    }
  }
}

TEST(AccelerationAddedMass, BlockScalingSavesIterationsWithUnitsApart) {
  // Displacement ~3e-4 m and force ~1e2 N: unscaled, the least squares and the filter see the
  // force block alone and the displacement block, 1e6 smaller, converges as a by-product.
  // Measured with the default filter: 11 evaluations scaled against 19 unscaled at
  // m_a/m_s = 2, 11 against 27 at 10.
  for (double ratio : {2.0, 10.0}) {
    const auto c = chain(ratio);
    const auto layout = parallelLayout(c);
    auto evaluations = [&](BlockScaling::Mode mode) {
      IqnIls_Degroote2009 iqn({.scaling = mode});
      const auto run = runWindow(iqn, layout, c.parallelMap(c.dt), Vec(layout.size(), 0.0),
                                 relativeLimit(layout), 100);
      EXPECT_TRUE(run.converged);
      return run.evaluations;
    };
    EXPECT_LT(evaluations(BlockScaling::Mode::Value), evaluations(BlockScaling::Mode::None))
        << "m_a/m_s " << ratio;
  }
}

TEST(AccelerationAddedMass, TimeSteppingWithReuseMatchesTheMonolithicSolution) {
  // 20 windows (backward-Euler steps) of the parallel scheme under a load that changes every
  // window. The converged partitioned step is the monolithic one: error <= ~2 kTolerance per
  // step, carried by a stable integrator, over 20 steps: 1e-8 (measured 1.7e-11). The Jacobian
  // is the same in every window, so reused columns make later windows cheaper: measured with
  // reuse 8, 11 evaluations in the first window and 2 to 13 (mean 3.7) in the others, 81 in
  // all against 216 without reuse. Asserted: the later windows' mean below the first, and the
  // total below 0.6 of the one without reuse.
  const auto run = [](int reuse) {
    auto c = chain(2.0);
    const auto layout = parallelLayout(c);
    IqnIls_Degroote2009 iqn({.reusedWindows = reuse});
    std::vector<int> evaluations;
    Vec x(layout.size(), 0.0);
    for (int w = 0; w < 20; ++w) {
      const double t = (w + 1) * c.dt;
      const auto r = runWindow(iqn, layout, c.parallelMap(t), x, relativeLimit(layout), 100);
      EXPECT_TRUE(r.converged) << "window " << w;
      const Eigen::VectorXd d = Eigen::Map<const Eigen::VectorXd>(r.output.data(), c.nodes);
      EXPECT_LT((d - c.monolithic(t)).norm(), 1e-8 * c.monolithic(t).norm()) << "window " << w;
      evaluations.push_back(r.evaluations);
      c.advance(d);
      x = r.output;
    }
    return evaluations;
  };
  const auto reused = run(8), fresh = run(0);
  const auto sum = [](const std::vector<int>& v, std::size_t from) {
    return std::accumulate(v.begin() + static_cast<std::ptrdiff_t>(from), v.end(), 0);
  };
  EXPECT_LT(sum(reused, 1), static_cast<int>(reused.size() - 1) * reused[0]);
  EXPECT_LT(sum(reused, 0), 0.6 * sum(fresh, 0)) << sum(reused, 0) << " vs " << sum(fresh, 0);
}

// ---- The filter ----------------------------------------------------------------------------

TEST(AccelerationFilter, DropsANearlyDependentColumnAndStepsWithTheRest) {
  // Three evaluations whose residual differences are dr_0 = e2 and dr_1 = (1 + 1e-9) e2 +
  // 1e-10 e3: what is left of the older column after removing its part along the newer one is
  // ~1e-10 of it, far below the limit 1e-3, so it goes (and stays gone); the newest is kept.
  // With one column v = dr_1 (and its dx~), the step is known in closed form:
  //   a = -(v . r_2)/(v . v),  x_3 = x~_2 + a dx~_1
  // (one block, so the scale s_b cancels). With the filter off (limit 0) the column stays.
  const auto layout = BlockLayout::single("x", 6);
  auto e = [](int i, double v) {
    Vec x(6, 0.0);
    x[std::size_t(i)] = v;
    return x;
  };
  auto add = [](Vec a, const Vec& b) {
    for (std::size_t i = 0; i < a.size(); ++i) a[i] += b[i];
    return a;
  };
  const Vec zero(6, 0.0);
  const Vec out0 = e(0, 1.0);                                      // r_0 = e1
  const Vec out1 = add(out0, e(1, 1.0));                           // dr_0 = e2
  const Vec out2 = add(add(out1, e(1, 1.0 + 1e-9)), e(2, 1e-10));  // dr_1 ~ e2
  for (double limit : {1e-3, 0.0}) {
    IqnIls_Degroote2009 iqn({.filterLimit = limit});
    Vec next(6);
    iqn.beginWindow(layout);
    iqn.update(zero, out0, next);
    iqn.update(zero, out1, next);
    EXPECT_EQ(iqn.columnCount(), 1u);
    iqn.update(zero, out2, next);
    for (double v : next) ASSERT_TRUE(std::isfinite(v));
    if (limit > 0) {
      EXPECT_EQ(iqn.columnCount(), 1u);
      EXPECT_EQ(iqn.filteredLastUpdate(), 1u);
      Eigen::VectorXd v(6), dxt(6), r2(6);
      for (int i = 0; i < 6; ++i) {
        v[i] = out2[std::size_t(i)] - out1[std::size_t(i)];  // the inputs are all 0: dr = dx~
        dxt[i] = v[i];
        r2[i] = out2[std::size_t(i)];
      }
      const double a = -v.dot(r2) / v.dot(v);
      for (int i = 0; i < 6; ++i)
        EXPECT_NEAR(next[std::size_t(i)], out2[std::size_t(i)] + a * dxt[i], 1e-12) << i;
    } else {
      EXPECT_EQ(iqn.columnCount(), 2u);
      EXPECT_EQ(iqn.filteredLastUpdate(), 0u);
    }
  }
}

TEST(AccelerationFilter, ARepeatedEvaluationIsDroppedAndTheIterationStillConverges) {
  // The hub evaluates the same x twice (e.g. a solver asked to redo its step): the new
  // column is exactly zero, so it is dropped, the columns are those of the first evaluation
  // and the step is bitwise the same. The iteration then converges as without the repeat,
  // one evaluation later: n + 2 + 1 on the linear map (measured 13 for n = 10).
  const std::size_t n = 10;
  const LinearMap map(kExpanding, 7);
  const auto layout = BlockLayout::single("x", n);
  const auto h = map.map();
  const auto measure = relativeLimit(layout);
  IqnIls_Degroote2009 iqn({});
  Vec x(n, 0.0), out(n), next(n), again(n);
  iqn.beginWindow(layout);
  int evaluations = 0;
  bool converged = false;
  for (int k = 0; k < 40 && !converged; ++k) {
    h(x, out);
    ++evaluations;
    converged = measure.measure(layout, x, out).converged;
    if (converged) break;
    iqn.update(x, out, next);
    if (k == 4) {
      const std::size_t columns = iqn.columnCount();
      h(x, out);  // the same x again
      ++evaluations;
      iqn.update(x, out, again);
      EXPECT_EQ(iqn.filteredLastUpdate(), 1u);
      EXPECT_EQ(iqn.columnCount(), columns);
      EXPECT_EQ(again, next);
    }
    x.swap(next);
  }
  iqn.endWindow(x, out);
  ASSERT_TRUE(converged);
  EXPECT_LE(evaluations, static_cast<int>(n) + 3);
  EXPECT_LT(relativeError(out, map.fixedPoint()), 1e-8);
}

TEST(AccelerationFilter, ColumnsNeverExceedTheCapOrTheVectorLength) {
  // Reused windows pile up columns; the cap min(max_columns, n) drops the oldest first.
  const std::size_t n = 10;
  const LinearMap base(kContracting, 8);
  const auto layout = BlockLayout::single("x", n);
  for (int cap : {4, 50}) {
    IqnIls_Degroote2009 iqn({.reusedWindows = 100, .maxColumns = cap, .filterLimit = 0.0});
    Vec x(n, 0.0);
    for (int w = 0; w < 5; ++w) {
      LinearMap map = base;
      map.b *= 1.0 + 0.1 * w;
      const auto run = runWindow(iqn, layout, map.map(), x, relativeLimit(layout), 100);
      EXPECT_TRUE(run.converged);
      EXPECT_LE(iqn.columnCount(), std::min<std::size_t>(std::size_t(cap), n));
      x = run.output;
    }
    EXPECT_EQ(iqn.columnCount(), std::min<std::size_t>(std::size_t(cap), n));
  }
}

// ---- A change of interface length -----------------------------------------------------------

TEST(AccelerationLayoutChange, ANewLengthDropsReusedColumnsAndStartsAfresh) {
  // Window 0 in R^10 leaves 10 columns. Window 1 has 8 values (particles lost): the columns
  // are dropped at beginWindow, the first update is the plain relaxation x + w0 r, and the
  // window converges in at most 8 + 2 evaluations. Window 2 has 8 values split into two
  // blocks (same length, other blocks): dropped again. Window 3 repeats window 2's layout:
  // its columns are kept, which is what makes the other two checks able to fail.
  IqnIls_Degroote2009 iqn({.relaxation = 0.3, .reusedWindows = 4});
  const LinearMap big(kExpanding, 9), small(spread(-1.6, 0.6, 8), 10);
  const auto layout10 = BlockLayout::single("x", 10);
  ASSERT_TRUE(
      runWindow(iqn, layout10, big.map(), Vec(10, 0.0), relativeLimit(layout10), 50).converged);
  EXPECT_EQ(iqn.columnCount(), 10u);

  const auto layout8 = BlockLayout::single("x", 8);
  iqn.beginWindow(layout8);
  EXPECT_EQ(iqn.columnCount(), 0u);
  Vec x(8, 0.5), out(8), next(8);
  small.map()(x, out);
  iqn.update(x, out, next);
  for (std::size_t i = 0; i < 8; ++i) EXPECT_DOUBLE_EQ(next[i], x[i] + 0.3 * (out[i] - x[i]));
  iqn.endWindow(x, out);
  const auto run8 = runWindow(iqn, layout8, small.map(), Vec(8, 0.0), relativeLimit(layout8), 50);
  EXPECT_TRUE(run8.converged);
  EXPECT_GT(iqn.columnCount(), 0u);

  const BlockLayout split({{"displacement", 4}, {"force", 4}});
  iqn.beginWindow(split);
  EXPECT_EQ(iqn.columnCount(), 0u);
  iqn.endWindow(Vec(8, 0.0), Vec(8, 1.0));
  const auto runSplit = runWindow(iqn, split, small.map(), Vec(8, 0.0), relativeLimit(split), 50);
  EXPECT_TRUE(runSplit.converged);
  EXPECT_LE(runSplit.evaluations, 10);
  const std::size_t kept = iqn.columnCount();
  ASSERT_GT(kept, 0u);
  iqn.beginWindow(split);
  EXPECT_EQ(iqn.columnCount(), kept);
  iqn.endWindow(Vec(8, 0.0), Vec(8, 0.0));
}

TEST(AccelerationLayoutChange, DiscardHistoryAndAnAbandonedWindowDropColumns) {
  const LinearMap map(kExpanding, 11);
  const auto layout = BlockLayout::single("x", 10);
  IqnIls_Degroote2009 iqn({.reusedWindows = 4});
  runWindow(iqn, layout, map.map(), Vec(10, 0.0), relativeLimit(layout), 50);
  ASSERT_GT(iqn.columnCount(), 0u);
  iqn.discardHistory();  // the same length, other particle ids
  EXPECT_EQ(iqn.columnCount(), 0u);

  runWindow(iqn, layout, map.map(), Vec(10, 0.0), relativeLimit(layout), 50);
  ASSERT_GT(iqn.columnCount(), 0u);
  iqn.beginWindow(layout);
  iqn.beginWindow(layout);  // the hub restarts the window
  EXPECT_EQ(iqn.columnCount(), 0u);
  iqn.endWindow(Vec(10, 0.0), Vec(10, 0.0));
}

TEST(AccelerationLayoutChange, RelaxationsFollowAChangingLength) {
  // Constant relaxation and Aitken carry nothing across windows but must accept any length;
  // Aitken starts every window, the changed ones too, from omega_0.
  Aitken_Kuttler2008 aitken({.relaxation = 0.4});
  ConstantRelaxation constant({.relaxation = 0.4});
  for (std::size_t n : {10u, 7u, 12u}) {
    const LinearMap map(spread(-0.5, 0.8, n), 12);
    const auto layout = BlockLayout::single("x", n);
    for (Acceleration* acc :
         {static_cast<Acceleration*>(&aitken), static_cast<Acceleration*>(&constant)}) {
      const auto run = runWindow(*acc, layout, map.map(), Vec(n, 0.0), relativeLimit(layout), 2000);
      EXPECT_TRUE(run.converged) << acc->name() << " n " << n;
    }
    aitken.beginWindow(layout);
    EXPECT_EQ(aitken.relaxation(), 0.4);
    aitken.endWindow(Vec(n, 0.0), Vec(n, 0.0));
  }
}

// ---- The contract of Acceleration -----------------------------------------------------------

std::vector<std::unique_ptr<Acceleration>> oneOfEach() {
  std::vector<std::unique_ptr<Acceleration>> all;
  all.push_back(std::make_unique<ConstantRelaxation>(ConstantRelaxation::Params{}));
  all.push_back(std::make_unique<Aitken_Kuttler2008>(Aitken_Kuttler2008::Params{}));
  all.push_back(std::make_unique<IqnIls_Degroote2009>(IqnIls_Degroote2009::Params{}));
  return all;
}

template <class E>
std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "no exception of the expected type";
  return {};
}

TEST(AccelerationContract, MisuseIsAnErrorThatSaysWhat) {
  const BlockLayout layout({{"displacement", 4}, {"force", 6}});
  for (auto& acc : oneOfEach()) {
    Vec x(10, 0.0), out(10, 1.0), next(10);
    EXPECT_NE(messageOf<std::logic_error>([&] {
                acc->update(x, out, next);
              }).find("update() outside a window"),
              std::string::npos);
    acc->beginWindow(layout);
    Vec shortOut(9, 1.0);
    EXPECT_NE(messageOf<std::invalid_argument>([&] {
                acc->update(x, shortOut, next);
              }).find("output has 9 values, the window's layout 10"),
              std::string::npos);
    out[4 + 3] = std::numeric_limits<double>::quiet_NaN();
    const auto nan = messageOf<NumericalError>([&] { acc->update(x, out, next); });
    EXPECT_NE(nan.find("output block \"force\" value 3 is"), std::string::npos) << nan;
    out[7] = 1.0;
    acc->update(x, out, next);
    acc->endWindow(x, out);
    EXPECT_NE(messageOf<std::logic_error>([&] {
                acc->endWindow(x, out);
              }).find("endWindow() outside a window"),
              std::string::npos);
  }
}

TEST(AccelerationContract, NextMayAliasInputOrOutputAndRunsRepeatBitwise) {
  // The same sequence of evaluations through separate buffers, with next written over the
  // input, and over the output: every method must give the same bits (and twice the same).
  const LinearMap map(kExpanding, 13);
  const auto layout = BlockLayout::single("x", 10);
  const auto h = map.map();
  enum class Alias { None, Input, Output };
  auto iterate = [&](Acceleration& acc, Alias alias) {
    Vec x(10, 0.0), out(10), next(10);
    acc.beginWindow(layout);
    for (int k = 0; k < 8; ++k) {
      h(x, out);
      if (alias == Alias::None) {
        acc.update(x, out, next);
        x = next;
      } else if (alias == Alias::Input) {
        acc.update(x, out, x);
      } else {
        acc.update(x, out, out);
        x = out;
      }
    }
    acc.endWindow(x, out);
    return x;
  };
  for (std::size_t m = 0; m < oneOfEach().size(); ++m) {
    auto fresh = [&] { return std::move(oneOfEach()[m]); };
    const auto reference = iterate(*fresh(), Alias::None);
    EXPECT_EQ(iterate(*fresh(), Alias::None), reference) << fresh()->name();
    EXPECT_EQ(iterate(*fresh(), Alias::Input), reference) << fresh()->name();
    EXPECT_EQ(iterate(*fresh(), Alias::Output), reference) << fresh()->name();
  }
}

TEST(AccelerationContract, BlockLayoutRefusesUnnamedOrRepeatedBlocks) {
  EXPECT_NE(messageOf<std::invalid_argument>([] {
              BlockLayout({{"force", 2}, {"force", 3}});
            }).find("\"force\" appears twice"),
            std::string::npos);
  EXPECT_NE(messageOf<std::invalid_argument>([] {
              BlockLayout({{"", 2}});
            }).find("no name"),
            std::string::npos);
  const BlockLayout layout({{"displacement", 2}, {"empty", 0}, {"force", 3}});
  EXPECT_EQ(layout.size(), 5u);
  EXPECT_EQ(layout.offset(2), 2u);
  EXPECT_EQ(layout.find("force"), 2u);
  EXPECT_FALSE(layout.find("pressure"));
}

// ---- The convergence measure ----------------------------------------------------------------

TEST(AccelerationConvergence, ReportsEachBlocksNormsAndAppliesItsLimits) {
  // displacement: r = (3e-4, 4e-4), |r| = 5e-4 = |x~| (x = 0); force: x = (10, 0),
  // x~ = (10, 1): |r| = 1, |x~| = sqrt(101) = 10.05; pressure: no limit.
  const BlockLayout layout({{"displacement", 2}, {"force", 2}, {"pressure", 1}});
  const Vec x{0.0, 0.0, 10.0, 0.0, 5.0}, out{3e-4, 4e-4, 10.0, 1.0, 7.0};
  auto report = [&](double forceRelative) {
    return ConvergenceMeasure({{"displacement", 1e-3, 0.0}, {"force", 0.0, forceRelative}})
        .measure(layout, x, out);
  };
  const auto tight = report(0.09);  // 1 > 0.09 * 10.05 = 0.904
  ASSERT_EQ(tight.blocks.size(), 3u);
  EXPECT_EQ(tight.blocks[0].block, "displacement");
  EXPECT_NEAR(tight.blocks[0].residualNorm, 5e-4, 1e-19);
  EXPECT_NEAR(tight.blocks[0].valueNorm, 5e-4, 1e-19);
  EXPECT_TRUE(tight.blocks[0].converged);  // 5e-4 <= 1e-3, the absolute limit
  EXPECT_DOUBLE_EQ(tight.blocks[1].residualNorm, 1.0);
  EXPECT_DOUBLE_EQ(tight.blocks[1].valueNorm, std::sqrt(101.0));
  EXPECT_FALSE(tight.blocks[1].converged);
  EXPECT_FALSE(tight.blocks[2].measured);
  EXPECT_DOUBLE_EQ(tight.blocks[2].residualNorm, 2.0);
  EXPECT_FALSE(tight.converged);
  const auto loose = report(0.1);  // 1 <= 0.1 * 10.05 = 1.005
  EXPECT_TRUE(loose.blocks[1].converged);
  EXPECT_TRUE(loose.converged);  // the unmeasured pressure does not take part
}

TEST(AccelerationConvergence, ADivergedIterationNeverConverges) {
  // Values ~1e200: a plain sum of squares is inf, and inf <= 1e-3 * inf would pass; so would an
  // inf value. NaN fails.
  const auto layout = BlockLayout::single("x", 2);
  const ConvergenceMeasure measure({{"x", 0.0, 1e-3}});
  const auto huge = measure.measure(layout, Vec{1e200, 1e200}, Vec{2e200, 1e200});
  EXPECT_DOUBLE_EQ(huge.blocks[0].residualNorm, 1e200);
  EXPECT_FALSE(huge.converged);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(measure.measure(layout, Vec{1.0, 1.0}, Vec{inf, 1.0}).converged);
  EXPECT_FALSE(measure.measure(layout, Vec{1.0, 1.0}, Vec{nan, 1.0}).converged);
  EXPECT_FALSE(
      ConvergenceMeasure({{"x", 1.0, 0.0}}).measure(layout, Vec{0, 0}, Vec{nan, 0}).converged);
}

TEST(AccelerationConvergence, BadLimitsAreErrorsNamingTheBlock) {
  auto message = [](std::vector<BlockLimit> limits) {
    return messageOf<ConfigError>([&] { ConvergenceMeasure m(std::move(limits)); });
  };
  EXPECT_NE(message({}).find("no block has a limit"), std::string::npos);
  EXPECT_NE(message({{"force", 0, 1e-3}, {"force", 1, 0}}).find("\"force\" has two limits"),
            std::string::npos);
  EXPECT_NE(message({{"force", -1, 1e-3}}).find("block \"force\": absolute = -1 must be"),
            std::string::npos);
  EXPECT_NE(message({{"force", 0, std::nan("")}}).find("relative = nan"), std::string::npos);
  EXPECT_NE(message({{"force", 0, 0}}).find("both 0, so it could never converge"),
            std::string::npos);
  const ConvergenceMeasure m({{"pressure", 0, 1e-3}});
  const BlockLayout layout({{"displacement", 1}, {"force", 1}});
  EXPECT_NE(messageOf<ConfigError>([&] {
              m.measure(layout, Vec{0, 0}, Vec{0, 0});
            })
                .find("names block \"pressure\", which the interface does not have; its blocks: "
                      "\"displacement\", \"force\""),
            std::string::npos);
}

// ---- The registry -----------------------------------------------------------------------------

std::string registryError(const AccelerationSettings& s) {
  return messageOf<ConfigError>([&] { makeAcceleration(s); });
}

TEST(AccelerationRegistry, BuildsEachMethodByNameWithItsParameters) {
  for (const auto& name : accelerationNames()) {
    AccelerationSettings s;
    s.method = name;
    EXPECT_EQ(makeAcceleration(s)->name(), name);
  }
  // A parameter that is set takes effect: the first update of IQN-ILS relaxes by it.
  AccelerationSettings s;
  s.method = "iqn_ils";
  s.relaxation = 0.3;
  s.scaling = "none";
  const auto acc = makeAcceleration(s);
  const auto layout = BlockLayout::single("x", 2);
  Vec next(2);
  acc->beginWindow(layout);
  acc->update(Vec{1.0, 2.0}, Vec{2.0, 4.0}, next);
  EXPECT_EQ(next, (Vec{1.3, 2.6}));
}

TEST(AccelerationRegistry, AnUnknownNameListsTheValidOnes) {
  AccelerationSettings s;
  s.method = "newton";
  EXPECT_NE(registryError(s).find("unknown acceleration \"newton\"; valid: \"constant\", "
                                  "\"aitken\", \"iqn_ils\""),
            std::string::npos);
  s.method = "IQN-ILS";  // preCICE's spelling
  const auto m = registryError(s);
  EXPECT_NE(m.find("unknown acceleration \"IQN-ILS\" (did you mean \"iqn_ils\"?); valid: "
                   "\"constant\", \"aitken\", \"iqn_ils\""),
            std::string::npos)
      << m;
  s.method = "aitken";
  s.scaling = "values";
  EXPECT_NE(registryError(s).find("unknown scaling \"values\" (did you mean \"value\"?); valid: "
                                  "\"value\", \"none\""),
            std::string::npos);
}

TEST(AccelerationRegistry, AParameterTheMethodDoesNotTakeIsAnError) {
  AccelerationSettings s;
  s.method = "aitken";
  s.reusedWindows = 4;
  EXPECT_NE(registryError(s).find("acceleration \"aitken\" has no parameter reused_windows; its "
                                  "parameters: \"relaxation\", \"min_relaxation\", "
                                  "\"max_relaxation\", \"scaling\""),
            std::string::npos);
  s = {};
  s.method = "constant";
  s.scaling = "value";
  EXPECT_NE(registryError(s).find("\"constant\" has no parameter scaling"), std::string::npos);
}

TEST(AccelerationRegistry, OutOfRangeParametersAreNamed) {
  struct Case {
    std::string method;
    std::function<void(AccelerationSettings&)> set;
    std::string message;
  };
  const std::vector<Case> cases{
      {"constant", [](auto& s) { s.relaxation = 0.0; }, "relaxation = 0 is outside (0, 1]"},
      {"constant", [](auto& s) { s.relaxation = 1.5; }, "relaxation = 1.5 is outside (0, 1]"},
      {"aitken", [](auto& s) { s.relaxation = std::nan(""); }, "relaxation = nan is outside"},
      {"aitken", [](auto& s) { s.minRelaxation = 0.0; }, "min_relaxation = 0 is outside (0, inf)"},
      {"aitken", [](auto& s) { s.maxRelaxation = 0.3; },
       "max_relaxation = 0.3 is outside [0.5, inf)"},
      {"iqn_ils", [](auto& s) { s.relaxation = -0.1; }, "relaxation = -0.1 is outside (0, 1]"},
      {"iqn_ils", [](auto& s) { s.reusedWindows = -1; }, "reused_windows = -1 is outside [0, inf)"},
      {"iqn_ils", [](auto& s) { s.maxColumns = 0; }, "max_columns = 0 is outside [1, inf)"},
      {"iqn_ils", [](auto& s) { s.filterLimit = 1.0; }, "filter_limit = 1 is outside [0, 1)"},
      {"iqn_ils", [](auto& s) { s.filterLimit = -1e-3; },
       "filter_limit = -0.001 is outside [0, 1)"},
  };
  for (const auto& c : cases) {
    AccelerationSettings s;
    s.method = c.method;
    c.set(s);
    const auto m = registryError(s);
    EXPECT_NE(m.find("acceleration \"" + c.method + "\": " + c.message), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace sphdem::coupling::acceleration::testing
