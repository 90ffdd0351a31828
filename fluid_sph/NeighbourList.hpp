#pragma once
// Verlet-free neighbour lists rebuilt every step from the cell list (cells of side 2h, the 3×3
// block around each particle, r² < (2h)² test). Fluid particles list every neighbour; wall and
// structure particles list only their fluid neighbours (for the wall pressure and the reaction
// forces), and none at all when `wallLists` is false. The order of a particle's neighbours is
// cell order, then index, for any thread count, so every sum over them is deterministic.
//
// Layout (for speed; see fluid_sph/README.md, Performance): the candidate test streams over
// copies of the positions in cell order (contiguous, branch-free), and the lists are packed
// (compressed rows): each thread fills one segment for a contiguous range of particles, and
// of(i) points into it. No allocation once the segments have grown to their working size.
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
    return {begin_[i], static_cast<std::size_t>(counts_[i])};
  }
  /// Mean neighbours (of any kind) per fluid particle.
  double meanCount() const {
    return listed_ ? static_cast<double>(pairs_) / static_cast<double>(listed_) : 0.0;
  }
  long long pairs() const { return pairs_; }
  /// The longest list at the last build.
  int maxCount() const { return maxCount_; }
  /// Thread t built the lists of [threadBounds()[t], threadBounds()[t + 1]) (the same number of
  /// listed particles each).
  const std::vector<std::size_t>& threadBounds() const { return bounds_; }
  /// Bytes held by the lists and their build buffers (capacities).
  std::size_t memoryBytes() const;

 private:
  struct Inputs {
    const neighbours::CellGrid* grid;
    const double *x, *y;                        // positions in cell order
    const std::int32_t *sorted, *rank, *fluid;  // cell order -> index, index -> cell order
    const std::int32_t* kind;
    std::size_t n;  // particles
    double r2max;
    bool wallLists;
    bool avx2;  // the list test of listParticleAvx2 (NeighbourList.cpp)
  };
  struct Totals {
    long long pairs = 0, listedFluid = 0;
    int maxCount = 0;
  };
  Totals buildRange(const Inputs& in, std::size_t lo, std::size_t hi,
                    std::vector<std::int32_t>& seg);
  /// Appends to out[c...] the neighbours of i among cell-order positions [b, e); returns the
  /// new count.
  static std::size_t listRun(const Inputs& in, std::size_t i, bool fluid, std::int32_t b,
                             std::int32_t e, std::int32_t* out, std::size_t c);

  std::vector<const std::int32_t*> begin_;
  std::vector<std::int32_t> counts_;
  std::vector<std::vector<std::int32_t>> segments_;  // one per thread, reused
  std::vector<double> xs_, ys_;                      // positions in cell order
  std::vector<std::int32_t> fluidS_;                 // 1 where the particle is fluid, cell order
  std::vector<std::int32_t> rank_;                   // position of each particle in cell order
  std::vector<std::size_t> bounds_;                  // thread t builds [bounds_[t], bounds_[t+1])
  long long pairs_ = 0;
  long long listed_ = 0;
  int maxCount_ = 0;
};

}  // namespace sphdem::fluid
