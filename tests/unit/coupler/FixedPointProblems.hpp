#pragma once
// Fixed-point problems with known answers for the acceleration tests, and the hub's loop of
// one window written once (runWindow).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <random>
#include <span>
#include <vector>

#include "acceleration/Acceleration.hpp"
#include "acceleration/ConvergenceMeasure.hpp"

namespace sphdem::coupling::acceleration::testing {

using Map = std::function<void(std::span<const double> x, std::span<double> out)>;

/// Uniform in [-1, 1) from the raw 64 bits of a fixed-seed engine (std:: distributions differ
/// between standard libraries; this does not).
class Uniform {
 public:
  explicit Uniform(std::uint64_t seed) : engine_(seed) {}
  double operator()() { return static_cast<double>(engine_() >> 11) * 0x1.0p-52 - 1.0; }
  Eigen::VectorXd vector(Eigen::Index n) {
    Eigen::VectorXd v(n);
    for (Eigen::Index i = 0; i < n; ++i) v[i] = (*this)();
    return v;
  }

 private:
  std::mt19937_64 engine_;
};

/// H(x) = A x + b with A = Q diag(lambda) Q^T, Q a fixed-seed random orthogonal matrix: A is
/// symmetric with exactly the given eigenvalues, so every rate is known in closed form.
struct LinearMap {
  Eigen::MatrixXd a;
  Eigen::VectorXd b;

  LinearMap(const std::vector<double>& lambda, std::uint64_t seed) {
    const auto n = static_cast<Eigen::Index>(lambda.size());
    Uniform u(seed);
    Eigen::MatrixXd m(n, n);
    for (Eigen::Index j = 0; j < n; ++j) m.col(j) = u.vector(n);
    const Eigen::MatrixXd q = Eigen::HouseholderQR<Eigen::MatrixXd>(m).householderQ();
    Eigen::VectorXd l(n);
    for (Eigen::Index i = 0; i < n; ++i) l[i] = lambda[static_cast<std::size_t>(i)];
    a = q * l.asDiagonal() * q.transpose();
    b = u.vector(n);
  }
  Eigen::Index size() const { return b.size(); }
  /// x* = (I - A)^{-1} b.
  Eigen::VectorXd fixedPoint() const {
    return (Eigen::MatrixXd::Identity(size(), size()) - a).partialPivLu().solve(b);
  }
  Map map() const {
    return [this](std::span<const double> x, std::span<double> out) {
      Eigen::Map<Eigen::VectorXd>(out.data(), size()) =
          a * Eigen::Map<const Eigen::VectorXd>(x.data(), size()) + b;
    };
  }
};

/// n values evenly spread over [lo, hi].
inline std::vector<double> spread(double lo, double hi, std::size_t n) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i)
    v[i] = lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(n - 1);
  return v;
}

/// The added-mass model problem of Causin, Gerbeau & Nobile (2005, "Added-mass effect in the
/// design of partitioned algorithms for fluid-structure problems", CMAME 194), one backward-
/// Euler step of length dt per window:
///
///   structure S(f): a chain of N nodes of mass m_s, springs k between neighbours and to the two
///                   fixed ends:  (m_s/dt^2 + K) d = m_s/dt^2 (d_n + dt v_n) + f
///   fluid F(d):     an incompressible fluid that only adds mass:
///                   f = p - M_a (d - d_n - dt v_n)/dt^2,   M_a = m_a sum_j mu_j phi_j phi_j^T
///
/// with phi_j the chain's sine modes (they diagonalise K too) and mu_j = 1/j: the added mass
/// falls with the mode number, as CGN's potential-flow operator does (~ L/(j pi)). Mode j of
/// the serial map d -> S(F(d)) has the eigenvalue
///
///   lambda_j = -(m_a/m_s) mu_j / (1 + kappa_j),  kappa_j = 4 k dt^2 sin^2(j pi/(2(N+1))) / m_s,
///
/// so for m_a/m_s > 1 + kappa_1 the plain iteration diverges at the rate |lambda_1| whatever
/// dt: the added-mass instability. The parallel map [d, f] -> [S(f), F(d)] has eigenvalues
/// +-i sqrt(|lambda_j|) (its square is the serial map of each block).
struct AddedMassChain {
  int nodes = 8;
  double dt = 1e-3;            // s
  double structureMass = 0.1;  // m_s per node, kg
  double addedMass = 0.2;      // m_a, kg (m_a/m_s = 2)
  double stiffness = 1e4;      // k, N/m
  double load = 100.0;         // p per node, N

  Eigen::VectorXd d, v;  // the structure at the start of the window
  Eigen::MatrixXd addedMassMatrix;
  Eigen::PartialPivLU<Eigen::MatrixXd> structureLu, monolithicLu;

