#include "fluid_sph/NeighbourList.hpp"

#include <omp.h>

#include <algorithm>

// SPHDEM_FLUID_CLONES: see FluidSolver.cpp.
#if defined(SPHDEM_FLUID_CLONES)
#define SPHDEM_LIST_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define SPHDEM_LIST_CLONES
#endif
#if defined(__GNUC__)
#define SPHDEM_INLINE __attribute__((always_inline))
#else
#define SPHDEM_INLINE
#endif

namespace sphdem::fluid {

namespace {
constexpr std::int32_t kFluid = static_cast<std::int32_t>(Kind::Fluid);
constexpr std::int32_t kBoundary = static_cast<std::int32_t>(Kind::Boundary);
constexpr std::int32_t kRun = 128;  // candidates tested per vectorised run
}  // namespace

// One thread's contiguous range of particles into its segment.
SPHDEM_LIST_CLONES NeighbourList::Totals NeighbourList::buildRange(const Inputs& in,
                                                                   std::size_t lo,
                                                                   std::size_t hi,
                                                                   std::vector<std::int32_t>& seg) {
  Totals t;
  std::size_t used = 0;
  for (std::size_t i = lo; i < hi; ++i) {
    const bool fluid = in.kind[i] == kFluid;
    if (!fluid && !in.wallLists && in.kind[i] == kBoundary) {
      counts_[i] = 0;
      continue;
    }
    std::int32_t rb[3], re[3];
    const int ranges = in.grid->candidateRanges(i, rb, re);
    std::size_t candidates = 0;
    for (int r = 0; r < ranges; ++r) candidates += static_cast<std::size_t>(re[r] - rb[r]);
    if (used + candidates > seg.size())  // grows during the first steps only
      seg.resize(std::max(seg.size() + seg.size() / 2, used + candidates + 24 * (hi - i)));
    std::int32_t* out = seg.data() + used;
    std::size_t c = 0;
    for (int r = 0; r < ranges; ++r) c = listRun(in, i, fluid, rb[r], re[r], out, c);
    counts_[i] = static_cast<std::int32_t>(c);
    used += c;
    t.maxCount = std::max(t.maxCount, static_cast<int>(c));
    if (fluid) {
      t.pairs += static_cast<long long>(c);
      ++t.listedFluid;
    }
  }
  // The segment no longer moves: point each particle at its slice.
  std::size_t offset = 0;
  for (std::size_t i = lo; i < hi; ++i) {
    begin_[i] = seg.data() + offset;
    offset += static_cast<std::size_t>(counts_[i]);
  }
  return t;
}

// Two stages per run of candidates: the distance test in a loop the compiler vectorises, then
// a branch-free compaction (a branch on the hit is mispredicted on most of the 2/3 of
// candidates that miss); the particle itself is skipped by position, not tested for.
SPHDEM_INLINE inline std::size_t NeighbourList::listRun(const Inputs& in, std::size_t i,
                                                        bool fluid, std::int32_t b,
                                                        std::int32_t e, std::int32_t* out,
                                                        std::size_t c) {
  const std::int32_t self = in.rank[i];
  const double xi = in.x[self], yi = in.y[self];
  for (std::int32_t k0 = b; k0 < e; k0 += kRun) {
    const std::int32_t len = std::min(kRun, e - k0);
    alignas(64) double r2[kRun];
    const double* xk = in.x + k0;
    const double* yk = in.y + k0;
    for (std::int32_t q = 0; q < len; ++q) {
      const double dx = xi - xk[q], dy = yi - yk[q];
      r2[q] = dx * dx + dy * dy;
    }
    const std::int32_t* sk = in.sorted + k0;
    const std::int32_t* fk = in.fluid + k0;
    auto compact = [&](std::int32_t q0, std::int32_t q1) SPHDEM_INLINE {
      if (fluid) {
        for (std::int32_t q = q0; q < q1; ++q) {
          out[c] = sk[q];
          c += static_cast<std::size_t>(r2[q] < in.r2max);
        }
      } else {  // walls and structure list fluid neighbours only
        for (std::int32_t q = q0; q < q1; ++q) {
          out[c] = sk[q];
          c += static_cast<std::size_t>((r2[q] < in.r2max) & (fk[q] != 0));
        }
      }
    };
    const std::int32_t qs = self - k0;
    if (qs >= 0 && qs < len) {
      compact(0, qs);
      compact(qs + 1, len);
    } else {
      compact(0, len);
    }
  }
  return c;
}

void NeighbourList::build(const neighbours::CellGrid& grid, const ParticleSet& ps,
                          double radius, bool wallLists) {
  const std::size_t n = ps.size();
  const double r2max = radius * radius;
  const std::int32_t* kind = ps.kind.data();
  const auto order = grid.cellOrder();
  counts_.resize(n);
  begin_.resize(n);
  xs_.resize(n);
  ys_.resize(n);
  fluidS_.resize(n);
  rank_.resize(n);
  auto listed = [&](std::size_t i) {
    return kind[i] == kFluid || (wallLists || kind[i] != kBoundary);
  };
  // Contiguous ranges of particles per thread, each with the same number of listed particles
  // (the walls, listed or not, are bunched in cell order and would unbalance a plain split).
  const int threads = omp_get_max_threads();
  long long total = 0;
  for (std::size_t i = 0; i < n; ++i) total += listed(i) ? 1 : 0;
  bounds_.assign(static_cast<std::size_t>(threads) + 1, n);
  bounds_[0] = 0;
  {
    long long seen = 0;
    int t = 1;
    for (std::size_t i = 0; i < n && t < threads; ++i) {
      while (t < threads && seen >= total * t / threads) bounds_[static_cast<std::size_t>(t++)] = i;
      seen += listed(i) ? 1 : 0;
    }
  }
  if (segments_.size() < static_cast<std::size_t>(threads)) segments_.resize(threads);

  const double* x = ps.x.data();
  const double* y = ps.y.data();
  const std::int32_t* sorted = order.data();
  double* xs = xs_.data();
  double* ys = ys_.data();
  std::int32_t* fluidS = fluidS_.data();
  std::int32_t* rank = rank_.data();
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < n; ++k) {
    const auto j = static_cast<std::size_t>(sorted[k]);
    rank[j] = static_cast<std::int32_t>(k);
    xs[k] = x[j];
    ys[k] = y[j];
    fluidS[k] = kind[j] == kFluid ? 1 : 0;
  }

