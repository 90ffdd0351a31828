#include "fluid_sph/Geometry.hpp"

#include <algorithm>
#include <cmath>

#include "common/Error.hpp"
#include "common/neighbours/CellGrid.hpp"

namespace sphdem::fluid {

GeometryInfo describeGeometry(const FluidParams& p) {
  GeometryInfo g;
  double top = -1e300, bottom = 1e300, left = 1e300;
  for (const auto& b : p.blocks) {
    top = std::max(top, b.max[1]);
    bottom = std::min(bottom, b.min[1]);
    left = std::min(left, b.min[0]);
  }
  g.fluidDepth = top - bottom;
  g.bedY = bottom;
  g.leftX = left;
  g.columnWidth = p.blocks.empty() ? 0.0 : p.blocks[0].max[0] - p.blocks[0].min[0];
  for (const auto& w : p.walls) g.gatesRemoved += w.gate ? 1 : 0;
  for (const auto& s : p.segments) g.gatesRemoved += s.gate ? 1 : 0;
  return g;
}

namespace {

// Lattice points of spacing s across a length: at least one.
double latticeCount(double length, double s) { return std::max(1.0, std::floor(length / s + 1e-6)); }

// Points of a lattice of spacing s filling [min, max], s/2 inside the edges.
template <class F>
void fillBox(const BoxSpec& b, double s, F&& f) {
  const int nx = static_cast<int>(latticeCount(b.max[0] - b.min[0], s));
  const int ny = static_cast<int>(latticeCount(b.max[1] - b.min[1], s));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) f(b.min[0] + (i + 0.5) * s, b.min[1] + (j + 0.5) * s);
}

}  // namespace

double countParticles(const FluidParams& p) {
  double n = 0;
  const double dp = p.spacing, s = 0.5 * dp;
  for (const auto& b : p.blocks)
    n += latticeCount(b.max[0] - b.min[0], dp) * latticeCount(b.max[1] - b.min[1], dp);
  for (const auto& w : p.walls)
    if (!w.gate) n += latticeCount(w.max[0] - w.min[0], s) * latticeCount(w.max[1] - w.min[1], s);
  for (const auto& g : p.segments)
    if (!g.gate) n += 2 * latticeCount(std::hypot(g.b[0] - g.a[0], g.b[1] - g.a[1]), s);
  return n;
}

ParticleSet buildParticles(const FluidParams& p, const Eos_Tait& eos, double gravity,
                           const std::string& file, std::vector<NamedWall>* named) {
  ParticleSet ps;
  std::int64_t nextId = 0;
  auto record = [&](const std::string& name, std::int64_t first) {
    if (named && !name.empty()) named->push_back({name, first, nextId - first});
  };
  const double dp = p.spacing, rho0 = p.referenceDensity;
  std::vector<int> source;  // which block/wall made each particle (for messages)
  for (std::size_t k = 0; k < p.blocks.size(); ++k) {
    const double top = p.blocks[k].max[1] + p.blocks[k].head;  // the free surface above it
    fillBox(p.blocks[k], dp, [&](double x, double y) {
      const double pr = rho0 * gravity * (top - y);  // hydrostatic start
      const double rho = eos.density(pr);            // Eq. (44) inverted
      ps.add(Kind::Fluid, x, y, rho, pr, rho * dp * dp, nextId++);  // Eq. (55)
      source.push_back(static_cast<int>(k));
    });
  }
  const double mb = p.boundaryMassFactor * rho0 * dp * dp;
  const double s = 0.5 * dp;
  for (std::size_t k = 0; k < p.walls.size(); ++k) {
    if (p.walls[k].gate) continue;  // removed at t = 0
    const std::int64_t first = nextId;
    fillBox(p.walls[k], s, [&](double x, double y) {
      ps.add(Kind::Boundary, x, y, rho0, 0.0, mb, nextId++);
      source.push_back(1000000 + static_cast<int>(k));
    });
    record(p.walls[k].name, first);
  }
  for (std::size_t k = 0; k < p.segments.size(); ++k) {
    const auto& g = p.segments[k];
    if (g.gate) continue;
    const double dx = g.b[0] - g.a[0], dy = g.b[1] - g.a[1];
    const double len = std::hypot(dx, dy);
    const double tx = dx / len, ty = dy / len, nx = ty, ny = -tx;  // right-hand normal
    const int n = static_cast<int>(latticeCount(len, s));
    const std::int64_t first = nextId;
    for (int layer = 0; layer < 2; ++layer)
      for (int i = 0; i < n; ++i) {
        const double along = (i + 0.5) * s, off = (layer + 0.5) * s;
        ps.add(Kind::Boundary, g.a[0] + along * tx + off * nx, g.a[1] + along * ty + off * ny,
               rho0, 0.0, mb, nextId++);
        source.push_back(2000000 + static_cast<int>(k));
      }
    record(g.name, first);
  }
  // Overlap check: fluid–wall pairs closer than Δp/2 and wall–wall pairs closer than Δp/4 mean
  // the geometry puts particles on top of each other.
  neighbours::CellGrid grid;
  grid.build(ps.x, ps.y, dp);
  auto name = [&](int src) {
    if (src < 1000000) return "[fluid.blocks #" + std::to_string(src + 1) + "]";
    if (src < 2000000) return "[fluid.walls #" + std::to_string(src - 1000000 + 1) + "]";
    return "[fluid.segments #" + std::to_string(src - 2000000 + 1) + "]";
  };
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.kind[i] == static_cast<std::int32_t>(Kind::Fluid)) continue;
    grid.forEachCandidate(i, [&](std::size_t j) {
      if (j == i) return;
      const double ddx = ps.x[i] - ps.x[j], ddy = ps.y[i] - ps.y[j];
      const double d2 = ddx * ddx + ddy * ddy;
      const bool fluidJ = ps.kind[j] == static_cast<std::int32_t>(Kind::Fluid);
      const double lim = fluidJ ? 0.49 * dp : 0.24 * dp;
      if (d2 < lim * lim)
        throw ConfigError(file + ": " + name(source[i]) + " overlaps " + name(source[j]) +
                          " (particles " + std::to_string(std::sqrt(d2)) +
                          " m apart near x = " + std::to_string(ps.x[i]) +
                          ", y = " + std::to_string(ps.y[i]) +
                          "); walls must lie outside the fluid blocks and not overlap each other");
    });
  }
  return ps;
}

}  // namespace sphdem::fluid
