// Gauges (fluid_sph/Gauges.hpp): the [gauges] keys and their error messages; the pressure probe
// on a hydrostatic column; the water level of a still tank; force and moment by hand; the force
// on named walls of a still tank against its weight and hydrostatic thrust.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "common/Error.hpp"
#include "common/config/CaseFile.hpp"
#include "fluid_sph/FluidSolver.hpp"
#include "fluid_sph/Gauges.hpp"
#include <map>
#include "fluid_sph/KernelRegistry.hpp"
#include "fluid_sph/ParticleSet.hpp"

using namespace sphdem;
using namespace sphdem::fluid;

namespace {

GaugeParams parse(const std::string& toml) {
  GaugeParams g;
  config::Schema s;
  declare(s, g);
  config::CaseFile::fromString(toml, "tank.toml").parse("gauges", s, false);
  FluidParams fluid;
  fluid.segments.push_back({{0, 0}, {1, 0}, false, "bed"});
  validate(g, fluid, "tank.toml");
  return g;
}

std::string errorOf(const std::string& toml) {
  try {
    parse(toml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

void expectHas(const std::string& message, std::initializer_list<const char*> parts) {
  for (const char* part : parts) EXPECT_NE(message.find(part), std::string::npos) << message;
}

constexpr double kDp = 0.01, kRho0 = 1000.0, kG = 9.81, kH = 0.3, kW = 0.2;

// A still tank's water as set up by Geometry: a Δp lattice, first row Δp/2 inside the block
// [0, W] × [0, H], hydrostatic pressure p_j = ρ0 g (H − y_j), m_j = ρ0 Δp², ρ_j = ρ0; and two
// wall layers under it (left out by the gauges, given a pressure that would spoil them).
ParticleSet stillTank() {
  ParticleSet ps;
  std::int64_t id = 0;
  for (int j = 0; j < static_cast<int>(std::lround(kH / kDp)); ++j)
    for (int i = 0; i < static_cast<int>(std::lround(kW / kDp)); ++i) {
      const double x = (i + 0.5) * kDp, y = (j + 0.5) * kDp;
      ps.add(Kind::Fluid, x, y, kRho0, kRho0 * kG * (kH - y), kRho0 * kDp * kDp, id++);
    }
  for (int layer = 0; layer < 2; ++layer)
    for (int i = -4; i < 2 * static_cast<int>(std::lround(kW / kDp)) + 4; ++i)
      ps.add(Kind::Boundary, (i + 0.5) * 0.5 * kDp, -0.25 * kDp - layer * 0.5 * kDp, kRho0,
             1e6, 0.28 * kRho0 * kDp * kDp, id++);
  return ps;
}

}  // namespace

TEST(GaugeConfig, KeysParse) {
  const GaugeParams g = parse(
      "[gauges]\ninterval = 0.002\n"
      "[[gauges.pressure]]\nname = \"P1\"\npoint = [0.5, 0.1]\n"
      "[[gauges.water_level]]\nname = \"behind\"\nx = 0.05\n"
      "[[gauges.force]]\nname = \"gate\"\nmoment_point = [0.1, 0.079]\n");
  EXPECT_DOUBLE_EQ(g.interval, 0.002);
  ASSERT_EQ(g.pressure.size(), 1u);
  EXPECT_EQ(g.pressure[0].name, "P1");
  EXPECT_DOUBLE_EQ(g.pressure[0].point[1], 0.1);
  ASSERT_EQ(g.waterLevel.size(), 1u);
  EXPECT_DOUBLE_EQ(g.waterLevel[0].x, 0.05);
  ASSERT_EQ(g.force.size(), 1u);
  EXPECT_DOUBLE_EQ(g.force[0].momentPoint[0], 0.1);
  EXPECT_TRUE(g.any());
}

TEST(GaugeConfig, AbsentSectionMeansNoGauges) {
  EXPECT_FALSE(parse("[case]\nname = \"x\"\n").any());
}

TEST(GaugeConfig, NonPositiveIntervalIsRefused) {
  expectHas(errorOf("[gauges]\ninterval = 0.0\n"), {"tank.toml", "interval", "0", "> 0"});
}

TEST(GaugeConfig, MisspeltKeySuggests) {
  expectHas(errorOf("[gauges]\nintervall = 0.01\n"), {"tank.toml", "intervall", "interval"});
}

TEST(GaugeConfig, PointMustBeTwoNumbers) {
  expectHas(errorOf("[[gauges.pressure]]\nname = \"P1\"\npoint = [0.5]\n"),
            {"tank.toml", "gauges.pressure", "point"});
}

TEST(GaugeConfig, MissingNameIsReported) {
  expectHas(errorOf("[[gauges.water_level]]\nx = 0.05\n"),
            {"tank.toml", "gauges.water_level", "name"});
}

TEST(GaugeConfig, DuplicateAndBadNamesAreRefused) {
  expectHas(errorOf("[[gauges.pressure]]\nname = \"P1\"\npoint = [0.5, 0.1]\n"
                    "[[gauges.pressure]]\nname = \"P1\"\npoint = [0.5, 0.2]\n"),
            {"tank.toml", "[gauges.pressure #2]", "'name'", "P1", "unique"});
  expectHas(errorOf("[[gauges.water_level]]\nname = \"a b\"\nx = 0.05\n"),
            {"tank.toml", "[gauges.water_level #1]", "'name'", "letters, digits"});
}

TEST(GaugeConfig, ForceNeedsItsMomentPoint) {
  expectHas(errorOf("[[gauges.force]]\nname = \"gate\"\n"),
            {"tank.toml", "gauges.force", "moment_point"});
}

// Shepard's quotient is a convex combination of the p_j within 2h, so it reproduces a linear
// field exactly where the weights' first moment Σ W_ij V_j (y_j − y) vanishes: at a point of
// full support whose neighbourhood is symmetric. Off the lattice's symmetry points the first
// moment of a Δp lattice under these kernels is well under 0.02 Δp, so |p − ρ0 g (H − y)| ≤
// ρ0 g · 0.02 Δp is the bound asserted in the interior (measured, printed: 0.007 ρ0 g Δp for
// Wendland, 0.003 for the cubic spline, at h = 1.25 Δp). Within 2h of the free surface the support
// is cut off above, the centroid lies below the point and the probe reads high, by at most
// ρ0 g · 2h (its support's extent); on the bed the walls are left out, so it reads low, by less
// than ρ0 g · 2h.
TEST(GaugePressure, HydrostaticColumnGivesRhoGDepth) {
  const ParticleSet ps = stillTank();
  for (const std::string& name : kernelNames()) {
    SCOPED_TRACE(name);
    const AnyKernel any = makeKernel(name, 1.25 * kDp);
    const Kernel& k = asKernel(any);
    const double h2 = k.support();
    double worst = 0;
    for (double x : {0.1, 0.1037, 0.0712})
      for (double y = h2 + 0.003; y < kH - h2; y += 0.0173) {
        const double p = probePressure(ps, k, x, y), exact = kRho0 * kG * (kH - y);
        EXPECT_NEAR(p, exact, 0.02 * kRho0 * kG * kDp) << "at (" << x << ", " << y << ")";
        worst = std::max(worst, std::abs(p - exact));
      }
    std::cout << name << ": largest interior probe error " << worst / (kRho0 * kG * kDp)
              << " rho0 g dp\n";
    const double top = kH - 0.5 * kDp, pTop = probePressure(ps, k, 0.1, top);
    EXPECT_GE(pTop, kRho0 * kG * (kH - top));
    EXPECT_LE(pTop, kRho0 * kG * (kH - top + h2));
    const double pBed = probePressure(ps, k, 0.1, 0.0);
    EXPECT_LT(pBed, kRho0 * kG * kH);
    EXPECT_GT(pBed, kRho0 * kG * (kH - h2));
    // Dry: above the water by more than the support, and outside the tank.
    EXPECT_TRUE(std::isnan(probePressure(ps, k, 0.1, kH + h2)));
    EXPECT_TRUE(std::isnan(probePressure(ps, k, kW + 0.5, 0.1)));
  }
}

TEST(GaugeWaterLevel, StillTankGivesItsDepth) {
  const ParticleSet ps = stillTank();
  // The top row at H − Δp/2, plus Δp/2: H to round-off, wherever x falls in the column.
  for (double x : {0.005, 0.1, 0.1049, 0.15, 0.1951})
    EXPECT_NEAR(waterLevel(ps, kDp, x), kH, 1e-12) << "x = " << x;
  EXPECT_TRUE(std::isnan(waterLevel(ps, kDp, kW + 0.02)));
  // One particle lifted Δp/4 above its column: the level follows it (within Δp/2 of H).
  ParticleSet q = ps;
  for (std::size_t j = 0; j < q.size(); ++j)
    if (q.kind[j] == 0 && std::abs(q.x[j] - 0.105) < 1e-9 && std::abs(q.y[j] - 0.295) < 1e-9)
      q.y[j] += 0.25 * kDp;
  EXPECT_NEAR(waterLevel(q, kDp, 0.105), kH + 0.25 * kDp, 1e-12);
  EXPECT_NEAR(waterLevel(q, kDp, 0.115), kH, 1e-12);
}

TEST(GaugeForce, SumAndMomentByHand) {
  // Two particles: (1, 0) with f = (0, 2) and (0, 1) with f = (3, 0), about c = (0, 0):
  // F = (3, 2); M = 1·2 − 1·3 = −1. About c = (1, 1): M = 0·2 − (−1)·0 + (−1)·0 − 0·3 = 0.
  const std::vector<double> x{1, 0}, y{0, 1}, fx{0, 3}, fy{2, 0};
  auto a = forceAndMoment(x, y, fx, fy, {0, 0});
  EXPECT_DOUBLE_EQ(a[0], 3);
  EXPECT_DOUBLE_EQ(a[1], 2);
  EXPECT_DOUBLE_EQ(a[2], -1);
  auto b = forceAndMoment(x, y, fx, fy, {1, 1});
  EXPECT_DOUBLE_EQ(b[2], 0);
}

// Wall names and the walls a force gauge names are checked against each other.
TEST(GaugeWallForce, NamesAreChecked) {
  auto gaugeError = [](const std::string& walls) {
    GaugeParams g;
    config::Schema sch;
    declare(sch, g);
    try {
      config::CaseFile::fromString("[[gauges.force]]\nname = \"f\"\nmoment_point = [0, 0]\n"
                                   "walls = " + walls + "\n", "tank.toml")
          .parse("gauges", sch, false);
      FluidParams fluid;
      fluid.segments.push_back({{0, 0}, {1, 0}, false, "bed"});
      fluid.walls.push_back({{0, 0}, {1, 1}, false, 0.0, "block"});
      validate(g, fluid, "tank.toml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(gaugeError("[\"bed\", \"block\"]"), "no error");
  expectHas(gaugeError("[\"downstream\"]"),
            {"tank.toml", "[gauges.force #1]", "'walls'", "downstream", "bed, block"});
  expectHas(gaugeError("[1]"), {"tank.toml", "walls", "list of strings"});

  auto fluidError = [](FluidParams p) {
    p.spacing = 0.01;
    p.blocks.push_back({{0, 0}, {0.5, 0.5}, false});
    try {
      fluid::validate(p, "tank.toml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  FluidParams twice;
  twice.segments.push_back({{0, 0}, {1, 0}, false, "bed"});
  twice.walls.push_back({{0, -1}, {1, -0.5}, false, 0.0, "bed"});
  expectHas(fluidError(twice), {"tank.toml", "[fluid.segments #1]", "'name'", "bed", "twice"});
  FluidParams spaced;
  spaced.segments.push_back({{0, 0}, {1, 0}, false, "the bed"});
  expectHas(fluidError(spaced), {"tank.toml", "[fluid.segments #1]", "the bed", "letters"});
  FluidParams gate;
  gate.walls.push_back({{0.6, 0}, {0.61, 0.5}, true, 0.0, "gate"});
  expectHas(fluidError(gate), {"tank.toml", "[fluid.walls #1]", "gate", "removed at t = 0"});
}

namespace {

// Water W = 0.2 m wide, H = 0.1 m deep, Δp = 5 mm, in a tank of three named segments (the
// geometry of configs/still_tank.toml at a smaller scale), as the case file builds it.
FluidSolver namedTank() {
  FluidParams p;
  p.spacing = 0.005;
  p.blocks.push_back({{0.0, 0.0}, {0.2, 0.1}, false});
  p.segments.push_back({{-0.01, 0.0}, {0.21, 0.0}, false, "bed"});
  p.segments.push_back({{0.2, 0.0}, {0.2, 0.2}, false, "right"});
  p.segments.push_back({{0.0, 0.2}, {0.0, 0.0}, false, "left"});
  return FluidSolver(p, {0.0, -kG});
}

// {F_x, F_y, M_z about c} of the fluid on each named wall.
std::map<std::string, std::array<double, 3>> wallForces(const FluidSolver& s,
                                                        std::array<double, 2> c = {0, 0}) {
  std::vector<double> fx, fy;
  s.forcesOnWalls(fx, fy);
  const auto& ps = s.particles();
  std::map<std::string, std::array<double, 3>> out;
  for (const auto& w : s.namedWalls()) {
    std::vector<double> x, y, gx, gy;
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.id[i] >= w.firstId && ps.id[i] < w.firstId + w.count)
        x.push_back(ps.x[i]), y.push_back(ps.y[i]), gx.push_back(fx[i]), gy.push_back(fy[i]);
    out[w.name] = forceAndMoment(x, y, gx, gy, c);
  }
  return out;
}

}  // namespace

// Newton's third law for the whole fluid: Σ_i m_i a_i = (walls on fluid) + M g, so the walls
// carry F = M g − Σ m_i a_i. At the start v = 0, so the gauge's pair law (with v^{n+1}) and the
// step's (with v^{n+1/2}) agree and the identity holds to round-off: |error| ≤ 1e-12 M g.
TEST(GaugeWallForce, WallsCarryWhatTheFluidDoesNotAccelerate) {
  const FluidSolver s = namedTank();
  const auto f = wallForces(s);
  const auto& ps = s.particles();
  double max = 0, may = 0, mass = 0;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.kind[i] == static_cast<std::int32_t>(Kind::Fluid))
      max += ps.m[i] * ps.ax[i], may += ps.m[i] * ps.ay[i], mass += ps.m[i];
  double sx = 0, sy = 0;
  for (const auto& [name, v] : f) sx += v[0], sy += v[1];
  EXPECT_NEAR(sx, -max, 1e-12 * mass * kG);
  EXPECT_NEAR(sy, -mass * kG - may, 1e-12 * mass * kG);
  EXPECT_EQ(f.size(), 3u);
}

// The hydrostatic thrust on a side wall is ½ ρ0 g H² per unit depth (49.05 N here) acting at
// H/3 above the bed; the bed and walls together carry the weight M g. The tank rings after the
// start (acoustic and sloshing waves, ±10 % in the bed force), so the figures are averaged over
// 0.1–0.3 s; over that window ∫ Σ m a dt = Δ(Σ m v) is small. Measured: vertical total
// −196.78 vs M g = 196.69 N (0.05 %), right wall 48.59 N (−0.9 %), centre of pressure 33.9 mm vs
// 33.3 (0.14 Δp), left = −right to round-off (a symmetric tank). Asserted: the weight within
// 1 %, the thrust within 2 % (the wall model's resolution: its first layer Δp/4 off the line),
// the centre of pressure within Δp/2, the symmetry to 1e-9 of the thrust.
TEST(GaugeWallForce, StillTankThrustAndWeight) {
  FluidSolver s = namedTank();
  double mass = 0;
  for (std::size_t i = 0; i < s.particles().size(); ++i)
    if (s.particles().kind[i] == static_cast<std::int32_t>(Kind::Fluid)) mass += s.particles().m[i];
  const double thrust = 0.5 * kRho0 * kG * 0.1 * 0.1;
  double T = 0, vertical = 0, right = 0, left = 0, moment = 0;
  while (s.time() < 0.3) {
    const double dt = s.stableTimeStep();
    s.step(dt);
    if (s.time() <= 0.1) continue;
    const auto f = wallForces(s, {0.2, 0.0});  // moments about the right wall's foot
    for (const auto& [name, v] : f) vertical += v[1] * dt;
    right += f.at("right")[0] * dt;
    left += f.at("left")[0] * dt;
    moment += f.at("right")[2] * dt;
    T += dt;
  }
  std::cout << "vertical " << vertical / T << " N (M g " << mass * kG << "), right wall "
            << right / T << " N (1/2 rho g H^2 = " << thrust << "), centre of pressure "
            << -moment / right << " m\n";
  EXPECT_NEAR(-vertical / T, mass * kG, 0.01 * mass * kG);
  EXPECT_NEAR(right / T, thrust, 0.02 * thrust);
  EXPECT_NEAR(left / T, -right / T, 1e-9 * thrust);
  // About the foot M_z = Σ (x − 0.2) f_y − y f_x; the f_y lever is under Δp: −M_z/F_x ≈ y_cp.
  EXPECT_NEAR(-moment / right, 0.1 / 3.0, 0.5 * 0.005);
}
