#include "fluid_sph/FluidOutput.hpp"

#include <algorithm>
#include <numeric>
#include <vector>

#include "fluid_sph/FluidSolver.hpp"
#include "fluid_sph/ParticleSet.hpp"

namespace sphdem::fluid {

namespace {
struct BlockKind {
  const char* name;
  Kind kind;
  const char* meaning;
};
// The blocks, in the order they are declared and written.
constexpr BlockKind kBlocks[] = {
    {"fluid", Kind::Fluid, "The water: particles that evolve by the SPH equations (§3)"},
    {"walls", Kind::Boundary,
     "Fixed wall particles, two layers at half the fluid spacing (§3.5); positions, ids and "
     "kinds are written once"},
    {"structure", Kind::Structure,
     "Moving boundary particles: the solid's interface particles as the coupler last sent them "
     "(§4.1); empty in a standalone run"},
};
}  // namespace

output::OutputSpec fluidOutputSpec() {
  output::OutputSpec s("fluid_sph", "fluid.h5",
                       "Weakly compressible SPH particles (paper §3): one block per particle "
                       "kind, each in id order.");
  const std::vector<output::Code> kinds = {
      {static_cast<std::int64_t>(Kind::Fluid), "fluid", "evolves by Eqs. 41/43, 48-53"},
      {static_cast<std::int64_t>(Kind::Boundary), "boundary",
       "fixed wall particle, v = 0, §3.5"},
      {static_cast<std::int64_t>(Kind::Structure), "structure",
       "moving boundary particle set from the solid's state, §4.1"},
  };
  for (const auto& b : kBlocks)
    s.particles(b.name, b.name, b.meaning)
        .vector("velocity", "m/s", "Particle velocity (x, y, z; z = 0)")
        .real("density", "kg/m^3", "Density ρ (Eq. 41, or Eq. 43 with Shepard summation)")
        .real("pressure", "Pa", "Pressure p from the Tait equation of state (Eq. 44)")
        .int64("id", "1", "Stable particle id (the solid's particle id for structure particles)")
        .int32("kind", "1", "Particle kind", kinds);
  s.metadata("case", "", "[case] name")
      .metadata("particle_spacing", "m", "Initial particle spacing Δp")
      .metadata("smoothing_length", "m", "Smoothing length h")
      .metadata("kernel", "", "Smoothing kernel")
      .metadata("reference_density", "kg/m^3", "Reference density ρ0")
      .metadata("sound_speed", "m/s", "Numerical sound speed c_s (Eq. 47)");
  return s;
}

std::string outputReference() { return fluidOutputSpec().markdown(); }

void writeFrame(output::FrameWriter& w, const FluidSolver& s) { writeFrame(w, s, s.time()); }

void writeFrame(output::FrameWriter& w, const FluidSolver& s, double time) {
  const ParticleSet& p = s.particles();
  w.beginFrame(time, s.stepCount());
  std::vector<std::size_t> order;
  std::vector<double> a, b, c;
  std::vector<std::int64_t> ids;
  std::vector<std::int32_t> kinds;
  auto gather = [&](const std::vector<double>& from, std::vector<double>& to) {
    to.resize(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) to[k] = from[order[k]];
  };
  for (const auto& blk : kBlocks) {
    order.clear();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == static_cast<std::int32_t>(blk.kind)) order.push_back(i);
    std::sort(order.begin(), order.end(),
              [&](std::size_t i, std::size_t j) { return p.id[i] < p.id[j]; });
    w.block(blk.name);
    gather(p.x, a), gather(p.y, b);
    w.positions(a, b);
    gather(p.vx, a), gather(p.vy, b);
    w.vector("velocity", a, b);
    gather(p.rho, c);
    w.scalar("density", c);
    gather(p.p, c);
    w.scalar("pressure", c);
    ids.resize(order.size());
    kinds.resize(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) ids[k] = p.id[order[k]];
    for (std::size_t k = 0; k < order.size(); ++k) kinds[k] = p.kind[order[k]];
    w.scalar("id", std::span<const std::int64_t>(ids));
    w.scalar("kind", std::span<const std::int32_t>(kinds));
  }
  w.endFrame();
}

}  // namespace sphdem::fluid
