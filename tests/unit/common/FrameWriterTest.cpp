// HDF5 output read back, and the XDMF beside it names every frame and field.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/Error.hpp"
#include "common/output/FrameWriter.hpp"
#include "tests/support/TempDir.hpp"

using namespace sphdem::output;

TEST(FrameWriter, FramesReadBackAfterEachFlush) {
  const sphdem::testutil::TempDir tmp("sphdem_framewriter");
  const auto& dir = tmp.path();
  std::string path = (dir / "out.h5").string();
  {
    FrameWriter w(path);
    w.setMetadata("program", "test");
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

  std::ifstream xmf(dir / "out.xmf");
  std::stringstream s;
  s << xmf.rdbuf();
  std::string text = s.str();
  EXPECT_NE(text.find("out.h5:/frames/000001/velocity"), std::string::npos);
  EXPECT_NE(text.find("TopologyType=\"Polyline\""), std::string::npos);
  EXPECT_NE(text.find("<Time Value=\"0.1\"/>"), std::string::npos);
}

TEST(FrameWriter, UnwritableDirectoryIsAClearError) {
  try {
    FrameWriter w("/nonexistent_dir/out.h5");
    FAIL() << "no error";
  } catch (const sphdem::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir/out.h5: cannot create"),
              std::string::npos);
  }
}
