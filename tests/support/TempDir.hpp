#pragma once
// A directory of a test's own: made by mkdtemp under temp_directory_path() ($TMPDIR, else
// /tmp) with a random suffix, so two test runs at once (of one build or of two, also in other
// pid namespaces sharing /tmp) never share a path, and removed with everything in it when the
// TempDir goes out of scope, the test passed or not.
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace sphdem::testutil {

class TempDir {
 public:
  /// A new directory named `prefix` + "_" + six random characters.
  explicit TempDir(const std::string& prefix = "sphdem_test") {
    const std::string pattern =
        (std::filesystem::temp_directory_path() / (prefix + "_XXXXXX")).string();
    std::vector<char> name(pattern.begin(), pattern.end());
    name.push_back('\0');
    if (::mkdtemp(name.data()) == nullptr)
      throw std::system_error(errno, std::generic_category(), "mkdtemp " + pattern);
    path_ = name.data();
  }
  ~TempDir() {
    std::error_code ignored;  // a destructor must not throw; a leftover is only untidy
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  /// The path of `name` inside the directory.
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace sphdem::testutil
