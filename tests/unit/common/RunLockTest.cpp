// RunLock (common/config/RunLock.hpp): one holder per role and directory, refused naming the
// holder; released when the holder goes; roles independent.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "common/Error.hpp"
#include "common/config/RunLock.hpp"

using namespace sphdem;

namespace {

std::string tempDir() {
  const auto d = std::filesystem::temp_directory_path() /
                 ("sphdem_runlock_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d.string();
}

}  // namespace

TEST(RunLock, SecondHolderIsRefusedNamingTheFirst) {
  const std::string dir = tempDir();
  {
    config::RunLock first(dir, "fluid");
    // flock(2) locks belong to an open file: a second open, even in this process, conflicts.
    try {
      config::RunLock second(dir, "fluid");
      FAIL() << "a second fluid lock was granted";
    } catch (const RunDirectoryBusy& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(dir), std::string::npos) << m;
      EXPECT_NE(m.find("another fluid runs there"), std::string::npos) << m;
      EXPECT_NE(m.find("pid " + std::to_string(::getpid())), std::string::npos) << m;
      EXPECT_NE(m.find("test_common"), std::string::npos) << m;  // the holder's command line
      EXPECT_NE(m.find("started 20"), std::string::npos) << m;
      EXPECT_NE(m.find("--out"), std::string::npos) << m;  // what to do about it
    }
    config::RunLock other(dir, "solid");  // another role: independent
  }
  config::RunLock again(dir, "fluid");  // released with its holder; the file stays
  EXPECT_TRUE(std::filesystem::exists(dir + "/.lock.fluid"));
  std::filesystem::remove_all(dir);
}

TEST(RunLock, UnwritableDirectoryIsAnIoError) {
  EXPECT_THROW(config::RunLock("/nonexistent_sphdem_dir/x", "fluid"), IoError);
}
