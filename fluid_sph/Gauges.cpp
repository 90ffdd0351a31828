#include "fluid_sph/Gauges.hpp"

#include <algorithm>
#include <cctype>
#include <limits>
#include <set>
#include <sstream>

#include "common/Error.hpp"
#include "common/output/SeriesWriter.hpp"
#include "fluid_sph/FluidSolver.hpp"
#include "fluid_sph/Kernel.hpp"
#include "fluid_sph/ParticleSet.hpp"

namespace sphdem::fluid {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Column {
  std::string name, units, description;
};

std::vector<Column> pressureColumns(const GaugeParams& g) {
  std::vector<Column> c;
  for (const auto& p : g.pressure) {
    std::ostringstream d;
    d.precision(10);
    d << "Pressure at (" << p.point[0] << ", " << p.point[1]
      << ") m: Shepard-normalised kernel sum over fluid particles, sum p_j W_ij V_j / sum W_ij "
         "V_j, V_j = m_j/rho_j; NaN when no fluid particle lies within the kernel support";
    c.push_back({"pressure_" + p.name, "Pa", d.str()});
  }
  return c;
}

std::vector<Column> levelColumns(const GaugeParams& g) {
  std::vector<Column> c;
  for (const auto& l : g.waterLevel) {
    std::ostringstream d;
    d.precision(10);
    d << "Water level at x = " << l.x
      << " m: the highest fluid particle within dp/2 of x, plus dp/2; NaN when none";
    c.push_back({"water_level_" + l.name, "m", d.str()});
  }
  return c;
}

std::vector<Column> forceColumns(const GaugeParams& g) {
  std::vector<Column> c;
  for (const auto& f : g.force) {
    std::ostringstream at;
    at.precision(10);
    at << "(" << f.momentPoint[0] << ", " << f.momentPoint[1] << ") m";
    std::string what =
        " of the fluid on the structure (sum over its interface particles, averaged over the "
        "coupling window ending at time; per unit depth)";
    if (!f.onStructure()) {
      std::string names;
      for (const auto& w : f.walls) names += (names.empty() ? "" : ", ") + w;
      what = " of the fluid on the walls " + names +
             " (sum over their particles of the reaction of the wall-fluid pair forces, at "
             "time; per unit depth)";
    }
    c.push_back({"force_x_" + f.name, "N", "Force x" + what});
    c.push_back({"force_y_" + f.name, "N", "Force y" + what});
    c.push_back({"moment_z_" + f.name, "N m",
                 "Moment about " + at.str() + " (counter-clockwise positive)" + what});
  }
  return c;
}

std::string csvNumber(double v) {
  if (std::isnan(v)) return "nan";
  std::ostringstream o;
  o.precision(12);
  o << v;
  return o.str();
}

// Whether particle `id` belongs to one of the walls gauge `f` names.
bool onWalls(const ForceGaugeSpec& f, const std::vector<NamedWall>& named, std::int64_t id) {
  for (const auto& w : named)
    if (id >= w.firstId && id < w.firstId + w.count &&
        std::find(f.walls.begin(), f.walls.end(), w.name) != f.walls.end())
      return true;
  return false;
}

}  // namespace

void declare(config::Schema& s, GaugeParams& g) {
  s.real("interval", g.interval).unit("s").positive().doc(
      "Simulated time between gauge samples (coupled runs: the first coupling-window end at or "
      "after each multiple)");
  s.tableList<PressureGaugeSpec>("pressure", g.pressure, [](config::Schema& t,
                                                            PressureGaugeSpec& p) {
     t.string("name", p.name).required().doc("Gauge name (letters, digits, _ and -), unique");
     t.vec2("point", p.point).unit("m").required().doc("Probe point [x, y]");
   }).doc("Pressure probes: p(x) = Σ p_j W_ij V_j / Σ W_ij V_j over fluid particles within 2h "
          "(V_j = m_j/ρ_j); NaN when the point is dry");
  s.tableList<LevelGaugeSpec>("water_level", g.waterLevel, [](config::Schema& t,
                                                              LevelGaugeSpec& l) {
     t.string("name", l.name).required().doc("Gauge name (letters, digits, _ and -), unique");
     t.real("x", l.x).unit("m").required().doc("Abscissa of the gauge");
   }).doc("Water levels: the highest fluid particle within Δp/2 of x, plus Δp/2; NaN when dry");
  s.tableList<ForceGaugeSpec>("force", g.force, [](config::Schema& t, ForceGaugeSpec& f) {
     t.string("name", f.name).required().doc("Gauge name (letters, digits, _ and -), unique");
     t.vec2("moment_point", f.momentPoint).unit("m").required().doc(
         "Point [x, y] the moment is taken about (e.g. the structure's clamp)");
     t.stringList("walls", f.walls).doc(
         "Names of [[fluid.walls]] / [[fluid.segments]] whose force is summed; empty (the "
         "default): the structure, in coupled runs");
   }).doc("Force and moment of the fluid on the structure (coupled runs: Σ over the interface "
          "particles of the force sent to the solid) or on named walls (any run: Σ over their "
          "particles of the reaction of the wall-fluid pair forces)");
}

