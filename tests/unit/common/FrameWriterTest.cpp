// HDF5 output read back; the XDMF beside it names every frame, block and field; unchanged data
// is written once and linked; the spec is enforced; compression is on by default.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "common/Error.hpp"
#include "common/output/FrameWriter.hpp"
#include "common/output/OutputSpec.hpp"
#include "common/output/Schedule.hpp"
#include "tests/support/TempDir.hpp"

using namespace sphdem::output;

namespace {

/// A solid-like file: one flat particle block and a line block over it.
OutputSpec flatSpec() {
  OutputSpec s("test", "out.h5", "test frames");
  s.particles("particles", "", "discs")
      .int64("id", "1", "id")
      .real("density", "kg/m^3", "density")
      .vector("velocity", "m/s", "velocity");
  s.lines("bonds", "", "bond_", "particles", "bonds", "bonds")
      .int32("state", "1", "state", {{0, "intact", "ok"}, {1, "broken", "gone"}});
  return s;
}

/// A fluid-like file: two particle blocks in their own groups.
OutputSpec blockSpec() {
  OutputSpec s("test", "blocks.h5", "test blocks");
  for (const char* b : {"fluid", "walls"})
    s.particles(b, b, "particles").real("pressure", "Pa", "pressure").int32("kind", "1", "kind");
  return s;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void writeBlocks(FrameWriter& w, double t, double fluidY, double wallPressure) {
  std::vector<double> fx{0.0, 1.0, 2.0}, fy{fluidY, fluidY, fluidY}, fp{1, 2, 3};
  std::vector<double> wx{-1.0, -2.0}, wy{0.0, 0.0}, wp{wallPressure, wallPressure};
  std::vector<std::int32_t> fk{0, 0, 0}, wk{1, 1};
  w.beginFrame(t, static_cast<long long>(10 * t));
  w.block("fluid");
  w.positions(fx, fy);
  w.scalar("pressure", fp);
  w.scalar("kind", fk);
  w.block("walls");
  w.positions(wx, wy);
  w.scalar("pressure", wp);
  w.scalar("kind", wk);
  w.endFrame();
}

}  // namespace

TEST(FrameWriter, FramesReadBackAfterEachFlush) {
  const sphdem::testutil::TempDir tmp("sphdem_framewriter");
  const auto& dir = tmp.path();
  std::string path = (dir / "out.h5").string();
  {
    FrameWriter w(path, flatSpec());
    for (int f = 0; f < 2; ++f) {
      std::vector<double> x{0.0, 1.0, 2.0}, y{0.5, 0.5, f * 1.0}, rho{1000, 1001, 1002};
      std::vector<std::int64_t> id{10, 11, 12};
      std::vector<std::int32_t> bi{0, 1}, bj{1, 2}, state{0, 1};
      w.beginFrame(0.1 * f, 100 * f);
      w.positions(x, y);
      w.scalar("id", id);
      w.scalar("density", rho);
      w.vector("velocity", x, y);
      w.bonds(bi, bj);
      w.bondScalar("state", state);
      w.endFrame();
      // Readable while the writer still holds the file open: the frame was flushed.
      auto pos = readDataset(path, "/frames/00000" + std::to_string(f) + "/position");
      ASSERT_EQ(pos.size(), 9u);
      EXPECT_DOUBLE_EQ(pos[7], f * 1.0);
    }
  }
  EXPECT_DOUBLE_EQ(readAttribute(path, "/frames/000001", "time"), 0.1);
  auto rho = readDataset(path, "/frames/000001/density");
  EXPECT_DOUBLE_EQ(rho[2], 1002);
  auto bonds = readDataset(path, "/frames/000000/bonds");
  ASSERT_EQ(bonds.size(), 4u);
  EXPECT_DOUBLE_EQ(bonds[3], 2);
  // Every dataset says its unit, meaning and codes.
  EXPECT_EQ(readStringAttribute(path, "/frames/000001/density", "units"), "kg/m^3");
  EXPECT_EQ(readStringAttribute(path, "/frames/000001/velocity", "units"), "m/s");
  EXPECT_EQ(readStringAttribute(path, "/frames/000001/position", "units"), "m");
  EXPECT_EQ(readStringAttribute(path, "/frames/000001/bond_state", "codes"), "0 intact, 1 broken");
  EXPECT_EQ(readStringAttribute(path, "/frames/000001/bonds", "units"), "1");

  const std::string text = slurp(dir / "out.xmf");
  EXPECT_NE(text.find("out.h5:/frames/000001/velocity"), std::string::npos);
  EXPECT_NE(text.find("TopologyType=\"Polyline\""), std::string::npos);
  EXPECT_NE(text.find("<Time Value=\"0.1\"/>"), std::string::npos);
  // One vertex cell per particle with explicit connectivity (not a bare Polyvertex, which the
  // Xdmf3 reader turns into points without cells).
  EXPECT_NE(text.find("<Topology TopologyType=\"Polyvertex\" NodesPerElement=\"1\" "
                      "NumberOfElements=\"3\">"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("out.h5:/topology/vertices_3"), std::string::npos);
  EXPECT_EQ(readDataset(path, "/topology/vertices_3"), (std::vector<double>{0, 1, 2}));
  // Named blocks: a temporal collection each, and a file each for the default reader.
  EXPECT_NE(text.find("<Grid Name=\"particles\" GridType=\"Collection\" "
                      "CollectionType=\"Temporal\">"),
            std::string::npos);
  EXPECT_NE(text.find("<Grid Name=\"bonds\" GridType=\"Collection\""), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "out_particles.xmf"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out_bonds.xmf"));
  EXPECT_EQ(slurp(dir / "out_bonds.xmf").find("Name=\"particles\""), std::string::npos);
}

TEST(FrameWriter, UnchangedDataIsWrittenOnceAndLinked) {
  const sphdem::testutil::TempDir tmp("sphdem_framewriter");
  const std::string path = tmp.file("blocks.h5");
  {
    FrameWriter w(path, blockSpec());
    writeBlocks(w, 0.0, 0.5, 7.0);
    writeBlocks(w, 0.1, 0.4, 7.0);  // the fluid moves, the walls do not
    writeBlocks(w, 0.2, 0.3, 8.0);  // the walls' pressure changes
    // Frame 0 writes all 6 datasets; frame 1 the fluid's position and links the other 5;
    // frame 2 the fluid's position and the walls' pressure, and links the other 4.
    EXPECT_EQ(w.datasetsWritten(), 6u + 1u + 2u);
    EXPECT_EQ(w.datasetsLinked(), 5u + 4u);
  }
  // Each frame reads back complete, through the links.
  EXPECT_EQ(readDataset(path, "/frames/000002/walls/position"),
            (std::vector<double>{-1, 0, 0, -2, 0, 0}));
  EXPECT_EQ(readDataset(path, "/frames/000002/walls/pressure"), (std::vector<double>{8, 8}));
  EXPECT_EQ(readDataset(path, "/frames/000001/walls/pressure"), (std::vector<double>{7, 7}));
  // The `frame` attribute names the frame that wrote the dataset.
  EXPECT_EQ(readAttribute(path, "/frames/000002/walls/position", "frame"), 0.0);
  EXPECT_EQ(readAttribute(path, "/frames/000002/walls/pressure", "frame"), 2.0);
  EXPECT_EQ(readAttribute(path, "/frames/000002/fluid/position", "frame"), 2.0);
  EXPECT_EQ(readAttribute(path, "/frames/000002/fluid/kind", "frame"), 0.0);
  // The XDMF names the written copy, never a link.
  const std::string text = slurp(std::filesystem::path(path).replace_extension(".xmf"));
  EXPECT_EQ(text.find("/frames/000002/walls/position"), std::string::npos);
  EXPECT_EQ(text.find("/frames/000001/walls/pressure"), std::string::npos);
  EXPECT_NE(text.find("/frames/000002/walls/pressure"), std::string::npos);
  EXPECT_NE(text.find("/frames/000002/fluid/position"), std::string::npos);
  const std::regex wallsPos("blocks.h5:/frames/000000/walls/position");
  EXPECT_EQ(std::distance(std::sregex_iterator(text.begin(), text.end(), wallsPos),
                          std::sregex_iterator()),
            3);  // frames 0, 1 and 2 all use it
}

TEST(FrameWriter, ARestartKeepsLinkingToTheKeptFrames) {
  const sphdem::testutil::TempDir tmp("sphdem_framewriter");
  const std::string path = tmp.file("blocks.h5");
  {
    FrameWriter w(path, blockSpec());
    for (int k = 0; k < 4; ++k) writeBlocks(w, 0.1 * k, 0.5 - 0.1 * k, 7.0);
  }
  {
    FrameWriter w(path, blockSpec(), FrameWriter::Resume{2});
    writeBlocks(w, 0.2, 0.3, 7.0);
    EXPECT_EQ(w.datasetsWritten(), 1u);  // the fluid's position; the rest linked to frame 0
  }
  EXPECT_EQ(readAttribute(path, "/frames/000002/walls/position", "frame"), 0.0);
  EXPECT_EQ(readAttribute(path, "/frames/000002/fluid/position", "frame"), 2.0);
  EXPECT_THROW(readAttribute(path, "/frames/000003", "time"), sphdem::IoError);
  const std::string text = slurp(std::filesystem::path(path).replace_extension(".xmf"));
  EXPECT_NE(text.find("blocks.h5:/frames/000000/walls/position"), std::string::npos);
  EXPECT_NE(text.find("blocks.h5:/frames/000002/fluid/position"), std::string::npos);
  EXPECT_EQ(text.find("/frames/000003/"), std::string::npos);
}

TEST(FrameWriter, CompressionIsOnByDefaultAndCanBeTurnedOff) {
  const sphdem::testutil::TempDir tmp("sphdem_framewriter");
  auto size = [&](const std::string& name, FrameWriterOptions o) {
    const std::string path = tmp.file(name);
    {
      FrameWriter w(path, flatSpec(), o);
      const std::size_t n = 20000;
      std::vector<double> x(n), y(n, 0.25), rho(n, 1000.0);
      std::vector<std::int64_t> id(n);
      for (std::size_t i = 0; i < n; ++i) x[i] = 1e-3 * static_cast<double>(i), id[i] = i;
      w.beginFrame(0, 0);
      w.positions(x, y);
      w.scalar("id", id);
      w.scalar("density", rho);
      w.vector("velocity", y, y);
      w.bonds({}, {});
      w.bondScalar("state", std::span<const std::int32_t>{});
      w.endFrame();
      EXPECT_EQ(readDataset(path, "/frames/000000/density")[19999], 1000.0);
    }
    return std::filesystem::file_size(path);
  };
  const auto packed = size("gzip.h5", {}), plain = size("none.h5", {false, 4});
  // 20000 x (3 + 3 + 1 + 1) x 8 bytes = 1.28 MB raw; regular data packs far below a tenth.
  EXPECT_GT(plain, 1'280'000u);
  EXPECT_LT(packed, plain / 10) << packed << " vs " << plain;
}

TEST(FrameWriter, WritesOnlyWhatTheSpecDeclaresAndAllOfIt) {
  const sphdem::testutil::TempDir tmp("sphdem_framewriter");
  FrameWriter w(tmp.file("out.h5"), flatSpec());
  std::vector<double> x{0.0}, y{0.0};
  w.beginFrame(0, 0);
  w.positions(x, y);
  try {
    w.scalar("mass", x);
    FAIL() << "an undeclared field was written";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("'mass' of block 'particles' is not declared"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(w.scalar("id", x), std::logic_error);  // declared int64, written as double
  EXPECT_THROW(w.setMetadata("colour", "blue"), std::logic_error);
  try {
    w.endFrame();  // id, density, velocity and the bonds are missing
    FAIL() << "a frame without its declared fields was accepted";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("no field 'id' in block 'particles'"), std::string::npos)
        << e.what();
  }
}

TEST(FrameWriter, UnwritableDirectoryIsAClearError) {
  try {
    FrameWriter w("/nonexistent_dir/out.h5", flatSpec());
    FAIL() << "no error";
  } catch (const sphdem::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir/out.h5: cannot create"),
              std::string::npos);
  }
}

TEST(OutputSpec, TheReferenceListsEveryDatasetWithUnitAndCodes) {
  const std::string md = flatSpec().markdown();
  EXPECT_NE(md.find("| `position` | float64 N×3 | m |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `density` | float64 N | kg/m^3 | density |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `bonds` | int32 M×2 | 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `bond_state` | int32 M | 1 | state. Codes: `0` intact (ok); `1` broken "
                    "(gone) |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("#### Block `bonds`: line cells over block `particles`"), std::string::npos);
  EXPECT_NE(blockSpec().markdown().find("`/frames/NNNNNN/walls/*`"), std::string::npos);
}

TEST(PeriodicSchedule, CoupledFramesFallOnTheNearestWindowStart) {
  // Window 3 ms, frames every 5 ms: boundaries 0, 3, 6, 9, 12, 15 ms; 5 ms is nearest 6, 10
  // nearest 9, 15 is 15 itself.
  PeriodicSchedule s(0.005);
  std::vector<int> due;
  for (int n = 0; n <= 5; ++n)
    if (s.dueAtWindow(0.003 * n, 0.003)) due.push_back(n);
  EXPECT_EQ(due, (std::vector<int>{0, 2, 3, 5}));
  // The elastic gate's: window 40 us, frames every 5 ms: every 125th window start, none twice,
  // and the multiple at the end time (0.4 s = window 10000) is left to the final frame.
  PeriodicSchedule g(0.005);
  std::vector<int> windows;
  for (int n = 0; n < 10000; ++n)
    if (g.dueAtWindow(n * 4.0e-5, 4.0e-5)) windows.push_back(n);
  ASSERT_EQ(windows.size(), 80u);
  for (std::size_t k = 0; k < windows.size(); ++k) EXPECT_EQ(windows[k], 125 * static_cast<int>(k));
}
