#pragma once
// The messages both implicit schemes exchange in one iteration of window n, each received
// with its checks (window, iteration, start or end of the window, ids), and the verdict that
// ends the iteration. The schemes differ only in the order they call these in.
#include <cstdint>
#include <string>

#include "Channel.hpp"
#include "WindowRecord.hpp"
#include "schemes/CouplingScheme.hpp"
#include "schemes/WindowInterface.hpp"

namespace sphdem::coupling {

class ImplicitExchange {
 public:
  explicit ImplicitExchange(SchemeContext& context) : ctx_(context) {}

  /// Iteration 0's first messages: each side's CheckpointDone (if due), then S_n (the start
  /// of the window, iteration 0), checked. Adds its timings to `w`.
  Received receiveWindowStart(std::uint64_t n, WindowRecord& w);
  /// The solid's state at the start of iteration k > 0: S_n again, bit for bit.
  void receiveStartAgain(const WindowInterface& iface, std::uint64_t n, std::uint32_t k,
                         WindowRecord& w);
  /// Messages of iteration k due from both sides, in any order: the fluid's forces and the
  /// solid's end state; either may be left out.
  struct Answers {
    Received forces, end;
  };
  Answers receiveAnswers(std::uint64_t n, std::uint32_t k, bool forces, bool end);
  /// The checks of a forces message of iteration k for S_n's ids; adds it to `w` (timings,
  /// and its force balance, which the last iteration's replaces).
  void checkForces(const Received& out, const WindowInterface& iface, std::uint32_t k,
                   WindowRecord& w) const;
  /// The checks of an end state of iteration k; its displacement into `d`.
  void takeEnd(const Received& end, const WindowInterface& iface, std::uint32_t k,
               std::span<double> d, WindowRecord& w) const;
  /// Iteration k's state for the fluid: motion `d` (WindowInterface::fluidStateFor).
  void sendFluidState(WindowInterface& iface, std::span<const double> d, std::uint32_t k);
  /// Iteration k's forces for the solid: vector `f`.
  void sendSolidForces(WindowInterface& iface, std::span<const double> f, std::uint32_t k);
  /// The verdict on iteration k of window n, to both sides.
  void sendVerdict(std::uint64_t n, std::uint32_t k, bool accepted);
  /// Window n accepted at iteration k: the verdict to both sides, then `w` (with its
  /// iterations, residuals and the hub's busy time) and the accepted forces into the record.
  void accept(std::uint64_t n, std::uint32_t k, double displacementResidual, double forceResidual,
              double busySeconds, WindowRecord& w, const WindowInterface& iface,
              const InterfaceForces& forces);

 private:
  BulkScalars scalars(std::uint64_t n, std::uint32_t k) const;
  SchemeContext& ctx_;
};

}  // namespace sphdem::coupling