void validate(const GaugeParams& g, const FluidParams& fluid, const std::string& file) {
  auto check = [&](const std::string& table, const auto& list) {
    std::set<std::string> seen;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string at = file + ": [gauges." + table + " #" + std::to_string(i + 1) + "] ";
      const std::string& n = list[i].name;
      if (!isPlainName(n))
        throw ConfigError(at + "key 'name' = \"" + n +
                          "\": a gauge name must be non-empty and hold only letters, digits, "
                          "'_' and '-' (it names a column of gauges.h5)");
      if (!seen.insert(n).second)
        throw ConfigError(at + "key 'name' = \"" + n + "\" is used twice in [[gauges." + table +
                          "]]; names must be unique within a kind");
    }
  };
  check("pressure", g.pressure);
  check("water_level", g.waterLevel);
  check("force", g.force);
  std::set<std::string> walls;
  for (const auto& w : fluid.walls) walls.insert(w.name);
  for (const auto& sg : fluid.segments) walls.insert(sg.name);
  walls.erase("");
  for (std::size_t i = 0; i < g.force.size(); ++i)
    for (const auto& w : g.force[i].walls)
      if (!walls.count(w)) {
        std::string known;
        for (const auto& k : walls) known += (known.empty() ? "" : ", ") + k;
        throw ConfigError(file + ": [gauges.force #" + std::to_string(i + 1) + "] key 'walls': \"" +
                          w + "\" names no wall; the named [[fluid.walls]] and [[fluid.segments]] "
                          "are: " + (known.empty() ? "none (give a wall `name = \"...\"`)" : known));
      }
}

double probePressure(const ParticleSet& ps, const Kernel& kernel, double x, double y) {
  const double r2max = kernel.support() * kernel.support();
  double num = 0, den = 0;
  for (std::size_t j = 0; j < ps.size(); ++j) {
    if (ps.kind[j] != static_cast<std::int32_t>(Kind::Fluid)) continue;
    const double dx = x - ps.x[j], dy = y - ps.y[j], r2 = dx * dx + dy * dy;
    if (r2 >= r2max) continue;
    const double wv = kernel.value(std::sqrt(r2)) * ps.m[j] / ps.rho[j];
    num += ps.p[j] * wv;
    den += wv;
  }
  return den > 0 ? num / den : kNaN;
}

double waterLevel(const ParticleSet& ps, double spacing, double x) {
  double top = -std::numeric_limits<double>::infinity();
  bool found = false;
  // Half a Δp, and a hair more: a point midway between two lattice columns sees both.
  const double half = 0.5 * spacing * (1.0 + 1e-9);
  for (std::size_t j = 0; j < ps.size(); ++j) {
    if (ps.kind[j] != static_cast<std::int32_t>(Kind::Fluid)) continue;
    if (std::abs(ps.x[j] - x) > half) continue;
    top = std::max(top, ps.y[j]);
    found = true;
  }
  return found ? top + 0.5 * spacing : kNaN;
}

std::array<double, 3> forceAndMoment(std::span<const double> x, std::span<const double> y,
                                     std::span<const double> fx, std::span<const double> fy,
                                     std::array<double, 2> c) {
  double sx = 0, sy = 0, mz = 0;
  for (std::size_t i = 0; i < fx.size(); ++i) {
    sx += fx[i];
    sy += fy[i];
    mz += (x[i] - c[0]) * fy[i] - (y[i] - c[1]) * fx[i];
  }
  return {sx, sy, mz};
}

GaugeWriter::GaugeWriter(const std::string& dir, const GaugeParams& g, bool coupled)
    : params_(g), coupled_(coupled) {
  open(dir, 0, false);
}

GaugeWriter::GaugeWriter(const std::string& dir, const GaugeParams& g, bool coupled,
                         std::size_t keepRows)
    : params_(g), coupled_(coupled) {
  open(dir, keepRows, true);
}

