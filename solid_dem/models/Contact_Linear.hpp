#pragma once
// Linear contact between unbonded discs (and disc–wall), paper §2.1 (Cundall & Strack 1979):
//   F = F^n + F^s                                                     (Eq. 1)
//   F^n = K^n U^n,  U^n the overlap                                   (Eq. 2)
//   F^s ← F^s + ΔF^s,  ΔF^s = −K^s ΔU^s,  ΔU^s = V^s Δt              (Eqs. 3–5)
//   |F^s| ≤ μ |F^n|  (slip)                                           (Eq. 6)
// with a dashpot in parallel,
//   F_n^d = 2 β_n √(m K^n) δ̇_n,  F_s^d = 2 β_s √(m K^s) δ̇_s,  m = m_A m_B/(m_A + m_B)  (Eqs. 7–9)
// The total normal force is kept compressive (the dashpot cannot pull); the shear dashpot is
// off while the contact slides (as in PFC) and the total |F^s| never exceeds μ|F^n|.
#include <cmath>

namespace sphdem::solid {

struct Contact_Linear {
  struct Params {
    double kn = 0;     ///< K^n [N/m]
    double ks = 0;     ///< K^s [N/m]
    double friction = 0.5;  ///< μ
    double betaN = 0;  ///< normal critical damping ratio β_n
    double betaS = 0;  ///< shear critical damping ratio β_s
  };

  struct Result {
    double fn;  ///< compressive normal force (≥ 0) on the second body, along −n [N]
    double fs;  ///< shear force on the second body along t [N] (spring + dashpot)
    bool sliding;
  };

  /// `overlap` > 0; `approachRate` = −(v_rel · n) (positive when closing); `shearIncrement` =
  /// V_s Δt; `springShear` is the stored spring part of F^s, updated in place (Eqs. 3–6);
  /// `shearRate` = V_s; `mEff` from Eq. 9 (the disc's mass against a wall).
  static Result evaluate(const Params& p, double overlap, double approachRate,
                         double shearIncrement, double shearRate, double mEff,
                         double& springShear) {
    Result r{};
    const double damperN = 2.0 * p.betaN * std::sqrt(mEff * p.kn) * approachRate;  // Eq. 7
    r.fn = std::max(0.0, p.kn * overlap + damperN);                                // Eq. 2
    springShear -= p.ks * shearIncrement;                                          // Eqs. 3–5
    const double limit = p.friction * r.fn;                                        // Eq. 6
    r.sliding = std::abs(springShear) > limit;
    if (r.sliding) springShear = std::copysign(limit, springShear);
    const double damperS = r.sliding ? 0.0 : -2.0 * p.betaS * std::sqrt(mEff * p.ks) * shearRate;
    r.fs = springShear + damperS;  // Eq. 8
    if (std::abs(r.fs) > limit) r.fs = std::copysign(limit, r.fs);
    return r;
  }
};

}  // namespace sphdem::solid
