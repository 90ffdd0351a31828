#include "common/config/RunDirectory.hpp"

#include <sys/un.h>
#include <unistd.h>

#include <filesystem>

#include "common/Error.hpp"

namespace sphdem::config {

std::string checkRunDirectory(const OutputSettings& o, const CaseSettings& c,
                              const std::string& override) {
  const std::string dir = runDirectoryPath(o, c, override);
  const std::string hint = "; choose another --out (or [output] directory)";
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path p = fs::absolute(dir, ec);
  // The directory itself if it exists, else the nearest ancestor that does.
  while (!fs::exists(p, ec) && p.has_parent_path() && p.parent_path() != p) p = p.parent_path();
  if (!fs::is_directory(p, ec))
    throw IoError(dir + ": cannot use it as the run directory: " + p.string() +
                  " exists and is not a directory" + hint);
  if (::access(p.c_str(), W_OK | X_OK) != 0)
    throw IoError(dir + ": the run directory " +
                  (p == fs::absolute(dir, ec) ? std::string("is not writable")
                                              : "cannot be created: " + p.string() +
                                                    " is not writable") +
                  hint);
  return dir;
}

std::size_t maxSocketPathLength() { return sizeof(sockaddr_un::sun_path) - 1; }

void checkEndpointSyntax(const std::string& endpoint, const std::string& where) {
  if (endpoint.rfind("ipc://", 0) == 0) {
    const std::size_t n = endpoint.size() - 6;
    if (n == 0) throw ConfigError(where + " = '" + endpoint + "': no path after ipc://");
    if (n > maxSocketPathLength())
      throw ConfigError(where + " = '" + endpoint + "': the socket path is " + std::to_string(n) +
                        " characters, more than the " + std::to_string(maxSocketPathLength()) +
                        " a Unix socket allows; use a shorter run directory (--out) or a tcp:// "
                        "endpoint");
    return;
  }
  if (endpoint.rfind("tcp://", 0) == 0) {
    const auto colon = endpoint.rfind(':');
    const std::string port = colon > 5 ? endpoint.substr(colon + 1) : "";
    long value = 0;
    bool digits = !port.empty() && port.size() <= 5 &&
                  port.find_first_not_of("0123456789") == std::string::npos;
    if (digits) value = std::stol(port);
    if (!digits || value < 1 || value > 65535)
      throw ConfigError(where + " = '" + endpoint + "': expected tcp://HOST:PORT with a port "
                        "from 1 to 65535");
    return;
  }
  throw ConfigError(where + " = '" + endpoint + "': expected \"ipc\" (the run directory's "
                    "coupler.ipc), ipc://PATH or tcp://HOST:PORT");
}

}  // namespace sphdem::config