GaugeWriter::~GaugeWriter() = default;

void GaugeWriter::open(const std::string& dir, std::size_t keepRows, bool resume) {
  if (!coupled_)  // a standalone run has no structure
    std::erase_if(params_.force, [](const ForceGaugeSpec& f) { return f.onStructure(); });
  struct GaugeKind {
    std::string file;
    std::vector<Column> columns;
  };
  std::vector<GaugeKind> kinds{{"pressure.csv", pressureColumns(params_)},
                          {"water_level.csv", levelColumns(params_)},
                          {"force.csv", forceColumns(params_)}};
  std::vector<Column> all{{"time", "s", "Simulated time of the sample"}};
  for (const auto& k : kinds) all.insert(all.end(), k.columns.begin(), k.columns.end());
  std::vector<std::string> names;
  for (const auto& c : all) names.push_back(c.name);
  const std::string h5 = dir + "/gauges.h5";
  if (resume)
    series_ = std::make_unique<output::SeriesWriter>(h5, "gauges", names,
                                                     output::SeriesWriter::Resume{keepRows});
  else
    series_ = std::make_unique<output::SeriesWriter>(h5, "gauges", names);
  for (const auto& c : all) {
    series_->setColumnAttribute(c.name, "units", c.units);
    series_->setColumnAttribute(c.name, "description", c.description);
  }
  series_->setAttribute("description",
                        "Gauge time series of fluid_sph (one row per sample; see the README, "
                        "\"Gauges\"). Per unit depth (2D).");
  for (const auto& k : kinds) {
    if (k.columns.empty()) continue;
    auto csv = std::make_unique<Csv>();
    csv->path = dir + "/" + k.file;
    std::vector<std::string> kept;
    if (resume) {  // the header and the first keepRows rows of the earlier run
      std::ifstream in(csv->path);
      std::string line;
      while (kept.size() < keepRows + 1 && std::getline(in, line)) kept.push_back(line);
    }
    csv->out.open(csv->path, std::ios::trunc);
    if (!csv->out) throw IoError(csv->path + ": cannot be written");
    if (resume && !kept.empty()) {
      for (const auto& l : kept) csv->out << l << '\n';
    } else {
      csv->out << "time [s]";
      for (const auto& c : k.columns) csv->out << "," << c.name << " [" << c.units << "]";
      csv->out << '\n';
    }
    csv->out.flush();
    csv_.push_back(std::move(csv));
  }
}

void GaugeWriter::sample(const FluidSolver& solver, double t, const Structure* structure) {
  const ParticleSet& ps = solver.particles();
  std::vector<double> pressure, level, force;
  for (const auto& p : params_.pressure)
    pressure.push_back(probePressure(ps, solver.kernel(), p.point[0], p.point[1]));
  for (const auto& l : params_.waterLevel)
    level.push_back(waterLevel(ps, solver.params().spacing, l.x));
  std::vector<double> wallFx, wallFy, gx, gy, gfx, gfy;
  for (const auto& f : params_.force) {
    std::array<double, 3> fm{kNaN, kNaN, kNaN};
    if (f.onStructure()) {
      if (structure)
        fm = forceAndMoment(structure->x, structure->y, structure->fx, structure->fy,
                            f.momentPoint);
    } else {
      if (wallFx.empty()) solver.forcesOnWalls(wallFx, wallFy);
      gx.clear(), gy.clear(), gfx.clear(), gfy.clear();
      for (std::size_t i = 0; i < ps.size(); ++i)
        if (onWalls(f, solver.namedWalls(), ps.id[i]))
          gx.push_back(ps.x[i]), gy.push_back(ps.y[i]), gfx.push_back(wallFx[i]),
              gfy.push_back(wallFy[i]);
      fm = forceAndMoment(gx, gy, gfx, gfy, f.momentPoint);
    }
    force.insert(force.end(), fm.begin(), fm.end());
  }
  std::vector<double> row{t};
  for (const auto* part : {&pressure, &level, &force})
    row.insert(row.end(), part->begin(), part->end());
  series_->append(row);
  std::size_t k = 0;
  for (const auto* part : {&pressure, &level, &force}) {
    if (part->empty()) continue;
    auto& out = csv_[k++]->out;
    out << csvNumber(t);
    for (double v : *part) out << "," << csvNumber(v);
    out << '\n';
    out.flush();
  }
}

std::size_t GaugeWriter::rows() const { return series_->rows(); }

void GaugeWriter::flush() { series_->flush(); }

}  // namespace sphdem::fluid
