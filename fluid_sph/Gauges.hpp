#pragma once
// Engineering gauges: time series an engineer asks for, sampled by the run loop on their own
// schedule ([gauges] interval) and written as they go to <run dir>/gauges.h5 (group /gauges,
// one dataset per column, each with `units` and `description` attributes) and one CSV per
// gauge kind (pressure.csv, water_level.csv, force.csv; a header row with units). Gauges only
// read the particles: declaring them changes no frame and no result.
//
//   pressure probe at x:  Shepard-normalised kernel sum over fluid particles,
//       p(x) = Σ_j p_j W(|x − x_j|) V_j / Σ_j W(|x − x_j|) V_j,   V_j = m_j / ρ_j,
//     j over fluid particles within the kernel support (2h) of x; NaN when there is none (the
//     point is dry). Wall and structure particles are left out: their pressure is a boundary
//     model's value (fixed 0, or extrapolated), not the fluid's.
//   water level at x:  the highest fluid particle with |x_j − x| ≤ Δp/2, plus Δp/2 (the top of
//     its Δp cell; for a still lattice of depth H, exactly H); NaN when the column is empty.
//   force on the structure (coupled runs):  F = Σ_i f_i over the interface (structure)
//     particles, the window-averaged force the fluid exerts on them, the same forces sent to the
//     solid (so F_x is coupling.h5's force_x of that window); moment about the declared point c,
//     M_z = Σ_i (x_i − c_x) f_y,i − (y_i − c_y) f_x,i, with x_i the particles' positions during
//     the window. One structure: the fluid sees every solid interface particle as one set.
//   force on named walls (any run; `walls = [...]` names [[fluid.walls]] / [[fluid.segments]]):
//     the same sums over those walls' particles of f_b = −Σ_i m_i m_b g_ib, the reaction of the
//     pair forces the wall exerts on the fluid (FluidSolver::forcesOnWalls), at the sample's
//     state (instantaneous, not averaged).
#include <array>
#include <cmath>
#include <fstream>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "common/config/Schema.hpp"
#include "fluid_sph/FluidParams.hpp"

namespace sphdem::output {
class SeriesWriter;
}

namespace sphdem::fluid {

class FluidSolver;
class Kernel;
struct ParticleSet;

struct PressureGaugeSpec {
  std::string name;
  std::array<double, 2> point{0, 0};
};
struct LevelGaugeSpec {
  std::string name;
  double x = 0.0;
};
struct ForceGaugeSpec {
  std::string name;
  std::array<double, 2> momentPoint{0, 0};
  std::vector<std::string> walls;  // named walls; empty: the structure (coupled runs)
  bool onStructure() const { return walls.empty(); }
};

/// The [gauges] section.
struct GaugeParams {
  double interval = 0.001;  // s
  std::vector<PressureGaugeSpec> pressure;
  std::vector<LevelGaugeSpec> waterLevel;
  std::vector<ForceGaugeSpec> force;
  bool any() const { return !pressure.empty() || !waterLevel.empty() || !force.empty(); }
};

void declare(config::Schema& s, GaugeParams& g);
/// Names: non-empty, unique within their kind, letters/digits/_/- only (they become column
/// names); a force gauge's walls named in `fluid`'s walls or segments. Throws ConfigError
/// naming `file`, the table and the key.
void validate(const GaugeParams& g, const FluidParams& fluid, const std::string& file);

/// The pressure probe above, over `ps`'s fluid particles [Pa]; NaN when none lies within the
/// kernel support of (x, y).
double probePressure(const ParticleSet& ps, const Kernel& kernel, double x, double y);
/// The water level above [m]; NaN when no fluid particle lies in the column |x_j − x| ≤ Δp/2.
double waterLevel(const ParticleSet& ps, double spacing, double x);
/// Σ f and M_z about c, as above: {F_x [N], F_y [N], M_z [N m]}.
std::array<double, 3> forceAndMoment(std::span<const double> x, std::span<const double> y,
                                     std::span<const double> fx, std::span<const double> fy,
                                     std::array<double, 2> c);

/// Writes the gauges of one run. Rows are appended at the sample times the loop chooses; the
/// HDF5 columns are written within SeriesWriter's limits (≤ 1 s or 1000 rows), the CSV rows
/// flushed one by one, so a killed run keeps what it sampled.
class GaugeWriter {
 public:
  /// Creates <dir>/gauges.h5 and the CSVs of the declared kinds. `coupled`: force gauges on the
  /// structure are sampled (a standalone run has none: they are left out; the caller warns).
  GaugeWriter(const std::string& dir, const GaugeParams& g, bool coupled);
  /// Restart: continues the files of an earlier run after their first `keepRows` rows.
  GaugeWriter(const std::string& dir, const GaugeParams& g, bool coupled, std::size_t keepRows);
  ~GaugeWriter();
  GaugeWriter(const GaugeWriter&) = delete;
  GaugeWriter& operator=(const GaugeWriter&) = delete;

  /// One row at time t: the probes, levels and wall forces of `solver`'s state; with
  /// `structure`, the structure's force gauges from the interface particles' positions and
  /// forces (coupled runs).
  struct Structure {
    std::span<const double> x, y, fx, fy;
  };
  void sample(const FluidSolver& solver, double t, const Structure* structure = nullptr);
  std::size_t rows() const;
  void flush();

 private:
  struct Csv {
    std::string path;
    std::ofstream out;
  };
  GaugeParams params_;
  bool coupled_;
  std::unique_ptr<output::SeriesWriter> series_;
  std::vector<std::unique_ptr<Csv>> csv_;  // pressure, water level, force (those declared)
  void open(const std::string& dir, std::size_t keepRows, bool resume);
};

}  // namespace sphdem::fluid
