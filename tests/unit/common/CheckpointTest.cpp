// Restart building blocks: a StateArchive reads back bit for bit and names what is wrong with a
// bad checkpoint; FrameWriter and SeriesWriter continue a file after its first k frames/rows.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "common/Error.hpp"
#include "common/checkpoint/StateArchive.hpp"
#include "common/output/FrameWriter.hpp"
#include "common/output/SeriesWriter.hpp"
#include "tests/support/TempDir.hpp"

using namespace sphdem;
using sphdem::checkpoint::StateArchive;

namespace {
bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
}  // namespace

TEST(StateArchive, EveryTypeReadsBackBitForBit) {
  const testutil::TempDir tmp("sphdem_checkpoint");
  StateArchive a;
  const std::vector<double> d{0.1, -0.0, 5e-324, std::numeric_limits<double>::max(), 1.0 / 3.0};
  a.put("d", d);
  a.put("i64", std::vector<std::int64_t>{-1, 1LL << 62});
  a.put("i32", std::vector<std::int32_t>{7, -7});
  a.put("u8", std::vector<std::uint8_t>{0, 255});
  a.put("empty", std::vector<double>{});
  a.put("t", 0.1 + 0.2);
  a.put("n", 123456789012LL);
  a.put("flag", true);
  const std::string path = tmp.file("archive.h5");
  a.write(path);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));  // written beside, then renamed
  const StateArchive b = StateArchive::read(path);
  std::vector<double> d2;
  b.get("d", d2, d.size());
  for (std::size_t k = 0; k < d.size(); ++k) EXPECT_TRUE(sameBits(d[k], d2[k])) << k;
  std::vector<std::int64_t> i64;
  b.get("i64", i64);
  EXPECT_EQ(i64, (std::vector<std::int64_t>{-1, 1LL << 62}));
  std::vector<std::int32_t> i32;
  b.get("i32", i32);
  EXPECT_EQ(i32, (std::vector<std::int32_t>{7, -7}));
  std::vector<std::uint8_t> u8;
  b.get("u8", u8);
  EXPECT_EQ(u8, (std::vector<std::uint8_t>{0, 255}));
  std::vector<double> empty{1.0};
  b.get("empty", empty);
  EXPECT_TRUE(empty.empty());
  EXPECT_TRUE(sameBits(b.getDouble("t"), 0.1 + 0.2));
  EXPECT_EQ(b.getInteger("n"), 123456789012LL);
  EXPECT_TRUE(b.getBool("flag"));
}

TEST(StateArchive, BadCheckpointsAreNamed) {
  const testutil::TempDir tmp("sphdem_checkpoint");
  StateArchive a;
  a.put("x", std::vector<double>{1, 2, 3});
  const std::string path = tmp.file("bad.h5");
  a.write(path);
  const StateArchive b = StateArchive::read(path);
  std::vector<double> v;
  std::vector<std::int32_t> w;
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const IoError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string missing = message([&] { b.get("y", v); });
  EXPECT_NE(missing.find(path), std::string::npos) << missing;
  EXPECT_NE(missing.find("'y' is missing"), std::string::npos) << missing;
  const std::string type = message([&] { b.get("x", w); });
  EXPECT_NE(type.find("'x' has type float64"), std::string::npos) << type;
  const std::string size = message([&] { b.get("x", v, 4); });
  EXPECT_NE(size.find("has 3 values, expected 4"), std::string::npos) << size;
  const std::string absent = message([&] { StateArchive::read(tmp.file("absent.h5")); });
  EXPECT_NE(absent.find("cannot open the checkpoint"), std::string::npos) << absent;
  std::ofstream(tmp.file("garbage.h5")) << "not hdf5";
  const std::string garbage = message([&] { StateArchive::read(tmp.file("garbage.h5")); });
  EXPECT_NE(garbage.find("garbage.h5"), std::string::npos) << garbage;
}

