#pragma once
// Struct-of-arrays state of the parallel bonds, plus each particle's list of bonds (CSR) so
// bond forces are gathered per particle in a fixed order (deterministic with any thread count).
#include <cstdint>
#include <vector>

namespace sphdem::solid {

enum class BondState : std::int32_t { Intact = 0, Broken = 1 };
enum class BreakMode : std::int32_t { None = 0, Tension = 1, Shear = 2 };

struct BondSet {
  std::vector<std::int32_t> a, b;  ///< particle indices, a < b
  std::vector<double> refDx, refDy;  ///< reference vector x0_b - x0_a [m]
  std::vector<double> restLength;    ///< |ref| [m]
  std::vector<double> radius;        ///< bond radius R̄ [m] (Eq. 20)
  std::vector<double> fn;     ///< normal force, tension positive [N] (Eq. 28)
  std::vector<double> fs;     ///< shear force on b along t = perp(n) [N] (Eq. 29)
  std::vector<double> moment;  ///< bending moment on b [N m] (PFC parallel bond, optional)
  std::vector<double> forceBx, forceBy;  ///< total bond force on b [N]
  std::vector<double> momentA, momentB;  ///< total moment on a and on b [N m]
  std::vector<std::int32_t> state;  ///< BondState
  std::vector<std::int32_t> mode;   ///< BreakMode
  std::vector<double> breakTime;    ///< s, -1 while intact

  // Per particle p: bonds adjacency[adjStart[p] .. adjStart[p+1]) as (bond << 1 | isB).
  std::vector<std::int32_t> adjStart;
  std::vector<std::int32_t> adjacency;

  std::size_t size() const { return a.size(); }

  void add(std::int32_t i, std::int32_t j, double dx, double dy, double len, double rbar) {
    a.push_back(i);
    b.push_back(j);
    refDx.push_back(dx);
    refDy.push_back(dy);
    restLength.push_back(len);
    radius.push_back(rbar);
    for (auto* v : {&fn, &fs, &moment, &forceBx, &forceBy, &momentA, &momentB}) v->push_back(0.0);
    state.push_back(static_cast<std::int32_t>(BondState::Intact));
    mode.push_back(static_cast<std::int32_t>(BreakMode::None));
    breakTime.push_back(-1.0);
  }

  /// Builds the per-particle adjacency (bond order within a particle: increasing bond index).
  void buildAdjacency(std::size_t particles) {
    adjStart.assign(particles + 1, 0);
    for (std::size_t k = 0; k < size(); ++k) {
      ++adjStart[static_cast<std::size_t>(a[k]) + 1];
      ++adjStart[static_cast<std::size_t>(b[k]) + 1];
    }
    for (std::size_t p = 0; p < particles; ++p) adjStart[p + 1] += adjStart[p];
    adjacency.assign(static_cast<std::size_t>(adjStart[particles]), 0);
    std::vector<std::int32_t> cursor(adjStart.begin(), adjStart.end() - 1);
    for (std::size_t k = 0; k < size(); ++k) {
      auto kk = static_cast<std::int32_t>(k);
      adjacency[static_cast<std::size_t>(cursor[static_cast<std::size_t>(a[k])]++)] = kk << 1;
      adjacency[static_cast<std::size_t>(cursor[static_cast<std::size_t>(b[k])]++)] =
          (kk << 1) | 1;
    }
  }
};

}  // namespace sphdem::solid
