#pragma once
// A coupled-style fluid for the tests that compare two ways of running the same case bit for
// bit (StepPathTest, ThreadCountTest, PortableBuildTest and its helper FluidCaseHash.cpp): a
// small dam break (Δp = 5 mm, 200 fluid and 496 wall particles) with a row of structure
// particles that the "solid" moves along a prescribed circle, set at every window start with
// setStructureParticles() as CoupledRun does, the forces taken at every window end. Every
// model is on: Morris viscosity, artificial viscosity, anti-clump, XSPH; re-sorts every
// `sortInterval` steps.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "fluid_sph/FluidSolver.hpp"

namespace sphdem::fluid::test {

struct CaseVariant {
  std::string kernel = "wendland";
  std::string density = "continuity";
  std::string boundaryPressure = "fixed";
  int sortInterval = 5;
  bool fusedStep = true;  // FluidSolver::allowFusedStep
  std::string name() const {
    return kernel + "_" + density + "_" + boundaryPressure + "_sort" +
           std::to_string(sortInterval) + (fusedStep ? "" : "_perpass");
  }
};

inline FluidParams coupledCaseParams(const CaseVariant& v) {
  FluidParams p;
  p.spacing = 0.005;
  p.kernel = v.kernel;
  p.density = v.density;
  p.boundaryPressure = v.boundaryPressure;
  p.artificialViscosity = 0.02;
  p.sortInterval = v.sortInterval;
  p.blocks.push_back({{0.0, 0.0}, {0.05, 0.1}, false});
  p.segments.push_back({{-0.01, 0.0}, {0.21, 0.0}, false});
  p.segments.push_back({{0.2, 0.0}, {0.2, 0.2}, false});
  p.segments.push_back({{0.0, 0.2}, {0.0, 0.0}, false});
  return p;
}

/// What a run leaves: every particle's state (array order, ids included), the time step it
/// would take next, and window by window the forces on the structure and the fluid's reaction.
struct CaseRecord {
  std::vector<double> state;
  std::vector<double> forces;
  long long steps = 0, fusedSteps = 0;
};

/// The structure: 8 particles in a vertical row at the water's right face (x = 0.05 m), the
/// row moving on a circle of radius 6 mm at 25 rad/s (0.15 m/s, far below c_s = 14 m/s), in
/// and out of the water, across cell boundaries, so fluid particles enter and leave its lists.
inline void setStructure(FluidSolver& s, double t) {
  const double w = 25.0, a = 0.006;
  std::vector<std::int64_t> ids;
  std::vector<double> x, y, vx, vy, r;
  for (int k = 0; k < 8; ++k) {
    ids.push_back(500 + k);
    x.push_back(0.0525 + a * std::cos(w * t));
    y.push_back(0.01 + 0.0025 * k + a * std::sin(w * t));
    vx.push_back(-a * w * std::sin(w * t));
    vy.push_back(a * w * std::cos(w * t));
    r.push_back(0.00125);
  }
  s.setStructureParticles(ids, x, y, vx, vy, r);
}

/// Runs `windows` windows of 3 steps (dt = stableTimeStep()) on `threads` OpenMP threads.
inline CaseRecord runCoupledCase(const CaseVariant& v, int threads, int windows = 15) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  FluidSolver s(coupledCaseParams(v), {0.0, -9.81}, "coupled case");
  s.allowFusedStep(v.fusedStep);
  CaseRecord rec;
  for (int w = 0; w < windows; ++w) {
    setStructure(s, s.time());
    for (int k = 0; k < 3; ++k) s.step(s.stableTimeStep());
    std::vector<double> fx, fy;
    s.structureForces(fx, fy);
    rec.forces.insert(rec.forces.end(), fx.begin(), fx.end());
    rec.forces.insert(rec.forces.end(), fy.begin(), fy.end());
    const auto reaction = s.takeStructureReaction();
    rec.forces.push_back(reaction[0]);
    rec.forces.push_back(reaction[1]);
  }
  omp_set_num_threads(before);
  const ParticleSet& q = s.particles();
  for (const auto* a :
       {&q.x, &q.y, &q.vx, &q.vy, &q.ax, &q.ay, &q.rho, &q.drho, &q.p, &q.m, &q.xsx, &q.xsy})
    rec.state.insert(rec.state.end(), a->begin(), a->end());
  for (auto id : q.id) rec.state.push_back(static_cast<double>(id));
  rec.state.push_back(s.time());
  rec.state.push_back(s.stableTimeStep());
  rec.steps = s.stepCount();
  rec.fusedSteps = s.fusedSteps();
  return rec;
}

/// The runs PortableBuildTest compares across builds: both kernels, both density methods, both
/// wall pressures, both step paths on one thread, and two of them on two threads too (a team of
/// two takes the same code; ThreadCountTest compares the thread counts themselves).
inline std::vector<std::pair<CaseVariant, int>> buildComparisonRuns() {
  std::vector<std::pair<CaseVariant, int>> runs;
  for (const char* kernel : {"wendland", "cubic_spline"})
    for (const char* wall : {"fixed", "extrapolated"}) {
      CaseVariant v;
      v.kernel = kernel;
      v.boundaryPressure = wall;
      runs.emplace_back(v, 1);
      v.density = "shepard";
      runs.emplace_back(v, 1);
    }
  CaseVariant perPass;
  perPass.fusedStep = false;
  runs.emplace_back(perPass, 1);
  CaseVariant extrapolated;
  extrapolated.boundaryPressure = "extrapolated";
  runs.emplace_back(extrapolated, 2);
  runs.emplace_back(perPass, 2);
  return runs;
}

/// FNV-1a over the bits of the record's state and forces.
inline std::uint64_t hashOf(const std::vector<double>& v) {
  std::uint64_t h = 1469598103934665603ull;
  for (double d : v) {
    std::uint64_t bits;
    std::memcpy(&bits, &d, sizeof bits);
    for (int b = 0; b < 8; ++b) h = (h ^ ((bits >> (8 * b)) & 0xff)) * 1099511628211ull;
  }
  return h;
}

/// One line per run: "<variant> <threads> <hash of the state> <hash of the forces>".
inline std::string hashLine(const CaseVariant& v, int threads, const CaseRecord& rec) {
  char buf[64];
  std::snprintf(buf, sizeof buf, " %d %016llx %016llx", threads,
                static_cast<unsigned long long>(hashOf(rec.state)),
                static_cast<unsigned long long>(hashOf(rec.forces)));
  return v.name() + buf;
}

/// The number of entries whose bits differ (a size mismatch counts every entry).
inline std::size_t bitsDiffering(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return std::max(a.size(), b.size());
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    n += std::memcmp(&a[i], &b[i], sizeof(double)) != 0 ? 1 : 0;
  return n;
}

}  // namespace sphdem::fluid::test
