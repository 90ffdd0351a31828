// Every [fluid] error path by its message: the file, the table or key, the value, what is
// allowed.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "common/Error.hpp"
#include "common/config/CaseCheck.hpp"
#include "common/config/CaseFile.hpp"
#include "fluid_sph/FluidSolver.hpp"
#include "fluid_sph/Geometry.hpp"

using namespace sphdem;
using namespace sphdem::fluid;

namespace {

const std::string kTank = R"(
[[fluid.blocks]]
min = [0.0, 0.0]
max = [0.1, 0.1]
[[fluid.segments]]
a = [-0.01, 0.0]
b = [0.11, 0.0]
)";

// Parses, validates and builds the geometry, as fluid_sph does; returns the error message.
std::string errorOf(const std::string& fluidToml) {
  try {
    FluidParams p;
    config::Schema s;
    declare(s, p);
    config::CaseFile::fromString(fluidToml, "tank.toml").parse("fluid", s);
    validate(p, "tank.toml");
    FluidSolver solver(p, {0.0, -9.81}, "tank.toml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

void expectHas(const std::string& message, std::initializer_list<const char*> parts) {
  for (const char* part : parts) EXPECT_NE(message.find(part), std::string::npos) << message;
}

}  // namespace

TEST(FluidConfig, ValidCaseBuilds) {
  EXPECT_EQ(errorOf("[fluid]\nparticle_spacing = 0.01\n" + kTank), "no error");
}

TEST(FluidConfig, UnknownKernelListsValidOnes) {
  expectHas(errorOf("[fluid]\nparticle_spacing = 0.01\nkernel = \"gauss\"\n" + kTank),
            {"tank.toml", "kernel", "gauss", "\"wendland\"", "\"cubic_spline\""});
}

TEST(FluidConfig, UnknownDensityMethod) {
  expectHas(errorOf("[fluid]\nparticle_spacing = 0.01\ndensity = \"summation\"\n" + kTank),
            {"density", "summation", "\"continuity\"", "\"shepard\""});
}

TEST(FluidConfig, MissingSpacing) {
  expectHas(errorOf("[fluid]\n" + kTank), {"tank.toml", "particle_spacing"});
}

TEST(FluidConfig, NegativeSpacing) {
  expectHas(errorOf("[fluid]\nparticle_spacing = -0.01\n" + kTank),
            {"particle_spacing", "-0.01"});
}

TEST(FluidConfig, SmoothingRatioOutOfRange) {
  expectHas(errorOf("[fluid]\nparticle_spacing = 0.01\nsmoothing_ratio = 5.0\n" + kTank),
            {"smoothing_ratio", "5"});
}

TEST(FluidConfig, MisspeltKeySuggests) {
  expectHas(errorOf("[fluid]\nparticle_spacing = 0.01\nxsph_epsilom = 0.5\n" + kTank),
            {"xsph_epsilom", "xsph_epsilon"});
}

TEST(FluidConfig, NoFluidBlock) {
  expectHas(errorOf("[fluid]\nparticle_spacing = 0.01\n"), {"tank.toml", "[fluid]", "blocks"});
}

TEST(FluidConfig, InvertedBlock) {
  expectHas(errorOf("[fluid]\nparticle_spacing = 0.01\n[[fluid.blocks]]\nmin = [0.1, 0.0]\n"
                    "max = [0.0, 0.1]\n"),
            {"[fluid.blocks #1]", "max", "min = 0.1"});
}

TEST(FluidConfig, OverlappingBlocks) {
  expectHas(errorOf("[fluid]\nparticle_spacing = 0.01\n" + kTank +
                    "[[fluid.blocks]]\nmin = [0.05, 0.05]\nmax = [0.2, 0.2]\n"),
            {"[fluid.blocks #2]", "overlaps fluid block #1"});
}

TEST(FluidConfig, WallInsideFluid) {
  expectHas(errorOf("[fluid]\nparticle_spacing = 0.01\n" + kTank +
                    "[[fluid.walls]]\nmin = [0.04, 0.04]\nmax = [0.06, 0.06]\n"),
            {"tank.toml", "[fluid.walls #1]", "overlaps", "[fluid.blocks #1]"});
}

TEST(FluidConfig, GateIsNotCreated) {
  FluidParams p;
  config::Schema s;
  declare(s, p);
  config::CaseFile::fromString("[fluid]\nparticle_spacing = 0.01\n" + kTank +
                                   "[[fluid.segments]]\na = [0.1, 0.0]\nb = [0.1, 0.1]\n"
                                   "gate = true\n",
                               "tank.toml")
      .parse("fluid", s);
  FluidSolver solver(p, {0.0, -9.81}, "tank.toml");
  EXPECT_EQ(solver.geometry().gatesRemoved, 1);
  // 100 fluid particles; the bottom segment only: 2 layers × 24 at dp/2.
  EXPECT_EQ(solver.particles().count(Kind::Fluid), 100u);
  EXPECT_EQ(solver.particles().count(Kind::Boundary), 48u);
}

// [[fluid.blocks]] head: a block under a floating body starts with the pressure of the water
// beside it. Two stacked blocks (top one 0.02 m deep, its surface at y = 0.1) against one block
// whose top is 0.08 m with head = 0.02: the same pressure at the same depth, and head = 0
// (the default) is the block's own top as before.
TEST(FluidConfig, BlockHeadSetsTheHydrostaticStart) {
  auto pressureAt = [](const std::string& blocks, double x, double y) {
    FluidParams p;
    config::Schema s;
    declare(s, p);
    config::CaseFile::fromString("[fluid]\nparticle_spacing = 0.01\n" + blocks, "tank.toml")
        .parse("fluid", s);
    validate(p, "tank.toml");
    FluidSolver solver(p, {0.0, -9.81}, "tank.toml");
    const auto& ps = solver.particles();
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (std::abs(ps.x[i] - x) < 1e-9 && std::abs(ps.y[i] - y) < 1e-9) return ps.p[i];
    ADD_FAILURE() << "no particle at " << x << ", " << y;
    return 0.0;
  };
  const std::string below = "[[fluid.blocks]]\nmin = [0.0, 0.0]\nmax = [0.1, 0.08]\n";
  const double full = pressureAt(
      below + "head = 0.02\n[[fluid.blocks]]\nmin = [0.0, 0.08]\nmax = [0.1, 0.1]\n", 0.055,
      0.035);
  const double own = pressureAt(below, 0.055, 0.035);
  const double column = pressureAt("[[fluid.blocks]]\nmin = [0.0, 0.0]\nmax = [0.1, 0.1]\n",
                                   0.055, 0.035);
  // rho0 |g| (top - y): 0.08 + 0.02 is the column's 0.1 to the last bit or two, hence a
  // relative 1e-12 (the pressures are ~640 Pa; the one-block case is what it was before).
  EXPECT_NEAR(full, column, 1e-12 * column);
  EXPECT_NEAR(own, 1000.0 * 9.81 * (0.08 - 0.035), 1e-12 * own);
  EXPECT_GT(full - own, 0.99 * 1000.0 * 9.81 * 0.02);
  expectHas(errorOf("[fluid]\nparticle_spacing = 0.01\n[[fluid.blocks]]\nmin = [0.0, 0.0]\n"
                    "max = [0.1, 0.1]\nhead = -0.01\n"),
            {"tank.toml", "head"});
}

// A case too large for the machine is refused before anything is allocated, naming the key
// (it used to allocate for 32 s and end in a bare std::bad_alloc). The count it is judged by
// is the one the geometry builds: checked on a case with blocks, a wall box, segments and a
// gate.
TEST(FluidConfig, ParticleCountBeforeBuildingIsTheBuiltCount) {
  FluidParams p;
  config::Schema s;
  declare(s, p);
  config::CaseFile::fromString("[fluid]\nparticle_spacing = 0.007\n" + kTank +
                                   "[[fluid.blocks]]\nmin = [0.2, 0.0]\nmax = [0.3137, 0.05]\n"
                                   "[[fluid.walls]]\nmin = [0.4, 0.0]\nmax = [0.43, 0.2]\n"
                                   "[[fluid.segments]]\na = [0.1, 0.0]\nb = [0.1, 0.1]\n"
                                   "gate = true\n"
                                   "[[fluid.segments]]\na = [0.5, 0.0]\nb = [0.6, 0.1]\n",
                               "tank.toml")
      .parse("fluid", s);
  FluidSolver solver(p, {0.0, -9.81}, "tank.toml");
  EXPECT_EQ(countParticles(p), static_cast<double>(solver.particles().size()));
}

TEST(FluidConfig, CaseLargerThanTheMachineIsRefusedBeforeBuilding) {
  const auto available = config::availableMemoryBytes();
  ASSERT_TRUE(available.has_value()) << "/proc/meminfo has no MemAvailable";
  // A 1 m square block at a spacing that needs ten times the machine's memory (500 B a particle).
  const double dp = std::sqrt(500.0 / (10.0 * *available));
  const std::string toml = "[fluid]\nparticle_spacing = " + std::to_string(dp) +
                           "\n[[fluid.blocks]]\nmin = [0.0, 0.0]\nmax = [1.0, 1.0]\n";
  const auto t0 = std::chrono::steady_clock::now();
  const std::string m = errorOf(toml);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
  expectHas(m, {"tank.toml", "[fluid] particle_spacing", "particles", "GB", "available",
                "larger particle_spacing"});
}
