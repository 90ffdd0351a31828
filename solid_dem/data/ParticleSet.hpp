#pragma once
// Struct-of-arrays state of the DEM discs (2D, unit or configured thickness). Data only: the
// models and the step live elsewhere. Positions are kept as a reference position plus a
// displacement (x = x0 + u) so that bond extensions, which are 1e-7 of the spacing at small
// loads, are computed from displacement differences without cancellation against |x| ~ 0.2 m.
#include <cstdint>
#include <vector>

namespace sphdem::solid {

/// Bit flags of a particle's kinematic constraint.
enum ParticleFlag : std::uint8_t {
  kFree = 0,
  kClamped = 1,        ///< translation and rotation fixed (velocity zero)
  kPrescribedVx = 2,   ///< x velocity prescribed (presVx)
  kPrescribedVy = 4,   ///< y velocity prescribed (presVy)
  kFixedRotation = 8   ///< spin held at zero
};

struct ParticleSet {
  std::vector<std::int64_t> id;  ///< stable id (creation index)
  std::vector<std::int32_t> body;  ///< index of the [[solid.bodies]] entry it was made from
  std::vector<double> x0, y0;      ///< reference position [m]
  std::vector<double> ux, uy;      ///< displacement from the reference [m]
  std::vector<double> uxLo, uyLo;  ///< round-off carried by the compensated update of ux, uy
  std::vector<double> vx, vy;      ///< velocity at t - dt/2 (leapfrog) [m/s]
  std::vector<double> omega;       ///< angular velocity at t - dt/2 [rad/s]
  std::vector<double> theta;       ///< rotation [rad]
  std::vector<double> fx, fy;      ///< unbalanced force at t (contacts + bonds + loads) [N]
  std::vector<double> torque;      ///< unbalanced moment at t [N m]
  std::vector<double> extFx, extFy;  ///< external force held over a coupling window [N]
  std::vector<double> loadFx, loadFy;  ///< applied force of boundary conditions at t [N]
  std::vector<double> radius;      ///< [m]
  std::vector<double> mass, invMass;      ///< [kg], 1/kg (0 for constrained particles)
  std::vector<double> inertia, invInertia;  ///< [kg m^2]
  std::vector<std::uint8_t> flags;  ///< ParticleFlag bits
  std::vector<double> presVx, presVy;  ///< prescribed velocity (kPrescribedVx/Vy) [m/s]

  std::size_t size() const { return id.size(); }
  double x(std::size_t i) const { return x0[i] + ux[i]; }
  double y(std::size_t i) const { return y0[i] + uy[i]; }

  /// Appends a particle at rest; the mass and inertia are set by the caller.
  void add(double px, double py, double r, std::int32_t bodyIndex) {
    id.push_back(static_cast<std::int64_t>(id.size()));
    body.push_back(bodyIndex);
    x0.push_back(px);
    y0.push_back(py);
    for (auto* v : {&ux, &uy, &uxLo, &uyLo, &vx, &vy, &omega, &theta, &fx, &fy, &torque, &extFx, &extFy,
                    &loadFx, &loadFy, &mass, &invMass, &inertia, &invInertia, &presVx, &presVy})
      v->push_back(0.0);
    radius.push_back(r);
    flags.push_back(kFree);
  }
};

}  // namespace sphdem::solid