  long long pairs = 0, listedFluid = 0;
  int maxCount = 0;
  const Inputs in{&grid, xs, ys, sorted, rank_.data(), fluidS, kind, r2max, wallLists};
#pragma omp parallel reduction(+ : pairs, listedFluid) reduction(max : maxCount)
  for (int r = omp_get_thread_num(); r < threads; r += omp_get_num_threads()) {
    const std::size_t lo = bounds_[static_cast<std::size_t>(r)];
    const std::size_t hi = bounds_[static_cast<std::size_t>(r) + 1];
    const Totals t = buildRange(in, lo, hi, segments_[static_cast<std::size_t>(r)]);
    pairs += t.pairs;
    listedFluid += t.listedFluid;
    maxCount = std::max(maxCount, t.maxCount);
  }
  pairs_ = pairs;
  listed_ = listedFluid;
  maxCount_ = maxCount;
}

std::size_t NeighbourList::memoryBytes() const {
  std::size_t bytes = begin_.capacity() * sizeof(const std::int32_t*) +
                      counts_.capacity() * sizeof(std::int32_t) +
                      (xs_.capacity() + ys_.capacity()) * sizeof(double) +
                      (fluidS_.capacity() + rank_.capacity()) * sizeof(std::int32_t) +
                      bounds_.capacity() * sizeof(std::size_t);
  for (const auto& s : segments_) bytes += s.capacity() * sizeof(std::int32_t);
  return bytes;
}

}  // namespace sphdem::fluid
