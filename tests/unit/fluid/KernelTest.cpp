// Properties every kernel in the registry must have (paper Eqs. 38-39): normalisation,
// partition of unity on a lattice, zero gradient sum on a symmetric lattice, the analytic
// gradient against finite differences, and compact support.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "common/Error.hpp"
#include "fluid_sph/KernelRegistry.hpp"

using namespace sphdem;
using namespace sphdem::fluid;

namespace {

class EveryKernel : public ::testing::TestWithParam<std::string> {
 protected:
  static constexpr double dp = 0.01;
};

// Lattice offsets (i dp, j dp) within the support around the origin.
template <class F>
void forLattice(double dp, double support, F&& f) {
  const int n = static_cast<int>(std::ceil(support / dp)) + 1;
  for (int j = -n; j <= n; ++j)
    for (int i = -n; i <= n; ++i) f(i * dp, j * dp);
}

}  // namespace

TEST_P(EveryKernel, IntegratesToOne) {
  for (double ratio : {1.0, 1.25, 1.5}) {
    AnyKernel any = makeKernel(GetParam(), ratio * dp);
    const Kernel& k = asKernel(any);
    // Simpson's rule on [0, 2h] with the breakpoints h and 2h on nodes: the integrand r W(r) is
    // a piecewise polynomial of degree <= 6, so 4000 intervals leave an error far below 1e-9.
    const int n = 4000;
    const double a = 0, b = k.support(), dr = (b - a) / n;
    double sum = 0;
    for (int i = 0; i <= n; ++i) {
      const double r = a + i * dr;
      const double wgt = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
      sum += wgt * r * k.value(r);
    }
    const double integral = 2 * std::numbers::pi * sum * dr / 3;
    EXPECT_NEAR(integral, 1.0, 1e-9) << GetParam() << " h = " << ratio << " dp";
  }
}

TEST_P(EveryKernel, LatticeSumIsPartitionOfUnity) {
  // Σ_j (m_j/ρ_j) W_ij with m/ρ = dp² on a square lattice is the kernel's lattice quadrature,
  // not exact: measured errors are 3.8 % (Wendland) at h = 1.0 dp and 1.4 % at h = 1.25 dp,
  // less for the cubic spline and at h = 1.5 dp. Tolerances 5 % and 2 % still catch a wrong
  // C_h (the paper's 15/(14π h²) for the cubic spline gives a sum of 3).
  for (double ratio : {1.0, 1.25, 1.5}) {
    AnyKernel any = makeKernel(GetParam(), ratio * dp);
    const Kernel& k = asKernel(any);
    for (double shift : {0.0, 0.3, 0.5}) {  // at a node, and between nodes
      double sum = 0;
      forLattice(dp, k.support(), [&](double x, double y) {
        sum += dp * dp * k.value(std::hypot(x - shift * dp, y - 0.2 * shift * dp));
      });
      EXPECT_NEAR(sum, 1.0, ratio < 1.2 ? 0.05 : 0.02) << GetParam() << " h/dp " << ratio;
    }
  }
}

TEST_P(EveryKernel, GradientSumVanishesOnSymmetricLattice) {
  AnyKernel any = makeKernel(GetParam(), 1.25 * dp);
  const Kernel& k = asKernel(any);
  double sx = 0, sy = 0, scale = 0;
  forLattice(dp, k.support(), [&](double x, double y) {
    const double r = std::hypot(x, y);
    const double f = k.gradientFactor(r);
    sx += f * (0 - x);  // ∇_i W(x_i − x_j) with x_i at the origin
    sy += f * (0 - y);
    scale += std::fabs(f) * r;
  });
  // Every term has its mirror image: the sum is zero up to round-off of O(1e-16) per term.
  EXPECT_LT(std::fabs(sx), 1e-13 * scale);
  EXPECT_LT(std::fabs(sy), 1e-13 * scale);
  EXPECT_GT(scale, 0);
}

TEST_P(EveryKernel, GradientMatchesFiniteDifferences) {
  AnyKernel any = makeKernel(GetParam(), 1.25 * dp);
  const Kernel& k = asKernel(any);
  const double h = k.h(), e = 1e-6 * h;
  for (double q = 0.05; q < 1.999; q += 0.0731) {
    const double r = q * h;
    const double fd = (k.value(r + e) - k.value(r - e)) / (2 * e);
    // Central differences err by O(e² W''') ~ 1e-12 relative; 1e-6 of the kernel's largest
    // slope (W(0)/h) leaves room for round-off in the difference (W(0) 1e-16 / e).
    EXPECT_NEAR(k.derivative(r), fd, 1e-6 * k.value(0) / h) << GetParam() << " q = " << q;
    EXPECT_NEAR(k.gradientFactor(r) * r, k.derivative(r), 1e-12 * k.value(0) / h);
  }
}

TEST_P(EveryKernel, HasCompactSupportAndDecreases) {
  AnyKernel any = makeKernel(GetParam(), 1.25 * dp);
  const Kernel& k = asKernel(any);
  EXPECT_EQ(k.name(), GetParam());
  EXPECT_DOUBLE_EQ(k.support(), 2 * k.h());
  EXPECT_EQ(k.value(k.support()), 0.0);
  EXPECT_EQ(k.value(1.01 * k.support()), 0.0);
  EXPECT_EQ(k.gradientFactor(1.01 * k.support()), 0.0);
  EXPECT_NEAR(k.value(0.9999 * k.support()), 0.0, 1e-6 * k.value(0));  // continuous at 2h
  double prev = k.value(0);
  for (double q = 0.01; q < 2; q += 0.01) {
    const double w = k.value(q * k.h());
    EXPECT_GT(w, 0) << q;
    EXPECT_LT(w, prev) << q;
    EXPECT_LE(k.gradientFactor(q * k.h()), 0) << q;
    prev = w;
  }
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryKernel, ::testing::ValuesIn(kernelNames()));

TEST(KernelRegistry, UnknownNameListsValidOnes) {
  try {
    makeKernel("gaussian", 0.01);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("gaussian"), std::string::npos) << m;
    EXPECT_NE(m.find("\"wendland\""), std::string::npos) << m;
    EXPECT_NE(m.find("\"cubic_spline\""), std::string::npos) << m;
  }
}