// A value changed after writing (a position, a kind, a bond state: any dataset) is refused on
// reading, naming the file and the dataset; so is a dataset without its checksum.
TEST(StateArchive, AChangedValueIsRefusedNamingTheDataset) {
  const testutil::TempDir tmp("sphdem_checkpoint");
  StateArchive a;
  a.put("x", std::vector<double>{1, 2, 3});
  a.put("kind", std::vector<std::int32_t>{0, 1, 2});
  const std::string path = tmp.file("edited.h5");
  a.write(path);
  auto message = [&] {
    try {
      StateArchive::read(path);
    } catch (const IoError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  ASSERT_EQ(message(), "no error");
  {  // x[1] = 2 + 1e-12, in place, as an editor or a flipped bit would
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    hid_t ds = H5Dopen2(f, "x", H5P_DEFAULT);
    const double v[3] = {1, 2 + 1e-12, 3};
    ASSERT_GE(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v), 0);
    H5Dclose(ds);
    H5Fclose(f);
  }
  const std::string changed = message();
  EXPECT_NE(changed.find(path), std::string::npos) << changed;
  EXPECT_NE(changed.find("dataset 'x' does not match its checksum"), std::string::npos) << changed;
  {  // the checksum removed too: refused as unchecked
    hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    hid_t ds = H5Dopen2(f, "x", H5P_DEFAULT);
    ASSERT_GE(H5Adelete(ds, "fnv1a64"), 0);
    H5Dclose(ds);
    H5Fclose(f);
  }
  const std::string unchecked = message();
  EXPECT_NE(unchecked.find("dataset 'x' has no checksum"), std::string::npos) << unchecked;
}

namespace {
output::OutputSpec valueSpec() {
  output::OutputSpec s("test", "resume.h5", "frames to resume");
  s.particles("particles", "", "points").real("value", "1", "a value");
  return s;
}
void writeFrame(output::FrameWriter& w, double t) {
  std::vector<double> x{t, 1.0}, y{0.0, t};
  w.beginFrame(t, static_cast<long long>(10 * t));
  w.positions(x, y);
  w.scalar("value", x);
  w.endFrame();
}
}  // namespace

TEST(FrameWriterResume, KeepsTheFirstFramesAndContinuesTheNumbering) {
  const testutil::TempDir tmp("sphdem_checkpoint");
  const std::string path = tmp.file("resume.h5");
  {
    output::FrameWriter w(path, valueSpec());
    for (int k = 0; k < 5; ++k) writeFrame(w, k);  // frames 0..4; a checkpoint saw 3 of them
  }
  {
    output::FrameWriter w(path, valueSpec(), output::FrameWriter::Resume{3});
    EXPECT_EQ(w.frameCount(), 3);
    writeFrame(w, 3.5);  // becomes frame 3; old 3 and 4 are gone
  }
  EXPECT_DOUBLE_EQ(output::readAttribute(path, "/frames/000002", "time"), 2.0);
  EXPECT_DOUBLE_EQ(output::readAttribute(path, "/frames/000003", "time"), 3.5);
  EXPECT_THROW(output::readAttribute(path, "/frames/000004", "time"), IoError);
  // The XDMF lists frames 0-3 with their fields.
  std::ifstream x(std::filesystem::path(path).replace_extension(".xmf"));
  std::stringstream text;
  text << x.rdbuf();
  EXPECT_NE(text.str().find("/frames/000003/value"), std::string::npos);
  EXPECT_NE(text.str().find("<Time Value=\"2\"/>"), std::string::npos);
  EXPECT_EQ(text.str().find("/frames/000004/"), std::string::npos);
  // Asking to keep more frames than the file has is refused, naming the file.
  EXPECT_THROW(output::FrameWriter(path, valueSpec(), output::FrameWriter::Resume{9}), IoError);
}

TEST(SeriesWriterResume, CutsTheRowsAfterTheCheckpoint) {
  const testutil::TempDir tmp("sphdem_checkpoint");
  const std::string path = tmp.file("series.h5");
  {
    output::SeriesWriter s(path, "windows", {"a", "b"});
    for (int k = 0; k < 6; ++k) s.append({double(k), double(-k)});
  }
  {
    output::SeriesWriter s(path, "windows", {"a", "b"}, output::SeriesWriter::Resume{4});
    EXPECT_EQ(s.rows(), 4u);
    s.append({40.0, -40.0});
  }
  const auto a = output::readDataset(path, "/windows/a");
  EXPECT_EQ(a, (std::vector<double>{0, 1, 2, 3, 40}));
  EXPECT_THROW(output::SeriesWriter(path, "windows", {"a", "b"}, output::SeriesWriter::Resume{9}),
               IoError);
  EXPECT_THROW(output::SeriesWriter(path, "windows", {"a", "c"}, output::SeriesWriter::Resume{1}),
               IoError);
}

// Rows are written in blocks (SeriesWriter.hpp): every row must reach the file by flush(), by
// the row limit, and by the destructor, in order, none twice.
TEST(SeriesWriterBlocks, EveryRowReachesTheFileOnceInOrder) {
  const testutil::TempDir tmp("sphdem_checkpoint");
  const std::string path = tmp.file("series_blocks.h5");
  const std::size_t n = output::SeriesWriter::kFlushRows + 7;
  {
    output::SeriesWriter s(path, "windows", {"a"});
    s.append({0.0});
    s.append({1.0});
    s.flush();
    EXPECT_EQ(output::readDataset(path, "/windows/a"), (std::vector<double>{0, 1}));
    for (std::size_t k = 2; k < n; ++k) s.append({double(k)});
    EXPECT_EQ(s.rows(), n);
    // The row limit wrote a block of kFlushRows (the loop takes well under kFlushSeconds); the
    // 5 after it are still in memory.
    EXPECT_EQ(output::readDataset(path, "/windows/a").size(), output::SeriesWriter::kFlushRows + 2);
  }
  const auto a = output::readDataset(path, "/windows/a");
  ASSERT_EQ(a.size(), n);
  for (std::size_t k = 0; k < n; ++k) EXPECT_EQ(a[k], double(k));
}
