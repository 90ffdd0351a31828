#pragma once
// Anti-clump (artificial pressure) term after Monaghan (2000), paper Eqs. (51)–(52):
//   R_ij = (v_max² / c_s²) |P_i/ρ_i² + P_j/ρ_j²| (W_ij / W(Δp))^n,   n = 4,
// added to the pressure term of the momentum equation, so it is always repulsive and only
// matters at the close range where particles would clump (W_ij > W(Δp)). The prefactor is the
// Mach number squared of the EOS (1/10² for c_s = 10 v_max).
#include <cmath>

namespace sphdem::fluid {

struct AntiClump_Monaghan2000 {
  double epsilon = 0.0;      // v_max²/c_s²; 0 switches the term off
  double invWDeltaP = 0.0;   // 1 / W(Δp)
  int exponent = 4;

  AntiClump_Monaghan2000() = default;
  AntiClump_Monaghan2000(double eps, double wAtSpacing, int n)
      : epsilon(eps), invWDeltaP(1.0 / wAtSpacing), exponent(n) {}

  /// R_ij for the pressure sum pTerm = P_i/ρ_i² + P_j/ρ_j² and the kernel value w = W_ij.
  double term(double pTerm, double w) const {
    if (epsilon == 0.0) return 0.0;
    const double f = w * invWDeltaP;
    double fn = 1.0;
    for (int k = 0; k < exponent; ++k) fn *= f;
    return epsilon * std::fabs(pTerm) * fn;
  }
  /// term() for exponent 4 (the default), unrolled with the same products in the same order,
  /// so the neighbour loop vectorises; epsilon must be > 0.
  double term4(double pTerm, double w) const {
    const double f = w * invWDeltaP;
    return epsilon * std::fabs(pTerm) * (f * f * f * f);
  }
};

}  // namespace sphdem::fluid
