// HDF5/XDMF output and result.json of a short standalone run, read back.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/config/CaseFile.hpp"
#include "common/output/FrameWriter.hpp"
#include "solid_dem/solver/StandaloneRun.hpp"
#include "tests/support/TempDir.hpp"

using namespace sphdem;
using namespace sphdem::solid;

TEST(SolidOutput, FramesAndResultReadBack) {
  const testutil::TempDir tmp("sphdem_solid_output");
  const std::string dir = tmp.file("run");
  const std::string toml =
      "[case]\nname = \"plate\"\nend_time = 2e-6\ngravity = [0, -9.81]\n"
      "[output]\nframe_interval = 1e-6\n"
      "[solid]\ndensity = 2800\nyoungs_modulus = 70e9\npoisson_ratio = 0.33\n"
      "tensile_strength = 310e6\n"
      "[[solid.bodies]]\nsize = [0.004, 0.002]\nradius = 0.0005\n"
      "[[solid.boundaries]]\nname = \"left\"\nmax = [0.0011, 1]\nmin = [-1, -1]\n";
  const std::string path = tmp.file("case.toml");
  { std::ofstream(path) << toml; }
  auto c = loadSolidCase(config::CaseFile(path));
  runStandalone(c, {dir, 1});
  const std::string h5 = dir + "/solid.h5";
  ASSERT_TRUE(std::filesystem::exists(h5));
  ASSERT_TRUE(std::filesystem::exists(dir + "/solid.xmf"));
  // 4 + 3 discs (rows of 4 and 3), bonds 3 + 2 + 6.
  auto pos = output::readDataset(h5, "/frames/000000/position");
  ASSERT_EQ(pos.size(), 7u * 3);
  EXPECT_DOUBLE_EQ(pos[0], 0.0005);
  EXPECT_DOUBLE_EQ(pos[2], 0.0);
  auto bonds = output::readDataset(h5, "/frames/000000/bonds");
  EXPECT_EQ(bonds.size(), 11u * 2);
  EXPECT_EQ(output::readDataset(h5, "/frames/000001/bond_state").size(), 11u);
  EXPECT_EQ(output::readDataset(h5, "/frames/000001/bond_break_time")[0], -1.0);
  auto flags = output::readDataset(h5, "/frames/000001/flags");
  EXPECT_EQ(flags[0], 1.0);  // the left column is clamped
  EXPECT_EQ(flags[1], 0.0);
  for (const char* f : {"sigma11", "radius", "id", "velocity", "bond_sigma_n", "bond_mode"})
    EXPECT_NO_THROW(output::readDataset(h5, std::string("/frames/000001/") + f)) << f;
  // The mass is rho pi r^2 thickness (thickness 1 m by default): 2800 pi 0.0005^2 kg, the
  // clamped discs' too; the spin is written beside it (scripts/gate_energy.py reads both).
  auto mass = output::readDataset(h5, "/frames/000001/mass");
  ASSERT_EQ(mass.size(), 7u);
  EXPECT_DOUBLE_EQ(mass[0], 2800.0 * 3.14159265358979323846 * 0.0005 * 0.0005);
  EXPECT_EQ(output::readDataset(h5, "/frames/000001/angular_velocity").size(), 7u);
  // Under gravity the free discs have started to fall.
  auto disp = output::readDataset(h5, "/frames/000002/displacement");
  EXPECT_LT(disp[3 * 3 + 1], 0.0);
  EXPECT_GT(output::readAttribute(h5, "/metadata", "time_step"), 0.0);
  std::ifstream r(dir + "/result.json");
  std::stringstream text;
  text << r.rdbuf();
  EXPECT_NE(text.str().find("\"stop_reason\": \"end_time\""), std::string::npos);
  EXPECT_NE(text.str().find("\"particles\": 7"), std::string::npos);
}
