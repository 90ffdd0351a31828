#include "fluid_sph/NeighbourList.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <climits>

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
// The AVX2 list test (listParticleAvx2): where the clones are built (x86-64 GCC/Clang), picked
// at run time, or always where the whole build targets AVX2 (-march=native on such a CPU).
#if defined(SPHDEM_FLUID_CLONES) || defined(__AVX2__)
#define SPHDEM_LIST_AVX2 1
#include <immintrin.h>
#define SPHDEM_AVX2_TARGET __attribute__((target("avx2,popcnt")))
#endif

namespace sphdem::fluid {

namespace {
constexpr std::int32_t kFluid = static_cast<std::int32_t>(Kind::Fluid);
constexpr std::int32_t kBoundary = static_cast<std::int32_t>(Kind::Boundary);
constexpr std::int32_t kRun = 128;  // candidates tested per vectorised run
constexpr std::size_t kPad = 8;     // slack after a list: the AVX2 test stores 8 at a time

#if defined(SPHDEM_LIST_AVX2)
// kCompress[m]: the positions of the set bits of m (ascending), as vpermd lane indices.
constexpr std::array<std::array<std::int32_t, 8>, 256> makeCompressTable() {
  std::array<std::array<std::int32_t, 8>, 256> t{};
  for (int m = 0; m < 256; ++m) {
    int k = 0;
    for (int b = 0; b < 8; ++b)
      if (m & (1 << b)) t[m][k++] = b;
  }
  return t;
}
alignas(32) constexpr auto kCompress = makeCompressTable();

// Profile (callgrind, 20k dam break): the list build was 35 % of the step's instructions, most of
// it the scalar compaction (8 instructions per candidate, a chain through the count). Here 8
// candidates at a time: r² as in listRun (same operations, no FMA), the hit mask, and the hits'
// indices moved to the front with one permute and stored together. Same lists, same order.
SPHDEM_AVX2_TARGET std::size_t listParticleAvx2(const double* xs, const double* ys,
                                                const std::int32_t* sorted,
                                                const std::int32_t* fluidS, std::size_t n,
                                                std::int32_t self, bool fluid, double r2max,
                                                const std::int32_t* rb, const std::int32_t* re,
                                                int ranges, std::int32_t* out) {
  const __m256d xi = _mm256_set1_pd(xs[self]), yi = _mm256_set1_pd(ys[self]);
  const __m256d lim = _mm256_set1_pd(r2max);
  const __m256i zero = _mm256_setzero_si256();
  std::size_t c = 0;
  for (int r = 0; r < ranges; ++r) {
    std::int32_t k = rb[r];
    const std::int32_t e = re[r];
    for (; k < e && static_cast<std::size_t>(k) + 8 <= n; k += 8) {
      const __m256d dx0 = _mm256_sub_pd(xi, _mm256_loadu_pd(xs + k));
      const __m256d dy0 = _mm256_sub_pd(yi, _mm256_loadu_pd(ys + k));
      const __m256d dx1 = _mm256_sub_pd(xi, _mm256_loadu_pd(xs + k + 4));
      const __m256d dy1 = _mm256_sub_pd(yi, _mm256_loadu_pd(ys + k + 4));
      const __m256d r20 = _mm256_add_pd(_mm256_mul_pd(dx0, dx0), _mm256_mul_pd(dy0, dy0));
      const __m256d r21 = _mm256_add_pd(_mm256_mul_pd(dx1, dx1), _mm256_mul_pd(dy1, dy1));
      unsigned mask = static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(r20, lim, _CMP_LT_OQ))) |
                      static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(r21, lim, _CMP_LT_OQ))) << 4;
      if (!fluid) {  // walls and structure list fluid neighbours only
        const __m256i f = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(fluidS + k));
        mask &= static_cast<unsigned>(
            _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpgt_epi32(f, zero))));
      }
      if (self >= k && self < k + 8) mask &= ~(1u << (self - k));
      if (e - k < 8) mask &= (1u << (e - k)) - 1u;
      const __m256i idx = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(sorted + k));
      const __m256i perm = _mm256_load_si256(reinterpret_cast<const __m256i*>(kCompress[mask].data()));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + c),
                          _mm256_permutevar8x32_epi32(idx, perm));
      c += static_cast<std::size_t>(_mm_popcnt_u32(mask));
    }
    for (; k < e; ++k) {  // the last few of the arrays, one at a time
      const double dx = xs[self] - xs[k], dy = ys[self] - ys[k];
      out[c] = sorted[k];
      c += static_cast<std::size_t>((dx * dx + dy * dy < r2max) & (k != self) &
                                    (fluid || fluidS[k] != 0));
    }
  }
  return c;
}

bool haveAvx2() {
#if defined(__AVX2__)
  return true;
#else
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("popcnt");
#endif
}
#endif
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
    const int ranges = candidateRanges(i, rb, re);
    std::size_t candidates = 0;
    for (int r = 0; r < ranges; ++r) candidates += static_cast<std::size_t>(re[r] - rb[r]);
    if (used + candidates + kPad > seg.size())  // grows during the first steps only
      seg.resize(std::max(seg.size() + seg.size() / 2, used + candidates + kPad + 24 * (hi - i)));
    std::int32_t* out = seg.data() + used;
    std::size_t c = 0;
