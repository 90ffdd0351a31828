#pragma once
// The interface of one window of an implicit scheme, as the coupler iterates it: the solid's
// state at the window's start t_n (S_n), and the vectors the convergence measure and the
// acceleration work on, each of 2N values for N interface particles (the x components, then
// the y components):
//
//   displacement  d = x_n+1 - x_n   [m]   the structure's motion over the window
//   force         f                 [N]   the fluid's window-averaged force on each particle
//
// Displacements, not end positions: the window's motion is what the iterations change, and a
// relative limit or a block's scale taken on positions (~0.1 m) would not see it (~1e-5 m).
// The fluid drifts each structure particle at the velocity it is given, so the motion of
// iteration 0 (S_n as the solid sent it) is d = v_n dt, and an iterate d is given to the fluid
// as the state x = x_n, v = d / dt: a straight line from x_n to x_n + d.
#include <span>
#include <string>
#include <vector>

#include "InterfaceData.hpp"
#include "acceleration/BlockLayout.hpp"

namespace sphdem::coupling {

class WindowInterface {
 public:
  WindowInterface(InterfaceState start, double windowSize);

  const InterfaceState& start() const { return start_; }
  /// Interface particles N (the vectors have 2N values).
  std::size_t particles() const { return start_.size(); }
  /// [displacement (2N)]; [displacement (2N), force (2N)].
  acceleration::BlockLayout displacementLayout() const;
  acceleration::BlockLayout displacementAndForceLayout() const;

  /// The motion S_n gives the fluid: v_n dt.
  void startDisplacement(std::span<double> d) const;
  /// The motion of the solid's end state over the window: x_end - x_n. Throws CouplingError,
  /// naming `from`, if its ids are not S_n's in S_n's order.
  void displacementOf(const InterfaceStateView& end, std::span<double> d,
                      const std::string& from) const;
  /// The state given to the fluid for motion `d`: S_n's positions and radii, velocity d / dt.
  const InterfaceState& fluidStateFor(std::span<const double> d);

  /// The forces as a vector (fx, then fy).
  static void forceVector(const InterfaceForcesView& forces, std::span<double> f);
  /// The forces of vector `f` for S_n's ids (the reactions left 0: the coupler's own).
  const InterfaceForces& forcesFor(std::span<const double> f);
  /// `previous` (forces of another window) for S_n's ids: by id, 0 for an id it lacks.
  void forcesFrom(const InterfaceForces& previous, std::span<double> f) const;

  /// Throws CouplingError naming the field and id if `again` (the solid's state at the start
  /// of a later iteration) is not S_n bit for bit: the solid did not load its saved state.
  void checkSameStart(const InterfaceStateView& again, std::uint32_t iteration,
                      const std::string& from) const;

 private:
  InterfaceState start_;
  double windowSize_;
  InterfaceState fluidState_;  // the last fluidStateFor()
  InterfaceForces forces_;     // the last forcesFor()
};

}  // namespace sphdem::coupling
