#include "acceleration/BlockScaling.hpp"

#include <cassert>
#include <cmath>

#include "acceleration/Norm.hpp"

namespace sphdem::coupling::acceleration {

void BlockScaling::beginWindow(const BlockLayout& layout) {
  if (norms_.size() != layout.blockCount()) norms_.assign(layout.blockCount(), 1.0);
  measured_.assign(layout.blockCount(), mode_ == Mode::None);
}

void BlockScaling::observe(const BlockLayout& layout, std::span<const double> output) {
  assert(output.size() == layout.size() && norms_.size() == layout.blockCount());
  for (std::size_t b = 0; b < layout.blockCount(); ++b) {
    if (measured_[b]) continue;
    // A block with no load yet has no magnitude of its own: wait for one, keep the last s_b.
    const double s = norm2(layout.slice(output, b));
    if (s > 0.0 && std::isfinite(s)) {
      norms_[b] = s;
      measured_[b] = true;
    }
  }
}

void BlockScaling::forget() {
  norms_.clear();
  measured_.clear();
}

void BlockScaling::apply(const BlockLayout& layout, std::span<const double> v,
                         std::span<double> out) const {
  assert(v.size() == layout.size() && out.size() == layout.size());
  assert(norms_.size() == layout.blockCount());
  for (std::size_t b = 0; b < layout.blockCount(); ++b) {
    const double inverse = 1.0 / norms_[b];
    const std::size_t begin = layout.offset(b), end = begin + layout.blocks()[b].size;
    for (std::size_t i = begin; i < end; ++i) out[i] = v[i] * inverse;
  }
}

}  // namespace sphdem::coupling::acceleration
