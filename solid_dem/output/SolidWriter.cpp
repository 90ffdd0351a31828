#include "solid_dem/output/SolidWriter.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "common/Error.hpp"
#include "solid_dem/output/SolidOutputSpec.hpp"

namespace sphdem::solid {

SolidWriter::SolidWriter(const std::string& h5Path, const Solver& s, const std::string& caseName,
                         output::FrameWriterOptions options)
    : frames_(h5Path, solidOutputSpec(), options) {
  frames_.setMetadata("program", "solid_dem");
  frames_.setMetadata("case", caseName);
  frames_.setMetadata("particles", static_cast<double>(s.particles().size()));
  frames_.setMetadata("bonds", static_cast<double>(s.bonds().size()));
  frames_.setMetadata("time_step", s.stableTimeStep());
  frames_.setMetadata("bond_kn", s.bondParams().kn);
  frames_.setMetadata("bond_ks", s.bondParams().ks);
  frames_.setMetadata("bond_sigma_n_crit", s.bondParams().sigmaNCrit);
  frames_.setMetadata("bond_sigma_s_crit", s.bondParams().sigmaSCrit);
}

SolidWriter::SolidWriter(const std::string& h5Path, int keepFrames, double lastTime,
                         output::FrameWriterOptions options)
    : frames_(h5Path, solidOutputSpec(), output::FrameWriter::Resume{keepFrames}, options),
      lastTime_(lastTime) {}

void SolidWriter::write(const Solver& s, double time) {
  const auto& p = s.particles();
  const auto& bonds = s.bonds();
  const std::size_t n = p.size(), m = bonds.size();
  frames_.beginFrame(time, s.steps());
  x_.resize(n);
  y_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    x_[i] = p.x(i);
    y_[i] = p.y(i);
  }
  frames_.positions(x_, y_);
  frames_.scalar("id", p.id);
  frames_.scalar("body", p.body);
  i32_.resize(n);
  for (std::size_t i = 0; i < n; ++i) i32_[i] = p.flags[i];
  frames_.scalar("flags", i32_);
  for (std::size_t i = 0; i < n; ++i) i32_[i] = s.intactBonds(i);
  frames_.scalar("intact_bonds", i32_);
  frames_.scalar("radius", p.radius);
  frames_.vector("velocity", p.vx, p.vy);
  frames_.vector("displacement", p.ux, p.uy);
  frames_.vector("force", p.fx, p.fy);
  frames_.scalar("rotation", p.theta);
  // Leapfrog half-step spin, like velocity, and the mass (with mass_scale): the kinetic energy
  // Σ ½ m v² + ½ I ω² (I = ½ m r², a disc) from the frames alone.
  frames_.scalar("angular_velocity", p.omega);
  frames_.scalar("mass", p.mass);
  s.particleStress(a_, b_, c_);
  frames_.scalar("sigma11", a_);
  frames_.scalar("sigma22", b_);
  frames_.scalar("sigma12", c_);

  frames_.bonds(bonds.a, bonds.b);
  frames_.bondScalar("state", bonds.state);
  frames_.bondScalar("mode", bonds.mode);
  frames_.bondScalar("break_time", bonds.breakTime);
  a_.resize(m);
  b_.resize(m);
  for (std::size_t k = 0; k < m; ++k) {
    const bool intact = bonds.state[k] == static_cast<std::int32_t>(BondState::Intact);
    const double area = ParallelBond_Potyondy2004::area(s.bondParams(), bonds.radius[k]);
    a_[k] = intact ? bonds.fn[k] / area : 0.0;
    b_[k] = intact ? std::abs(bonds.fs[k]) / area : 0.0;
  }
  frames_.bondScalar("sigma_n", a_);
  frames_.bondScalar("sigma_s", b_);
  frames_.endFrame();
  lastTime_ = time;
}

namespace {
std::string jnum(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream o;
  o.precision(17);
  o << v;
  return o.str();
}
std::string jvec(const std::array<double, 2>& v) {
  return "[" + jnum(v[0]) + ", " + jnum(v[1]) + "]";
}
std::string jstr(const std::string& s) {
  std::string o = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') o += '\\';
    o += ch;
  }
  return o + "\"";
}
const char* modeName(BreakMode m) {
  return m == BreakMode::Tension ? "tension" : m == BreakMode::Shear ? "shear" : "none";
}
}  // namespace

void writeResultJson(const std::string& path, const Solver& s, const RunSummary& r) {
  std::ostringstream o;
  o << "{\n  \"program\": \"solid_dem\",\n  \"case\": " << jstr(r.caseName)
    << ",\n  \"stop_reason\": " << jstr(r.stopReason)
    << ",\n  \"equilibrium\": " << (r.equilibrium ? "true" : "false")
    << ",\n  \"unbalanced_force_ratio\": " << jnum(r.unbalancedRatio)
    << ",\n  \"time\": " << jnum(s.time()) << ",\n  \"steps\": " << s.steps()
    << ",\n  \"time_step\": " << jnum(s.stableTimeStep())
    << ",\n  \"wall_s\": " << jnum(r.wallSeconds) << ",\n  \"threads\": " << r.threads
    << ",\n  \"mass_scale\": " << jnum(r.massScale)
    << ",\n  \"particles\": " << s.particles().size() << ",\n  \"bonds\": " << s.bonds().size()
    << ",\n  \"broken_bonds\": " << s.brokenBonds() << ",\n  \"boundaries\": [";
  for (std::size_t k = 0; k < s.boundaries().size(); ++k) {
    const auto& bc = s.boundaries()[k];
    o << (k ? "," : "") << "\n    {\"name\": " << jstr(bc.name) << ", \"kind\": " << jstr(bc.kind)
      << ", \"particles\": " << bc.members.size()
      << ", \"displacement\": " << jvec(s.boundaryDisplacement(k))
      << ", \"applied\": " << jvec(bc.applied) << ", \"reaction\": " << jvec(bc.reaction) << "}";
  }
  o << "\n  ],\n  \"first_break\": ";
  if (const auto& e = s.firstBreak()) {
    o << "{\"time\": " << jnum(e->time) << ", \"step\": " << e->step << ", \"bond\": " << e->bond
      << ", \"mode\": " << jstr(modeName(e->mode)) << ", \"position\": " << jvec({e->x, e->y})
      << ", \"sigma_n\": " << jnum(e->sigmaN) << ", \"sigma_s\": " << jnum(e->sigmaS)
      << ", \"boundary_forces\": [";
    for (std::size_t k = 0; k < e->boundaryForces.size(); ++k)
      o << (k ? ", " : "") << jvec(e->boundaryForces[k]);
    o << "]}";
  } else {
    o << "null";
  }
  o << "\n}\n";
  std::ofstream f(path);
  if (!f) throw IoError(path + ": cannot write the result file");
  f << o.str();
  if (!f) throw IoError(path + ": write failed");
}

}  // namespace sphdem::solid
