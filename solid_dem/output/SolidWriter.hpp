#pragma once
// Frames of the solid (common FrameWriter: HDF5 + XDMF for ParaView) and the run's
// machine-readable result (result.json in the run directory).
//
// Particle fields: id, body, flags (bits: 1 clamped, 2/4 prescribed x/y velocity, 8 spin fixed), radius, velocity,
// displacement, force (unbalanced), rotation, intact_bonds, sigma11, sigma22, sigma12 [Pa].
// Bond fields (all bonds, broken ones too, so cracks show): state (0 intact, 1 broken), mode
// (0 none, 1 tension, 2 shear), break_time [s] (−1 while intact), sigma_n, sigma_s [Pa]
// (Eqs. 30–31; zero once broken).
#include <memory>
#include <string>
#include <vector>

#include "common/output/FrameWriter.hpp"
#include "solid_dem/solver/Solver.hpp"

namespace sphdem::solid {

class SolidWriter {
 public:
  /// Creates `h5Path` (and its .xmf); writes the run metadata.
  SolidWriter(const std::string& h5Path, const Solver& solver, const std::string& caseName);
  /// Restart: continues `h5Path` after its first `keepFrames` frames (the last at lastTime).
  SolidWriter(const std::string& h5Path, int keepFrames, double lastTime);
  void write(const Solver& solver);
  int frames() const { return frames_.frameCount(); }
  double lastTime() const { return lastTime_; }

 private:
  output::FrameWriter frames_;
  double lastTime_ = -1;
  // Scratch, reused between frames.
  std::vector<double> x_, y_, a_, b_, c_, d_;
  std::vector<std::int64_t> ids_;
  std::vector<std::int32_t> i32_, j32_;
};

/// What a standalone run reports besides frames.
struct RunSummary {
  std::string caseName;
  std::string stopReason;  ///< end_time | equilibrium | first_break
  bool equilibrium = false;
  double unbalancedRatio = 0;
  double wallSeconds = 0;
  int threads = 1;
  double massScale = 1;
};

/// Writes `path` (JSON): summary, counts, time step, boundary displacements, reactions and
/// applied forces, and the first break.
void writeResultJson(const std::string& path, const Solver& solver, const RunSummary& s);

}  // namespace sphdem::solid
