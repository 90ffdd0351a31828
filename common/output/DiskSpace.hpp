#pragma once
// A full disk, met before it corrupts anything. HDF5 does not write transactionally: a frame
// whose datasets fail half-way leaves the file's metadata inconsistent ("addr overflow" when
// it is listed), and its exit-time cleanup then crashed the programs. So each writer asks,
// before it starts a frame, a block of rows or a checkpoint, whether the file system has room
// for it and for kReserveBytes more (the logs, the XDMF, the other programs' last frames),
// and refuses with a clear error naming the file, the space needed and the space free; what
// was written before stays complete and readable. (Another process filling the disk between
// the check and the write can still make a write fail: that error is reported too, but the
// file's last frame may then be lost.)
#include <cstdint>
#include <filesystem>
#include <sstream>
#include <string>
#include <system_error>

#include "common/Error.hpp"

namespace sphdem::output {

inline constexpr std::uintmax_t kReserveBytes = 1u << 20;  // 1 MiB

/// Call first in main(): HDF5 then does not close its files again in an atexit handler. After a
/// write failed (a full disk) that handler crashed the programs with SIGSEGV after main had
/// returned its exit code; every file our writers keep is flushed after each frame or block,
/// and closed by their destructors, so there is nothing left for it to do.
void disableHdf5ExitCleanup();

/// Throws DiskFullError when the file system of `path` has less than `bytes` + kReserveBytes
/// available to this user. A file system that cannot be asked is assumed to have room.
inline void requireFreeSpace(const std::string& path, std::uintmax_t bytes,
                             const std::string& what) {
  std::error_code ec;
  std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (dir.empty()) dir = ".";
  const auto space = std::filesystem::space(dir, ec);
  if (ec) return;
  const std::uintmax_t need = bytes + kReserveBytes;
  if (space.available >= need) return;
  auto mib = [](std::uintmax_t b) { return static_cast<double>(b) / 1048576.0; };
  std::ostringstream m;
  m.precision(3);
  m << path << ": the disk is full: " << what << " needs about " << mib(need)
    << " MiB (with a " << mib(kReserveBytes) << " MiB reserve), and " << mib(space.available)
    << " MiB are free on the file system of " << dir.string()
    << "; everything written before this is complete. Free space and continue with --restart "
       "(from the latest checkpoint), or choose another --out";
  throw DiskFullError(m.str());
}

}  // namespace sphdem::output
