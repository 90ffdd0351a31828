#pragma once
// The coupler's side of a checkpoint. Layout under the checkpoint directory (the run
// directory's checkpoints/):
//   wNNNNNN/fluid.h5, wNNNNNN/solid.h5   each side's state at t_n (written by the sides)
//   wNNNNNN/coupler.toml                 window, time, largest residual, case hash
//   latest                               "wNNNNNN": the newest checkpoint all three finished
// `latest` is replaced (write, rename) only after both sides confirmed theirs, so it always
// names a complete checkpoint; the one before it is kept, older ones are removed.
#include <cstdint>
#include <optional>
#include <string>

namespace sphdem::coupling {

struct CouplerCheckpoint {
  std::uint64_t window = 0;
  double time = 0;             // s
  double largestResidual = 0;  // N, of the windows before it
  std::string caseHash;
};

/// dir/wNNNNNN
std::string checkpointWindowDir(const std::string& dir, std::uint64_t window);
/// Writes coupler.toml of `c`, then points `latest` at it and prunes old checkpoints.
void writeCouplerCheckpoint(const std::string& dir, const CouplerCheckpoint& c);
/// The checkpoint `latest` names, checked to be complete (coupler.toml, fluid.h5, solid.h5)
/// and of `caseHash`; nullopt if there is no `latest`. Throws IoError naming what is wrong.
std::optional<CouplerCheckpoint> readLatestCheckpoint(const std::string& dir,
                                                      const std::string& caseHash);

}  // namespace sphdem::coupling