#if defined(SPHDEM_LIST_AVX2)
    if (in.avx2)
      c = listParticleAvx2(in.x, in.y, in.sorted, in.fluid, in.n, in.rank[i], fluid, in.r2max,
                           rb, re, ranges, out);
    else
#endif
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

int NeighbourList::candidateRanges(std::size_t i, std::int32_t (&b)[3],
                                   std::int32_t (&e)[3]) const {
  const int c = cellOf_[i];
  const int cx = c % nx_, cy = c / nx_;
  const int xlo = std::max(cx - 1, 0), xhi = std::min(cx + 1, nx_ - 1);
  int r = 0;
  for (int yy = std::max(cy - 1, 0); yy <= std::min(cy + 1, ny_ - 1); ++yy, ++r) {
    b[r] = cellStart_[static_cast<std::size_t>(yy * nx_ + xlo)];
    e[r] = cellStart_[static_cast<std::size_t>(yy * nx_ + xhi) + 1];
  }
  return r;
}

void NeighbourList::build(const ParticleSet& ps, double radius, bool wallLists) {
  prepare(ps, wallLists, omp_get_max_threads());
  if (omp_get_max_threads() > 1) {
#pragma omp parallel
    {
      bin(ps, radius);
      buildLists();
    }
  } else {  // no region: a team of one still pays a futex round trip per barrier
    bin(ps, radius);
    buildLists();
  }
  finish();
}

void NeighbourList::prepare(const ParticleSet& ps, bool wallLists, int threads, bool kindsMoved) {
  const std::size_t n = ps.size();
  const std::int32_t* kind = ps.kind.data();
  // The split is a serial pass over every particle: with 2 threads at 20k particles it was
  // ~0.9 % of the samples, run while the other thread waited (perf).
  const bool keepSplit = !kindsMoved && n == n_ && wallLists == wallLists_ && threads == threads_ &&
                         bounds_.size() == static_cast<std::size_t>(threads) + 1 &&
                         bounds_.back() == n;
  n_ = n;
  kind_ = kind;
  wallLists_ = wallLists;
  threads_ = threads;
  counts_.resize(n);
  begin_.resize(n);
  xs_.resize(n);
  ys_.resize(n);
  fluidS_.resize(n);
  rank_.resize(n);
  cellOf_.resize(n);
  sorted_.resize(n);
  const auto nt = static_cast<std::size_t>(threads);
  box_.resize(nt);
  binCount_.resize(nt);
  binCursor_.resize(nt);
  binFirst_.resize(nt);
  totals_.assign(nt, Totals{});
  auto listed = [&](std::size_t i) {
    return kind[i] == kFluid || (wallLists || kind[i] != kBoundary);
  };
  if (keepSplit) {
    if (segments_.size() < nt) segments_.resize(nt);
    return;
  }
  // Contiguous ranges of particles per thread, each with the same number of listed particles
  // (the walls, listed or not, are bunched in cell order and would unbalance a plain split).
  long long total = 0;
  for (std::size_t i = 0; i < n; ++i) total += listed(i) ? 1 : 0;
  bounds_.assign(nt + 1, n);
  bounds_[0] = 0;
  {
    long long seen = 0;
    int t = 1;
    for (std::size_t i = 0; i < n && t < threads; ++i) {
      while (t < threads && seen >= total * t / threads) bounds_[static_cast<std::size_t>(t++)] = i;
      seen += listed(i) ? 1 : 0;
    }
  }
  if (segments_.size() < nt) segments_.resize(nt);
}

