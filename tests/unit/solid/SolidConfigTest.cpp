// Every [solid] config error path by its message (file, key, value, what is allowed).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/Error.hpp"
#include "common/config/CaseCheck.hpp"
#include "common/config/CaseFile.hpp"
#include "solid_dem/config/SolidConfig.hpp"
#include "solid_dem/solver/Solver.hpp"

using namespace sphdem;
using namespace sphdem::solid;

namespace {

const std::string kCase = "[case]\nend_time = 0.1\n";
const std::string kMaterial =
    "[solid]\ndensity = 2800\nyoungs_modulus = 70e9\npoisson_ratio = 0.33\n"
    "tensile_strength = 310e6\n";
const std::string kBody = "[[solid.bodies]]\nsize = [0.01, 0.002]\nradius = 0.0005\n";

SolidCase load(const std::string& text) {
  return loadSolidCase(config::CaseFile::fromString(text, "beam.toml"));
}

std::string errorOf(const std::string& text) {
  try {
    SolidCase c = load(text);
    Solver s(c.solid, c.caseSettings.gravity, c.path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

void expectHas(const std::string& msg, std::initializer_list<const char*> parts) {
  for (const char* p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
}

}  // namespace

TEST(SolidConfig, ValidCaseParsesWithDefaults) {
  SolidCase c = load(kCase + kMaterial + kBody);
  EXPECT_DOUBLE_EQ(c.solid.density, 2800);
  EXPECT_DOUBLE_EQ(c.solid.thickness, 1.0);
  EXPECT_EQ(c.solid.damping.model, "none");
  EXPECT_DOUBLE_EQ(c.solid.stop.equilibriumRatio, 1e-7);
  ASSERT_EQ(c.solid.bodies.size(), 1u);
  EXPECT_EQ(c.solid.bodies[0].packing, "hexagonal");
  EXPECT_EQ(errorOf(kCase + kMaterial + kBody), "no error");
}

TEST(SolidConfig, PoissonRatioAboveOneThirdIsRefusedWithTheReason) {
  std::string t = kCase + kMaterial + kBody;
  t.replace(t.find("0.33"), 4, "0.4");
  expectHas(errorOf(t), {"beam.toml", "[solid]", "poisson_ratio = 0.4", "1/3", "Eq. 18",
                         "negative"});
}

TEST(SolidConfig, OneThirdExactlyIsAllowed) {
  std::string t = kCase + kMaterial + kBody;
  t.replace(t.find("0.33"), 4, "0.3333333333333333");
  EXPECT_EQ(errorOf(t), "no error");
}

TEST(SolidConfig, MissingRequiredKeysAreNamed) {
  expectHas(errorOf(kCase + "[solid]\ndensity = 2800\n" + kBody),
            {"beam.toml", "missing required key 'youngs_modulus'"});
  expectHas(errorOf(kCase + kMaterial), {"bodies"});
  expectHas(errorOf(kCase + kMaterial + "[[solid.bodies]]\nsize = [0.01, 0.002]\n"),
            {"missing required key 'radius'"});
}

TEST(SolidConfig, UnknownKeysAndNamesSuggestTheValidOnes) {
  expectHas(errorOf(kCase + kMaterial + "densty = 1\n" + kBody),
            {"unknown key 'densty'", "Did you mean 'density'"});
  expectHas(errorOf(kCase + kMaterial + "[solid.damping]\nmodel = \"locl\"\n" + kBody),
            {"model", "locl", "local", "viscous"});
  expectHas(errorOf(kCase + kMaterial + kBody + "[[solid.boundaries]]\nkind = \"fixed\"\n"),
            {"kind", "fixed", "clamp", "velocity"});
  expectHas(errorOf(kCase + kMaterial + kBody + "packing = \"cubic\"\n"),
            {"packing", "cubic", "hexagonal"});
}

TEST(SolidConfig, OutOfRangeValuesAreRefused) {
  expectHas(errorOf(kCase + kMaterial + "time_step_safety = 2\n" + kBody),
            {"time_step_safety", "2"});
  expectHas(errorOf(kCase + kMaterial + "mass_scale = 0\n" + kBody), {"mass_scale"});
  std::string neg = kCase + kMaterial + kBody;
  neg.replace(neg.find("radius = 0.0005"), 15, "radius = -0.0005");
  expectHas(errorOf(neg), {"radius"});
}

TEST(SolidConfig, BodySmallerThanOneParticle) {
  std::string t = kCase + kMaterial + "[[solid.bodies]]\nname = \"tiny\"\nsize = [0.0008, 0.002]\n"
                                      "radius = 0.0005\n";
  expectHas(errorOf(t), {"beam.toml", "solid.bodies #1 'tiny'", "size = [0.0008, 0.002]",
                         "at least 2 × radius"});
}

TEST(SolidConfig, BoxWithMaxBelowMin) {
  std::string t = kCase + kMaterial + kBody +
                  "[[solid.boundaries]]\nname = \"left\"\nmin = [0.01, 0]\nmax = [0, 1]\n";
  expectHas(errorOf(t), {"solid.boundaries #1 'left'", "max = [0, 1]", "below min",
                         "max >= min"});
}

TEST(SolidConfig, RegionThatSelectsNoParticle) {
  std::string t = kCase + kMaterial + kBody +
                  "[[solid.boundaries]]\nname = \"nowhere\"\nmin = [5, 5]\nmax = [6, 6]\n";
  expectHas(errorOf(t), {"beam.toml", "'nowhere'", "holds no particle", "widen"});
}

TEST(SolidConfig, RampNotForClamps) {
  std::string t = kCase + kMaterial + kBody +
                  "[[solid.boundaries]]\nname = \"c\"\nmax = [1, 1]\nramp_time = 0.1\n";
  expectHas(errorOf(t), {"'c'", "ramp_time = 0.1", "\"force\" or \"velocity\"", "clamp"});
}

TEST(SolidConfig, DegenerateWall) {
  std::string t = kCase + kMaterial + kBody + "[[solid.walls]]\nname = \"w\"\na = [1, 2]\nb = [1, 2]\n";
  expectHas(errorOf(t), {"solid.walls #1 'w'", "a = b = [1, 2]", "two distinct"});
}

TEST(SolidConfig, ViscousDampingNeedsARate) {
  std::string t = kCase + kMaterial + "[solid.damping]\nmodel = \"viscous\"\n" + kBody;
  expectHas(errorOf(t), {"solid.damping", "viscous_rate > 0", "got 0"});
}

TEST(SolidConfig, ReferenceListsEveryKey) {
  const std::string ref = configReference();
  for (const char* key : {"youngs_modulus", "poisson_ratio", "tensile_strength", "mass_scale",
                          "time_step_safety", "bond_moment", "viscous_rate", "equilibrium_ratio",
                          "at_first_break", "ramp_time", "velocity", "end_time", "frame_interval"})
    EXPECT_NE(ref.find(key), std::string::npos) << key;
}

TEST(SolidConfig, VelocityOptionsOnlyForVelocityBoundaries) {
  std::string t = kCase + kMaterial + kBody +
                  "[[solid.boundaries]]\nname = \"f\"\nkind = \"force\"\nregion = \"nearest\"\n"
                  "components = \"y\"\n";
  expectHas(errorOf(t), {"'f'", "components / fix_rotation", "kind = \"velocity\"", "\"force\""});
  std::string bad = kCase + kMaterial + kBody +
                    "[[solid.boundaries]]\nkind = \"velocity\"\ncomponents = \"z\"\n";
  expectHas(errorOf(bad), {"components", "\"z\"", "\"xy\""});
}

// A case too large for the machine is refused before any disc is allocated, naming the key; the
// count it is judged by is the packing's own (checked for rows along x and along y, with an odd
// and an even number of rows).
TEST(SolidConfig, DiscCountBeforeBuildingIsTheBuiltCount) {
  for (const char* body : {"[[solid.bodies]]\nsize = [0.01, 0.002]\nradius = 0.0005\n",
                           "[[solid.bodies]]\nsize = [0.0107, 0.0031]\nradius = 0.0004\n",
                           "[[solid.bodies]]\nsize = [0.004, 0.02]\nradius = 0.0005\n"
                           "row_direction = \"y\"\n"}) {
    SolidCase c = load(kCase + kMaterial + body);
    Solver s(c.solid, c.caseSettings.gravity, c.path);
    EXPECT_EQ(countDiscs(c.solid.bodies[0]), static_cast<double>(s.particles().size())) << body;
  }
}

TEST(SolidConfig, CaseLargerThanTheMachineIsRefusedBeforeBuilding) {
  const auto available = config::availableMemoryBytes();
  ASSERT_TRUE(available.has_value()) << "/proc/meminfo has no MemAvailable";
  // A 1 m square body of discs small enough to need ten times the machine (750 B a disc; a
  // disc of radius r covers 2 sqrt(3) r^2 of the packing).
  const double r = std::sqrt(750.0 / (10.0 * *available) / (2.0 * std::sqrt(3.0)));
  const std::string m = errorOf(kCase + kMaterial + "[[solid.bodies]]\nsize = [1.0, 1.0]\n"
                                "radius = " + std::to_string(r) + "\n");
  expectHas(m, {"beam.toml", "[solid.bodies] radius", "particles", "GB", "available",
                "larger discs"});
}
