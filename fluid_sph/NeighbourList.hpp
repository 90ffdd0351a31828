#pragma once
// Verlet-free neighbour lists rebuilt every step from the cell list (cells of side 2h, the 3×3
// block around each particle, r² < (2h)² test). Fluid particles list every neighbour; wall and
// structure particles list only their fluid neighbours (for the wall pressure and the reaction
// forces), and none at all when `wallLists` is false. Each particle owns a fixed
// slice of `stride` slots, so the parallel build writes without synchronisation and the order
// of neighbours (cell order, then index) is deterministic for any thread count. The stride
// grows (and the build repeats) if a particle has more neighbours than fit.
#include <cstdint>
#include <span>
#include <vector>

#include "common/neighbours/CellGrid.hpp"
#include "fluid_sph/ParticleSet.hpp"

namespace sphdem::fluid {

class NeighbourList {
 public:
  void build(const neighbours::CellGrid& grid, const ParticleSet& ps, double radius,
             bool wallLists);

  std::span<const std::int32_t> of(std::size_t i) const {
    return {slots_.data() + i * static_cast<std::size_t>(stride_),
            static_cast<std::size_t>(counts_[i])};
  }
  /// Mean neighbours (of any kind) per fluid particle.
  double meanCount() const {
    return listed_ ? static_cast<double>(pairs_) / static_cast<double>(listed_) : 0.0;
  }
  long long pairs() const { return pairs_; }

 private:
  int stride_ = 48;
  std::vector<std::int32_t> counts_;
  std::vector<std::int32_t> slots_;
  long long pairs_ = 0;
  long long listed_ = 0;
};

}  // namespace sphdem::fluid
