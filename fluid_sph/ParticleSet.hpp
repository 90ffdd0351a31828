#pragma once
// The fluid solver's state: one struct of arrays holding every particle — fluid, fixed
// boundary and moving structure particles — in one index space, so the neighbour loop sees
// them all. The solver reorders the arrays periodically (cell order, for memory locality);
// `id` is the stable identity of a particle across reorderings and in the output.
#include <cstdint>
#include <algorithm>
#include <vector>

namespace sphdem::fluid {

enum class Kind : std::int32_t {
  Fluid = 0,      // evolves by Eqs. (41)/(43), (48)–(53)
  Boundary = 1,   // fixed wall particle: fixed position, v = 0, ρ = ρ0 (§3.5)
  Structure = 2,  // moving boundary particle: ρ = ρ0 fixed, x and v set from outside (§4.1)
};

struct ParticleSet {
  std::vector<double> x, y;      // position [m]
  std::vector<double> vx, vy;    // velocity [m/s]
  std::vector<double> ax, ay;    // acceleration at the current positions [m/s^2]
  std::vector<double> rho;       // density [kg/m^3]
  std::vector<double> drho;      // Dρ/Dt, Eq. (41) [kg/m^3/s]
  std::vector<double> p;         // pressure, Eq. (44) [Pa]
  std::vector<double> m;         // mass, Eq. (55) [kg]
  std::vector<double> xsx, xsy;  // XSPH correction, Eq. (53) [m/s]
  std::vector<double> radius;    // structure particles: the DEM radius given (output only) [m]
  std::vector<std::int64_t> id;
  std::vector<std::int32_t> kind;  // Kind as int32 (written to the output as is)

  std::size_t size() const { return x.size(); }

  /// Appends one particle at rest with density rho, pressure p and mass m.
  void add(Kind k, double px, double py, double r, double pr, double mass, std::int64_t pid) {
    x.push_back(px), y.push_back(py), vx.push_back(0), vy.push_back(0);
    ax.push_back(0), ay.push_back(0), rho.push_back(r), drho.push_back(0), p.push_back(pr);
    m.push_back(mass), xsx.push_back(0), xsy.push_back(0), radius.push_back(0);
    id.push_back(pid), kind.push_back(static_cast<std::int32_t>(k));
  }

  /// Keeps the first n particles.
  void truncate(std::size_t n) {
    for (auto* a : {&x, &y, &vx, &vy, &ax, &ay, &rho, &drho, &p, &m, &xsx, &xsy, &radius})
      a->resize(n);
    id.resize(n);
    kind.resize(n);
  }

  /// Reorders every array so that new index k holds old particle order[k]; `scratch` buffers
  /// are reused between calls.
  template <class Index>
  void permute(const std::vector<Index>& order, std::vector<double>& scratch,
               std::vector<std::int64_t>& scratchInt) {
    auto apply = [&](std::vector<double>& a) {
      scratch.resize(a.size());
      for (std::size_t k = 0; k < a.size(); ++k) scratch[k] = a[static_cast<std::size_t>(order[k])];
      a.swap(scratch);
    };
    for (auto* a : {&x, &y, &vx, &vy, &ax, &ay, &rho, &drho, &p, &m, &xsx, &xsy, &radius})
      apply(*a);
    scratchInt.resize(id.size());
    for (std::size_t k = 0; k < id.size(); ++k) scratchInt[k] = id[static_cast<std::size_t>(order[k])];
    id.swap(scratchInt);
    for (std::size_t k = 0; k < id.size(); ++k)
      scratchInt[k] = kind[static_cast<std::size_t>(order[k])];
    for (std::size_t k = 0; k < id.size(); ++k) kind[k] = static_cast<std::int32_t>(scratchInt[k]);
  }

  std::size_t count(Kind k) const {
    return static_cast<std::size_t>(
        std::count(kind.begin(), kind.end(), static_cast<std::int32_t>(k)));
  }
};

}  // namespace sphdem::fluid
