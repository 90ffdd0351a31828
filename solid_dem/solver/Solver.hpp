#pragma once
// The bonded DEM solid (paper §2): particles (discs), parallel bonds, linear contacts, walls,
// boundary conditions by region, numerical damping, leapfrog.
//
// Use, standalone or from a coupling adapter:
//   Solver s(config, gravity, "case.toml");
//   while (...) {
//     s.setExternalForces(ids, fx, fy);   // optional (fluid forces, held over the window)
//     double dt = s.stableTimeStep();
//     s.step(dt);
//     s.interfaceParticles(view);         // optional (what the fluid sees)
//   }
// Determinism: every force is written per bond / per contact pair and gathered per particle in
// a fixed order, so results are bitwise reproducible for a given thread count (and, as no
// floating-point sum depends on the partition, for any thread count).
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "solid_dem/config/SolidConfig.hpp"
#include "solid_dem/data/BondSet.hpp"
#include "solid_dem/data/ParticleSet.hpp"
#include "solid_dem/models/Contact_Linear.hpp"
#include "solid_dem/models/ParallelBond_Potyondy2004.hpp"

namespace sphdem::neighbours {
class CellGrid;
}
namespace sphdem::checkpoint {
class StateArchive;
}

namespace sphdem::solid {

/// A rigid wall segment.
struct Wall {
  std::string name;
  double ax, ay, bx, by;
};

/// A boundary condition resolved to particles, with what it measured at the last step.
struct BoundaryState {
  std::string name;
  std::string kind;  ///< clamp | force | velocity
  std::vector<std::int32_t> members;
  std::array<double, 2> force{0, 0};
  double rampTime = 0;
  std::array<double, 2> velocity{0, 0};
  std::string components = "xy";  ///< velocity: prescribed components
  std::array<double, 2> applied{0, 0};   ///< force BC: applied total at the last step [N]
  std::array<double, 2> reaction{0, 0};  ///< clamp/velocity: force the constraint supplies [N]
};

/// The first bond to break and the state of the loading at that moment.
struct BreakEvent {
  double time = 0;
  long long step = 0;
  std::int32_t bond = -1;
  BreakMode mode = BreakMode::None;
  double x = 0, y = 0;  ///< bond midpoint [m]
  double sigmaN = 0, sigmaS = 0;  ///< bond stresses at breaking [Pa]
  /// Boundary reactions (clamp/velocity) and applied forces (force) at the last step before the
  /// break, in boundaries() order.
  std::vector<std::array<double, 2>> boundaryForces;
};

/// What a coupled fluid sees of the solid: particles with fewer than 6 intact bonds (the
/// surface of a bonded body, crack faces) and unbonded particles. Changes when bonds break.
struct InterfaceParticles {
  std::vector<std::int64_t> ids;
  std::vector<double> x, y, vx, vy, radius;
};

// README, Benchmarks: the bonded plate at 10 k-1 M discs, one thread, 2-core AMD EPYC VM
// (for --check's estimates and the memory check before the discs are built).
inline constexpr double kParticleStepsPerSecond = 14e6;
inline constexpr double kBytesPerParticle = 750;

/// How many discs the hexagonal packing of `body` makes, from its size alone (no allocation).
double countDiscs(const BodyConfig& body);

class Solver {
 public:
  /// Builds the particles, bonds, boundary conditions and walls of `config`. `caseFile` names
  /// the file in messages (a region that selects no particle is a ConfigError).
  Solver(const SolidConfig& config, std::array<double, 2> gravity, std::string caseFile = {});
  ~Solver();
  Solver(const Solver&) = delete;
  Solver& operator=(const Solver&) = delete;

  /// Stable leapfrog step: safety × min over particles of √(m/Σk) (translation, bonds and
  /// possible contacts) and √(I/Σk_rot) (rotation).
  double stableTimeStep() const { return stableDt_; }

  /// Advances by dt: forces at t (bonds, contacts, walls, loads, external), damping, leapfrog
  /// to t + dt. External forces set by setExternalForces() are held constant.
  void step(double dt);

  /// External per-particle forces (e.g. fluid), by particle id; all others are zero. Throws
  /// UserError on an unknown id or mismatched lengths.
  void setExternalForces(std::span<const std::int64_t> ids, std::span<const double> fx,
                         std::span<const double> fy);
  void clearExternalForces();

  /// Changes the velocity of a kind = velocity boundary (by its index in boundaries()), e.g.
  /// to reverse a loading; the ramp still applies.
  void setBoundaryVelocity(std::size_t boundary, std::array<double, 2> velocity) {
    boundaries_.at(boundary).velocity = velocity;
  }

  /// Fills `out` (reusing its capacity) with the current interface particles: [solid]
  /// interface_layers layers from the surface (fewer than 6 intact bonds) inwards.
  void interfaceParticles(InterfaceParticles& out) const;

