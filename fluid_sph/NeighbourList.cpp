#include "fluid_sph/NeighbourList.hpp"

#include <algorithm>

namespace sphdem::fluid {

void NeighbourList::build(const neighbours::CellGrid& grid, const ParticleSet& ps,
                          double radius, bool wallLists) {
  const std::size_t n = ps.size();
  const double r2max = radius * radius;
  const double* x = ps.x.data();
  const double* y = ps.y.data();
  const std::int32_t* kind = ps.kind.data();
  counts_.resize(n);
  for (;;) {
    slots_.resize(n * static_cast<std::size_t>(stride_));
    const int stride = stride_;
    int maxCount = 0;
    long long pairs = 0, listed = 0;
    std::int32_t* slots = slots_.data();
    std::int32_t* counts = counts_.data();
#pragma omp parallel for schedule(static) reduction(max : maxCount) reduction(+ : pairs, listed)
    for (std::size_t i = 0; i < n; ++i) {
      const bool fluid = kind[i] == static_cast<std::int32_t>(Kind::Fluid);
      if (!fluid && (!wallLists && kind[i] == static_cast<std::int32_t>(Kind::Boundary))) {
        counts[i] = 0;
        continue;
      }
      const double xi = x[i], yi = y[i];
      std::int32_t* out = slots + i * static_cast<std::size_t>(stride);
      int c = 0;
      grid.forEachCandidate(i, [&](std::size_t j) {
        const double dx = xi - x[j], dy = yi - y[j];
        if (dx * dx + dy * dy < r2max && j != i &&
            (fluid || kind[j] == static_cast<std::int32_t>(Kind::Fluid))) {
          if (c < stride) out[c] = static_cast<std::int32_t>(j);
          ++c;
        }
      });
      counts[i] = c;
      maxCount = std::max(maxCount, c);
      if (fluid) {
        pairs += c;
        ++listed;
      }
    }
    pairs_ = pairs;
    listed_ = listed;
    if (maxCount <= stride_) return;
    stride_ = maxCount + 16;  // rare: a compressed region; rebuild with room to spare
  }
}

}  // namespace sphdem::fluid
