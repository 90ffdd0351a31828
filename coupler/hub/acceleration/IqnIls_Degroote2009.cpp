#include "acceleration/IqnIls_Degroote2009.hpp"

#include <algorithm>

#include "acceleration/ParameterCheck.hpp"

namespace sphdem::coupling::acceleration {
namespace {

std::span<double> view(Eigen::VectorXd& v) {
  return {v.data(), static_cast<std::size_t>(v.size())};
}
Eigen::Map<const Eigen::VectorXd> map(std::span<const double> v) {
  return {v.data(), static_cast<Eigen::Index>(v.size())};
}

}  // namespace

IqnIls_Degroote2009::IqnIls_Degroote2009(Params p) : p_(p), scaling_(p.scaling) {
  requireOpenClosed(name(), "relaxation", p_.relaxation, 0.0, 1.0);
  requireAtLeast(name(), "reused_windows", static_cast<long long>(p_.reusedWindows), 0LL);
  requireAtLeast(name(), "max_columns", static_cast<long long>(p_.maxColumns), 1LL);
  // |R_ii| <= |S v_i| always, so a limit of 1 would drop every column.
  requireClosedOpen(name(), "filter_limit", p_.filterLimit, 0.0, 1.0);
}

void IqnIls_Degroote2009::doBeginWindow() {
  havePrevious_ = false;  // no difference across a window boundary
  filtered_ = 0;
  scaling_.beginWindow(layout());
}

void IqnIls_Degroote2009::doEndWindow(std::span<const double> input,
                                      std::span<const double> output) {
  record(input, output);  // the last (converged) secant pair is the most accurate one
  // Keep the columns of the last reused_windows windows, this one included.
  const auto reuse = static_cast<std::uint64_t>(p_.reusedWindows);
  std::erase_if(columns_, [&](const Column& c) { return c.window + reuse <= window_; });
  ++window_;
  havePrevious_ = false;
}

void IqnIls_Degroote2009::doDiscardHistory() {
  columns_.clear();
  havePrevious_ = false;
  scaling_.forget();
  if (inWindow()) scaling_.beginWindow(layout());
}

void IqnIls_Degroote2009::record(std::span<const double> input, std::span<const double> output) {
  const auto x = map(input), xt = map(output);
  residual_ = xt - x;
  if (havePrevious_) {
    // The newest secant pair dr_{k-1}, dx~_{k-1}; then the cap, oldest out first.
    columns_.push_front(Column{residual_ - previousResidual_, xt - previousOutput_, window_});
    const std::size_t cap =
        std::min<std::size_t>(static_cast<std::size_t>(p_.maxColumns), input.size());
    while (columns_.size() > cap) columns_.pop_back();
  }
  scaling_.observe(layout(), output);
  // Saved before next is written: next may alias input or output.
  previousResidual_ = residual_;
  previousOutput_ = xt;
  havePrevious_ = true;
}

void IqnIls_Degroote2009::doUpdate(std::span<const double> input, std::span<const double> output,
                                   std::span<double> next) {
  filtered_ = 0;
  record(input, output);
  if (!columns_.empty()) factorizeFiltered();
  if (columns_.empty()) {
    // x_{k+1} = x_k + w0 r_k (the residual was copied out before next is written).
    const Eigen::VectorXd relaxed = map(input) + p_.relaxation * residual_;
    std::copy(relaxed.begin(), relaxed.end(), next.begin());
    return;
  }
  quasiNewtonStep(output, next);
}

void IqnIls_Degroote2009::factorizeFiltered() {
  const Eigen::Index n = residual_.size();
  const auto m = static_cast<Eigen::Index>(columns_.size());
  q_.resize(n, m);
  r_.setZero(m, m);
  Eigen::VectorXd v(n);
  std::vector<bool> keep(columns_.size(), false);
  Eigen::Index kept = 0;
  for (std::size_t j = 0; j < columns_.size(); ++j) {
    scaling_.apply(layout(), view(columns_[j].dr), view(v));
    const double columnNorm = v.norm();
    // Modified Gram-Schmidt against the kept (newer) columns, twice for orthogonality.
    Eigen::VectorXd h = Eigen::VectorXd::Zero(kept);
    for (int pass = 0; pass < 2; ++pass) {
      for (Eigen::Index i = 0; i < kept; ++i) {
        const double c = q_.col(i).dot(v);
        v -= c * q_.col(i);
        h[i] += c;
      }
    }
    const double rjj = v.norm();
    // The filter: |R_jj| <= eps |S v_j| drops the column; a zero column always goes.
    if (!(rjj > p_.filterLimit * columnNorm && rjj > 0.0)) continue;
    q_.col(kept) = v / rjj;
    r_.col(kept).head(kept) = h;
    r_(kept, kept) = rjj;
    keep[j] = true;
    ++kept;
  }
  // Drop the filtered columns from V and W for good (their order is kept).
  std::size_t j = 0;
  std::erase_if(columns_, [&](const Column&) { return !keep[j++]; });
  filtered_ = keep.size() - columns_.size();
  q_.conservativeResize(n, kept);
  r_.conservativeResize(kept, kept);
}

void IqnIls_Degroote2009::quasiNewtonStep(std::span<const double> output, std::span<double> next) {
  const Eigen::Index m = r_.cols();
  scaledResidual_.resize(residual_.size());
  scaling_.apply(layout(), view(residual_), view(scaledResidual_));
  // R a = -Q^T S r_k by back substitution (R is upper triangular with |R_ii| > 0).
  Eigen::VectorXd a(m);
  for (Eigen::Index i = m - 1; i >= 0; --i) {
    double s = -q_.col(i).dot(scaledResidual_);
    for (Eigen::Index c = i + 1; c < m; ++c) s -= r_(i, c) * a[c];
    a[i] = s / r_(i, i);
  }
  // x_{k+1} = x~_k + W a, the columns summed in their order.
  Eigen::VectorXd correction = Eigen::VectorXd::Zero(residual_.size());
  for (Eigen::Index c = 0; c < m; ++c)
    correction += a[c] * columns_[static_cast<std::size_t>(c)].dxt;
  for (std::size_t i = 0; i < next.size(); ++i)
    next[i] = output[i] + correction[static_cast<Eigen::Index>(i)];
}

}  // namespace sphdem::coupling::acceleration