  /// Σ|F_unbalanced| / Σ|F_applied + F_body + F_external| over free particles (unbalanced =
  /// bonds + contacts + walls + applied + body + external, before damping). Infinity if the
  /// denominator is zero.
  double unbalancedForceRatio() const;

  /// Per-particle average stress σ = (1/V) Σ_c x_c ⊗ f_c over bonds and contacts,
  /// V = 2√3 r² δ (the hexagonal cell). Tension positive.
  void particleStress(std::vector<double>& sxx, std::vector<double>& syy,
                      std::vector<double>& sxy) const;

  /// Mean displacement of a boundary's particles [m].
  std::array<double, 2> boundaryDisplacement(std::size_t b) const;
  /// Intact bonds of particle i.
  int intactBonds(std::size_t i) const;

  /// Checkpoint (SolverCheckpoint.cpp): the evolving state, so that a solver built from the
  /// same case and restored continues bit for bit. restoreState throws IoError on a checkpoint
  /// of another case.
  void saveState(checkpoint::StateArchive& archive) const;
  void restoreState(const checkpoint::StateArchive& archive);

  double time() const { return time_; }
  long long steps() const { return steps_; }
  /// Largest ramp time of the boundaries (equilibrium is not checked before it).
  double loadRampEnd() const;
  const ParticleSet& particles() const { return p_; }
  /// Mutable state, for initial conditions (velocities, displacements) and tests. Do not resize
  /// or change reference positions, radii or masses.
  ParticleSet& state() { return p_; }
  const BondSet& bonds() const { return b_; }
  const std::vector<BoundaryState>& boundaries() const { return boundaries_; }
  const std::vector<Wall>& walls() const { return walls_; }
  const ParallelBond_Potyondy2004::Params& bondParams() const { return bond_; }
  const Contact_Linear::Params& contactParams() const { return contact_; }
  const std::optional<BreakEvent>& firstBreak() const { return firstBreak_; }
  long long brokenBonds() const { return brokenCount_; }
  std::size_t contactPairs() const { return pairA_.size(); }
  long long neighbourRebuilds() const { return rebuilds_; }

 private:
  void buildBodies(const SolidConfig& c);
  void buildBonds(const SolidConfig& c);
  void buildBoundaries(const SolidConfig& c, const std::string& file);
  void computeStableTimeStep(const SolidConfig& c);
  void rebuildContacts();
  bool bondedIntact(std::int32_t i, std::int32_t j) const;

  // Phases of step(); each is an orphaned `omp for` run inside step()'s parallel region.
  void bondForces(double dtPrev);
  void contactForces(double dtPrev);
  void gatherForces(double dtPrev);
  void integrate(double dt);
  void applyLoads();
  void recordBreaks();
  void measureReactions();

  ParticleSet p_;
  BondSet b_;
  ParallelBond_Potyondy2004::Params bond_;
  Contact_Linear::Params contact_;
  std::vector<Wall> walls_;
  std::vector<BoundaryState> boundaries_;
  std::array<double, 2> gravity_{0, 0};
  double massScale_ = 1;
  std::string damping_ = "none";
  double localAlpha_ = 0, viscousRate_ = 0;
  double stableDt_ = 0;
  double time_ = 0, prevDt_ = 0;
  long long steps_ = 0;

  // Contact neighbour list (unbonded pairs within the skin), rebuilt when a particle has moved
  // more than half the skin since the last build or a bond has broken.
  double skin_ = 0;
  bool rebuildNeeded_ = true;
  long long rebuilds_ = 0;
  std::vector<std::int32_t> pairA_, pairB_;
  std::vector<double> pairShear_, pairFx_, pairFy_, pairMA_, pairMB_;
  std::vector<std::int32_t> pairStart_, pairAdj_;  // per particle: (pair << 1 | isB)
  std::vector<double> uxBuild_, uyBuild_;
  std::vector<double> wallShear_;  // [wall * N + particle]
  std::vector<double> scratchX_, scratchY_;
  std::vector<std::int32_t> newA_, newB_, rowJ_;
  std::vector<double> newShear_;
  neighbours::CellGrid* grid_ = nullptr;

  // Per-thread results combined in thread order (deterministic).
  std::vector<int> threadBreaks_;
  std::vector<double> threadMaxMove_;

  long long brokenCount_ = 0;
  int interfaceLayers_ = 1;
  mutable std::vector<std::int32_t> layer_;  // interface depth per particle (0: not sent)
  std::optional<BreakEvent> firstBreak_;
};

/// Throws NumericalError naming the first particle (id, reference position, displacement,
/// velocity, spin) whose state is not finite, with the step and time (StandaloneRun.cpp).
void checkFinite(const Solver& s);

}  // namespace sphdem::solid