  void setUp() {
    const Eigen::Index n = nodes;
    Eigen::MatrixXd k = Eigen::MatrixXd::Zero(n, n), phi(n, n);
    for (Eigen::Index i = 0; i < n; ++i) {
      k(i, i) = 2 * stiffness;
      if (i > 0) k(i, i - 1) = k(i - 1, i) = -stiffness;
      for (Eigen::Index j = 0; j < n; ++j)
        phi(i, j) = std::sqrt(2.0 / (nodes + 1.0)) *
                    std::sin(std::numbers::pi * double(i + 1) * double(j + 1) / (nodes + 1.0));
    }
    Eigen::VectorXd mu(n);
    for (Eigen::Index j = 0; j < n; ++j) mu[j] = 1.0 / double(j + 1);
    addedMassMatrix = addedMass * phi * mu.asDiagonal() * phi.transpose();
    const Eigen::MatrixXd ms = structureMass * Eigen::MatrixXd::Identity(n, n);
    structureLu.compute(ms / (dt * dt) + k);
    monolithicLu.compute((ms + addedMassMatrix) / (dt * dt) + k);
    d = Eigen::VectorXd::Zero(n);
    v = Eigen::VectorXd::Zero(n);
  }

  /// |lambda_j| of the serial map (above), j = 1 ... N.
  double serialEigenvalue(int j) const {
    const double s = std::sin(std::numbers::pi * j / (2.0 * (nodes + 1)));
    const double kappa = 4 * stiffness * dt * dt * s * s / structureMass;
    return (addedMass / structureMass) / j / (1 + kappa);
  }

  Eigen::VectorXd predicted() const { return d + dt * v; }
  Eigen::VectorXd loads(double t) const {
    // A load that changes from window to window, so that each window is a new problem.
    return Eigen::VectorXd::Constant(
        nodes, load * (1.0 + 0.5 * std::sin(2 * std::numbers::pi * t / 0.02)));
  }
  Eigen::VectorXd structure(const Eigen::VectorXd& f) const {
    return structureLu.solve(structureMass / (dt * dt) * predicted() + f);
  }
  Eigen::VectorXd fluid(const Eigen::VectorXd& dNew, double t) const {
    return loads(t) - addedMassMatrix * (dNew - predicted()) / (dt * dt);
  }
  /// The monolithic step: what the converged partitioned iterations must give.
  Eigen::VectorXd monolithic(double t) const {
    return monolithicLu.solve(
        (structureMass * Eigen::MatrixXd::Identity(nodes, nodes) + addedMassMatrix) / (dt * dt) *
            predicted() +
        loads(t));
  }
  /// Ends the step with the converged displacement (backward Euler: v = (d - d_n)/dt).
  void advance(const Eigen::VectorXd& dNew) {
    v = (dNew - d) / dt;
    d = dNew;
  }

  /// The serial map on the displacement: fluid first, then the structure.
  Map serialMap(double t) const {
    return [this, t](std::span<const double> x, std::span<double> out) {
      const Eigen::Map<const Eigen::VectorXd> dIn(x.data(), nodes);
      Eigen::Map<Eigen::VectorXd>(out.data(), nodes) = structure(fluid(dIn, t));
    };
  }
  /// The parallel map on [displacement; force]: both solvers on the previous iterate.
  Map parallelMap(double t) const {
    return [this, t](std::span<const double> x, std::span<double> out) {
      const Eigen::Map<const Eigen::VectorXd> dIn(x.data(), nodes), fIn(x.data() + nodes, nodes);
      const Eigen::VectorXd dOut = structure(fIn), fOut = fluid(dIn, t);
      Eigen::Map<Eigen::VectorXd>(out.data(), nodes) = dOut;
      Eigen::Map<Eigen::VectorXd>(out.data() + nodes, nodes) = fOut;
    };
  }
};

/// What one window's iterations did.
struct WindowRun {
  int evaluations = 0;  ///< H evaluations, the converged one included
  bool converged = false;
  std::vector<double> residuals;  ///< |r_k|_2 of the whole vector, per evaluation
  std::vector<ConvergenceReport> reports;
  std::vector<double> x;       ///< the last iterate evaluated (the converged one if converged)
  std::vector<double> output;  ///< H(x)
};

/// The hub's loop of one window (Acceleration.hpp): evaluate, measure, update, until the
/// measure says converged or `maxEvaluations` evaluations were spent; the last evaluation goes
/// to endWindow().
inline WindowRun runWindow(Acceleration& acc, const BlockLayout& layout, const Map& h,
                           std::vector<double> x, const ConvergenceMeasure& measure,
                           int maxEvaluations) {
  WindowRun run;
  std::vector<double> out(x.size()), next(x.size());
  acc.beginWindow(layout);
  for (int k = 0;; ++k) {
    h(x, out);
    ++run.evaluations;
    double rr = 0;
    for (std::size_t i = 0; i < x.size(); ++i) rr += (out[i] - x[i]) * (out[i] - x[i]);
    run.residuals.push_back(std::sqrt(rr));
    run.reports.push_back(measure.measure(layout, x, out));
    run.converged = run.reports.back().converged;
    if (run.converged || k + 1 == maxEvaluations) break;
    acc.update(x, out, next);
    x.swap(next);
  }
  acc.endWindow(x, out);
  run.x = x;
  run.output = out;
  return run;
}

inline std::vector<double> toStd(const Eigen::VectorXd& v) {
  return {v.begin(), v.end()};
}

}  // namespace sphdem::coupling::acceleration::testing
