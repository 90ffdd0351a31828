#pragma once
// Frames of the solid (common FrameWriter: HDF5 + XDMF for ParaView) and the run's
// machine-readable result (result.json in the run directory).
//
// What each frame holds (blocks "particles" and "bonds", every field with its unit and the codes
// of flags, bond_state and bond_mode) is declared in SolidOutputSpec.cpp; `solid_dem
// --output-reference` prints it.
#include <memory>
#include <string>
#include <vector>

#include "common/output/FrameWriter.hpp"
#include "solid_dem/solver/Solver.hpp"

namespace sphdem::solid {

class SolidWriter {
 public:
  /// Creates `h5Path` (and its .xmf); writes the run metadata.
  SolidWriter(const std::string& h5Path, const Solver& solver, const std::string& caseName,
              output::FrameWriterOptions options = {});
  /// Restart: continues `h5Path` after its first `keepFrames` frames (the last at lastTime).
  SolidWriter(const std::string& h5Path, int keepFrames, double lastTime,
              output::FrameWriterOptions options = {});
  /// One frame at the solver's time, or at `time` (a coupled run: the window's start time,
  /// which the fluid writes too).
  void write(const Solver& solver) { write(solver, solver.time()); }
  void write(const Solver& solver, double time);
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
