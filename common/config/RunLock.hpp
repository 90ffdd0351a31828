#pragma once
// One process per role in a run directory. Two runs writing into one directory corrupt each
// other's HDF5 files (and a second stack would delete the first one's coupler.ipc), so each
// program takes an exclusive flock(2) on <dir>/.lock.<role> for as long as it runs, and
// scripts/run_coupled.sh takes <dir>/.lock.stack the same way (flock(1)). A lock held by another
// process is refused at once, naming its holder (pid, command line, start time), which the
// holder writes into the file after taking it. The kernel drops the lock when the holder exits,
// however it exits (kill -9 too): a stale file never blocks a later run.
#include <string>

namespace sphdem::config {

class RunLock {
 public:
  /// Takes <dir>/.lock.<role> ("fluid", "solid", "coupler"). Throws RunDirectoryBusy naming the
  /// directory, the role and the holder when another process holds it; IoError when the file
  /// cannot be created.
  RunLock(const std::string& dir, const std::string& role);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

/// What a holder writes into its lock file: "pid <pid>\ncommand <argv joined>\nstarted <UTC>".
std::string describeThisProcess();

}  // namespace sphdem::config
