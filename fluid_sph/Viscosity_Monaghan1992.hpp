#pragma once
// Artificial viscosity of Monaghan (1992), paper Eq. (49) with β = 0, as an option beside the
// laminar term (the paper uses Eq. 50 only; α = 0 reproduces that). Per unit m_j:
//   a_ij / m_j = −Π_ij ∇_i W_ij,   Π_ij = −α c_s μ_ij / ρ̄_ij  if v_ij · r_ij < 0, else 0,
//   μ_ij = h v_ij · r_ij / (r_ij² + 0.01 h²),  ρ̄_ij = (ρ_i + ρ_j)/2.
// Symmetric in (i, j), so pair forces stay equal and opposite. It damps the acoustic noise that
// the weakly compressible model carries (the physical viscosity of water is too small to).
namespace sphdem::fluid {

struct Viscosity_Monaghan1992 {
  double alphaCh = 0.0;  // α c_s h [m²/s]; 0 switches the term off
  double eta2 = 0.0;     // 0.01 h²

  Viscosity_Monaghan1992() = default;
  Viscosity_Monaghan1992(double alpha, double soundSpeed, double h)
      : alphaCh(alpha * soundSpeed * h), eta2(0.01 * h * h) {}

  /// Π_ij for v_ij · r_ij = vr and r_ij² = r2.
  double pi(double rhoI, double rhoJ, double vr, double r2) const {
    const double v = -alphaCh * vr / (r2 + eta2) * 2.0 / (rhoI + rhoJ);
    return vr < 0.0 ? v : 0.0;
  }
};

}  // namespace sphdem::fluid
