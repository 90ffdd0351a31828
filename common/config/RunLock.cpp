#include "common/config/RunLock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>

#include "common/Error.hpp"

namespace sphdem::config {

std::string describeThisProcess() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (char& c : raw)
    if (c == '\0') c = ' ';
  while (!raw.empty() && raw.back() == ' ') raw.pop_back();
  char when[32] = "";
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  if (gmtime_r(&now, &tm)) std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &tm);
  std::ostringstream o;
  o << "pid " << ::getpid() << "\ncommand " << raw << "\nstarted " << when << "\n";
  return o.str();
}

namespace {

// The holder's note, on one line: "pid 123 (fluid_sph case.toml --out runs/x, started ...)".
std::string holderOf(int fd) {
  char buf[4096];
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  if (n <= 0) return "a process that has not written its name yet";
  std::istringstream in(std::string(buf, static_cast<std::size_t>(n)));
  std::string line, pid, command, started;
  while (std::getline(in, line)) {
    if (line.rfind("pid ", 0) == 0) pid = line.substr(4);
    if (line.rfind("command ", 0) == 0) command = line.substr(8);
    if (line.rfind("started ", 0) == 0) started = line.substr(8);
  }
  return "pid " + pid + " (" + command + (started.empty() ? "" : ", started " + started) + ")";
}

}  // namespace

RunLock::RunLock(const std::string& dir, const std::string& role)
    : path_(dir + "/.lock." + role) {
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw IoError(path_ + ": cannot create the run directory's lock file (" +
                  std::strerror(errno) + ")");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    const std::string holder = err == EWOULDBLOCK ? holderOf(fd_) : std::strerror(err);
    ::close(fd_);
    fd_ = -1;
    throw RunDirectoryBusy(dir + ": the run directory is in use: another " + role +
                           " runs there, " + holder +
                           "; wait for it to finish, stop it, or choose another --out");
  }
  const std::string me = describeThisProcess();
  // Best effort: the lock, not the note, is what excludes; a full disk must not stop the run.
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t w = ::pwrite(fd_, me.data(), me.size(), 0);
  }
}

RunLock::~RunLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock; the file stays (it is harmless)
}

}  // namespace sphdem::config
