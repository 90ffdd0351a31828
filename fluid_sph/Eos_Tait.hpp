#pragma once
// Tait equation of state for a weakly compressible liquid (Batchelor 1967; Monaghan 1994),
// paper Eq. (44):   P = B [ (ρ/ρ0)^γ − 1 ],
// with the speed of sound at ρ0 from Eq. (46): c_s² = γ B / ρ0, and B from Eq. (47) taking
// c_s = 10 v_max (so the density fluctuation |ρ−ρ0|/ρ0 ≈ M² ≈ 1 %, Eq. 45):
//   B = 100 ρ0 v_max² / γ.
// Inverted for the hydrostatic start (§3.8.2): ρ = ρ0 (1 + P/B)^(1/γ).
#include <cmath>

namespace sphdem::fluid {

class Eos_Tait {
 public:
  /// ρ0 [kg/m^3], sound speed at ρ0 c_s [m/s], exponent γ.
  Eos_Tait(double rho0, double soundSpeed, double gamma = 7.0)
      : rho0_(rho0), invRho0_(1.0 / rho0), gamma_(gamma), c_(soundSpeed),
        b_(rho0 * soundSpeed * soundSpeed / gamma) {}

  /// Eq. (47): the sound speed for a reference velocity v_max and factor c_s/v_max (10).
  static double soundSpeedFor(double vMax, double factor) { return factor * vMax; }

  /// Eq. (44).
  double pressure(double rho) const {
    const double s = rho * invRho0_;
    if (gamma_ == 7.0) {
      const double s2 = s * s, s4 = s2 * s2;
      return b_ * (s4 * s2 * s - 1.0);
    }
    return b_ * (std::pow(s, gamma_) - 1.0);
  }
  /// Eq. (44) inverted.
  double density(double p) const { return rho0_ * std::pow(1.0 + p / b_, 1.0 / gamma_); }

  double referenceDensity() const { return rho0_; }
  double soundSpeed() const { return c_; }
  double gamma() const { return gamma_; }
  /// B [Pa].
  double pressureConstant() const { return b_; }

 private:
  double rho0_, invRho0_, gamma_, c_, b_;
};

}  // namespace sphdem::fluid
