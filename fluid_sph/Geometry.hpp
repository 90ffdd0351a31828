#pragma once
// Particles from the case geometry (paper §3.5, §3.8):
//  - fluid blocks: a Δp lattice whose first row and column sit Δp/2 inside the block's edges,
//    so each particle owns a Δp × Δp cell of the block; hydrostatic start: P = ρ0 |g| (y_top − y)
//    with y_top the block's top plus its `head` (0 unless water stands higher beside it, as
//    beside a floating body resting on the block), ρ from the inverted Tait EOS (Eq. 44),
//    m = ρ Δp² (Eq. 55);
//  - wall boxes: a Δp/2 lattice placed the same way (a box Δp thick holds two layers), so a wall
//    box that touches a fluid block puts its first layer Δp/4 outside the block edge, 3Δp/4 from
//    the first fluid row;
//  - wall segments a → b: two layers at Δp/2 spacing on the right-hand side, at Δp/4 and 3Δp/4
//    from the line, the first particle Δp/4 from a;
//  - gates (walls or segments with gate = true) are removed at t = 0: not created.
// Boundary particles have ρ = ρ0, P = 0 (the EOS at ρ0), v = 0 and mass factor · ρ0 Δp².
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "fluid_sph/Eos_Tait.hpp"
#include "fluid_sph/FluidParams.hpp"
#include "fluid_sph/ParticleSet.hpp"

namespace sphdem::fluid {

/// What the diagnostics need to know about the initial geometry.
struct GeometryInfo {
  double fluidDepth = 0;   // H = highest block top − lowest block bottom [m]
  double bedY = 0;         // lowest block bottom (the bed for the surge front) [m]
  double leftX = 0;        // lowest block left edge [m]
  double columnWidth = 0;  // width of the first fluid block (L of the dam break) [m]
  int gatesRemoved = 0;
};

GeometryInfo describeGeometry(const FluidParams& p);

/// The particles of one named wall ([[fluid.walls]] or [[fluid.segments]] with `name`): ids
/// firstId … firstId + count − 1 (ids are stable; the solver reorders indices, not ids).
struct NamedWall {
  std::string name;
  std::int64_t firstId = 0;
  std::int64_t count = 0;
};

/// How many particles buildParticles() makes, from the geometry alone (no allocation): for
/// refusing a case too large for the machine before building it.
double countParticles(const FluidParams& p);

/// Builds every particle. Throws ConfigError naming `file` when a wall overlaps a fluid block or
/// another wall (particles closer than the lattice allows). With `named`, also lists the named
/// walls' particles, in the order of the case file (walls, then segments).
ParticleSet buildParticles(const FluidParams& p, const Eos_Tait& eos, double gravity,
                           const std::string& file, std::vector<NamedWall>* named = nullptr);

}  // namespace sphdem::fluid