// neighbours::CellGrid::build's stable counting sort on the team of the step's one parallel
// region (each thread bins a contiguous range into its own counts over the cells its points
// touch; within a cell thread t's points follow thread t-1's), with the copies in cell order
// written by the scatter itself (one pass less). Same cells, same order for any team.
void NeighbourList::bin(const ParticleSet& ps, double radius) {
  const std::size_t n = n_;
  if (n == 0) return;
  const auto t = static_cast<std::size_t>(omp_get_thread_num());
  const auto nt = static_cast<std::size_t>(omp_get_num_threads());
  const std::size_t lo = n * t / nt, hi = n * (t + 1) / nt;
  const double* x = ps.x.data();
  const double* y = ps.y.data();
  const std::int32_t* kind = ps.kind.data();
  {
    double xmin = x[lo < hi ? lo : 0], xmax = xmin, ymin = y[lo < hi ? lo : 0], ymax = ymin;
    for (std::size_t i = lo; i < hi; ++i) {
      xmin = std::min(xmin, x[i]), xmax = std::max(xmax, x[i]);
      ymin = std::min(ymin, y[i]), ymax = std::max(ymax, y[i]);
    }
    box_[t] = {xmin, xmax, ymin, ymax};
  }
#pragma omp barrier
  double xmin = box_[0][0], xmax = box_[0][1], ymin = box_[0][2], ymax = box_[0][3];
  for (std::size_t u = 1; u < nt; ++u) {
    xmin = std::min(xmin, box_[u][0]), xmax = std::max(xmax, box_[u][1]);
    ymin = std::min(ymin, box_[u][2]), ymax = std::max(ymax, box_[u][3]);
  }
  // cellIndex() of these, before the single below publishes them.
  const double x0 = xmin, y0 = ymin;
  const int nx = static_cast<int>((xmax - x0) / radius) + 1;
  const int ny = static_cast<int>((ymax - y0) / radius) + 1;
  auto cellOf = [&](double px, double py) {
    const int cx = std::clamp(static_cast<int>((px - x0) / radius), 0, nx - 1);
    const int cy = std::clamp(static_cast<int>((py - y0) / radius), 0, ny - 1);
    return cy * nx + cx;
  };
  int cmin = INT_MAX, cmax = -1;
  for (std::size_t i = lo; i < hi; ++i) {
    const int c = cellOf(x[i], y[i]);
    cellOf_[i] = c;
    cmin = std::min(cmin, c), cmax = std::max(cmax, c);
  }
  if (cmax < 0) cmin = 0;
  std::vector<std::int32_t>& count = binCount_[t];
  count.assign(static_cast<std::size_t>(cmax - cmin + 1), 0);
  for (std::size_t i = lo; i < hi; ++i) ++count[static_cast<std::size_t>(cellOf_[i] - cmin)];
  binFirst_[t] = cmin;
#pragma omp barrier
#pragma omp single
  {
    x0_ = x0, y0_ = y0, cellSize_ = radius, nx_ = nx, ny_ = ny;
    r2max_ = radius * radius;
    const std::size_t cells = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
    cellStart_.assign(cells + 1, 0);
    for (std::size_t u = 0; u < nt; ++u)
      for (std::size_t k = 0; k < binCount_[u].size(); ++k)
        cellStart_[static_cast<std::size_t>(binFirst_[u]) + k + 1] += binCount_[u][k];
    for (std::size_t c = 0; c < cells; ++c) cellStart_[c + 1] += cellStart_[c];
  }
  // Where thread t's first point of each of its cells goes: after the threads before it.
  std::vector<std::int32_t>& cursor = binCursor_[t];
  cursor.resize(count.size());
  for (std::size_t k = 0; k < count.size(); ++k) {
    const int c = cmin + static_cast<int>(k);
    std::int32_t at = cellStart_[static_cast<std::size_t>(c)];
    for (std::size_t u = 0; u < t; ++u) {
      const int ku = c - binFirst_[u];
      if (ku >= 0 && static_cast<std::size_t>(ku) < binCount_[u].size())
        at += binCount_[u][static_cast<std::size_t>(ku)];
    }
    cursor[k] = at;
  }
  std::int32_t* sorted = sorted_.data();
  std::int32_t* rank = rank_.data();
  double* xs = xs_.data();
  double* ys = ys_.data();
  std::int32_t* fluidS = fluidS_.data();
  for (std::size_t i = lo; i < hi; ++i) {
    const std::int32_t k = cursor[static_cast<std::size_t>(cellOf_[i] - cmin)]++;
    sorted[k] = static_cast<std::int32_t>(i);
    rank[i] = k;
    xs[k] = x[i];
    ys[k] = y[i];
    fluidS[k] = kind[i] == kFluid ? 1 : 0;
  }
#pragma omp barrier
}

bool NeighbourList::usesAvx2() const {
#if defined(SPHDEM_LIST_AVX2)
  static const bool avx2 = haveAvx2();
  return avx2 && allowAvx2_;
#else
  return false;
#endif
}

void NeighbourList::buildLists() {
  const Inputs in{xs_.data(), ys_.data(), sorted_.data(), rank_.data(), fluidS_.data(),
                  kind_, n_, r2max_, wallLists_, usesAvx2()};
  // Range r on thread r of a full team (schedule(static, 1)): the pair loops take the same
  // ranges (FluidSolver::forListRanges), so each thread reads the lists it wrote.
#pragma omp for schedule(static, 1) nowait
  for (int r = 0; r < threads_; ++r) {
    const std::size_t lo = bounds_[static_cast<std::size_t>(r)];
    const std::size_t hi = bounds_[static_cast<std::size_t>(r) + 1];
    totals_[static_cast<std::size_t>(r)] = buildRange(in, lo, hi, segments_[static_cast<std::size_t>(r)]);
  }
}

void NeighbourList::finish() {
  long long pairs = 0, listedFluid = 0;
  int maxCount = 0;
  for (const Totals& t : totals_) {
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
                      bounds_.capacity() * sizeof(std::size_t) +
                      (cellStart_.capacity() + cellOf_.capacity() + sorted_.capacity()) *
                          sizeof(std::int32_t);
  for (const auto& s : segments_) bytes += s.capacity() * sizeof(std::int32_t);
  for (const auto* per : {&binCount_, &binCursor_})
    for (const auto& v : *per) bytes += v.capacity() * sizeof(std::int32_t);
  return bytes;
}

}  // namespace sphdem::fluid
