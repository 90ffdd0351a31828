#pragma once
// Verlet-free neighbour lists rebuilt every step from the cell list (cells of side 2h, the 3×3
// block around each particle, r² < (2h)² test). Fluid particles list every neighbour; wall and
// structure particles list only their fluid neighbours (for the wall pressure and the reaction
// forces); wall (Kind::Boundary) particles list none at all when `wallLists` is false, while
// structure particles always list theirs (the reaction forces need them). The order of a
// particle's neighbours is cell order, then index, for any thread count, so every sum over
// them is deterministic. tests/unit/fluid/NeighbourListTest.cpp holds both list tests (AVX2 and
// scalar) to a brute-force search.
//
// Layout (for speed; see fluid_sph/README.md, Performance): the candidate test streams over
// copies of the positions in cell order (contiguous, branch-free), and the lists are packed
// (compressed rows): each thread fills one segment for a contiguous range of particles, and
// of(i) points into it. No allocation once the segments have grown to their working size.
#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "fluid_sph/ParticleSet.hpp"

namespace sphdem::fluid {

class NeighbourList {
 public:
  /// The whole rebuild on the OpenMP threads (call it outside a parallel region).
  void build(const ParticleSet& ps, double radius, bool wallLists);

  // The rebuild in phases, so that FluidSolver::step runs it inside its one parallel region
  // (fork/join and barriers cost futex round trips; see fluid_sph/README.md, Performance).
  /// Serial, outside any region: sizes the buffers for ps and splits the particles into
  /// `threads` contiguous list ranges. With `kindsMoved` false the caller promises that no
  /// particle changed kind or place in the arrays since the last prepare(), and the last split
  /// is kept when the count, thread count and wallLists are the same (the split only balances
  /// the threads: any split gives the same numbers).
  void prepare(const ParticleSet& ps, bool wallLists, int threads, bool kindsMoved = true);
  /// Orphaned: every thread of a region, or one thread outside any. Bins the particles into
  /// cells of side `radius` (the cell order of neighbours::CellGrid::build: row-major cells,
  /// increasing index within a cell) and copies the positions in cell order; ends with a
  /// barrier.
  void bin(const ParticleSet& ps, double radius);
  /// Orphaned, after bin(): range r is listed by thread r of the team, no barrier at the end
  /// (range r's lists may be read by thread r at once, by the others after a barrier).
  void buildLists();
  /// Serial, after the region: the totals of the last buildLists().
  void finish();
  /// Particle indices in cell order (of the last bin()).
  std::span<const std::int32_t> cellOrder() const { return sorted_; }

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

  /// For tests: false makes the next builds take the scalar candidate test (listRun) even where
  /// the AVX2 one (listParticleAvx2) is available, so that both can be checked; both give the
  /// same lists. Default true.
  void allowAvx2(bool allowed) { allowAvx2_ = allowed; }
  /// Whether the builds take the AVX2 candidate test: compiled in (SPHDEM_FLUID_CLONES or an
  /// AVX2 target), the CPU has AVX2, and allowAvx2() was not switched off.
  bool usesAvx2() const;

 private:
  struct Inputs {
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

  int cellIndex(double px, double py) const {
    const int cx = std::clamp(static_cast<int>((px - x0_) / cellSize_), 0, nx_ - 1);
    const int cy = std::clamp(static_cast<int>((py - y0_) / cellSize_), 0, ny_ - 1);
    return cy * nx_ + cx;
  }
  /// The 3x3 block of cells around particle i as up to three ranges of cell-order positions
  /// (one per row, bottom row first); returns how many.
  int candidateRanges(std::size_t i, std::int32_t (&b)[3], std::int32_t (&e)[3]) const;

  // Cell grid (bin()).
  double x0_ = 0, y0_ = 0, cellSize_ = 1;
  int nx_ = 0, ny_ = 0;
  std::vector<std::int32_t> cellStart_, cellOf_, sorted_;
  std::vector<std::array<double, 4>> box_;               // per thread: its points' bounding box
  std::vector<std::vector<std::int32_t>> binCount_;      // per thread: counts over its cells
  std::vector<std::vector<std::int32_t>> binCursor_;     // per thread: insertion cursors
  std::vector<int> binFirst_;                            // per thread: its first cell
  std::size_t n_ = 0;
  const std::int32_t* kind_ = nullptr;  // of the particles given to prepare()
  bool wallLists_ = false;
  int threads_ = 1;
  double r2max_ = 0;
  std::vector<Totals> totals_;                           // per list range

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
  bool allowAvx2_ = true;
};

}  // namespace sphdem::fluid
