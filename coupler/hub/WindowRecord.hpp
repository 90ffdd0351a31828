#pragma once
// One window as the hub records it (coupling.h5 /windows, one row each: ExchangeRecord), and
// the WindowRecorder every scheme hands its windows to.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>

#include "InterfaceData.hpp"

namespace sphdem::coupling {

class ExchangeRecord;

/// Per-window figures, as recorded.
struct WindowRecord {
  std::uint64_t window = 0;
  double time = 0;
  std::size_t interfaceParticles = 0;
  double forceX = 0, forceY = 0;  // N, total fluid force on the solid
  double residual = 0;            // N, |sum f_solid + sum f_fluid-from-solid|
  double fluidCompute = 0, fluidWait = 0, solidCompute = 0, solidWait = 0;  // s
  double relaySeconds = 0;        // coupler's own time to check and forward
  // The scheme's iterations of this window (1 for an explicit scheme) and the convergence
  // residuals of the accepted one, |r| of the displacement block [m] and of the force block
  // [N] (ConvergenceMeasure); NaN where the scheme measures none (the explicit schemes).
  std::uint32_t iterations = 1;
  double displacementResidual = std::numeric_limits<double>::quiet_NaN();
  double forceResidual = std::numeric_limits<double>::quiet_NaN();
};

/// The third-law balance of one InterfaceForces: forceX/Y = sum f over the interface
/// particles, residual = |sum f + reaction| (what the solid got against what the fluid felt).
void addForceBalance(WindowRecord& w, const InterfaceForcesView& forces);

/// Where a scheme puts each finished window: the record (if any), the largest third-law
/// residual, and the per-window callback (progress line, tests).
class WindowRecorder {
 public:
  WindowRecorder(ExchangeRecord* record, std::function<void(const WindowRecord&)> onWindow,
                 double largestResidual);
  /// The record keeps every message in full: add() needs the window's state and forces.
  bool wantsMessages() const;
  /// Window w is final (accepted): recorded, and shown to the callback.
  void add(const WindowRecord& w, const InterfaceState& state, const InterfaceForces& forces);
  /// Writes the rows kept in memory (before a checkpoint names them as done).
  void flush();
  double largestResidual() const { return largestResidual_; }

 private:
  ExchangeRecord* record_;
  std::function<void(const WindowRecord&)> onWindow_;
  double largestResidual_;
};

}  // namespace sphdem::coupling
