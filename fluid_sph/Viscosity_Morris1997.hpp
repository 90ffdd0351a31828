#pragma once
// Laminar viscosity of Morris, Fox & Zhu (1997), paper Eq. (50), as the acceleration of
// particle i due to neighbour j (per unit neighbour mass m_j):
//   a_ij / m_j = (μ_i + μ_j) (r_ij · ∇_i W_ij) / (ρ_i ρ_j (r_ij² + 0.01 h²)) · v_ij,
// with r_ij = x_i − x_j, v_ij = v_i − v_j. Since r_ij · ∇_i W_ij = (dW/dr) r ≤ 0, the term
// damps the relative velocity. The paper writes it as Π_ij inside Eq. (48)/(51) with an extra
// m_j; Morris' form (one m_j) is the one implemented. It is symmetric in (i, j) except for
// v_ij, so the pair forces are equal and opposite.
namespace sphdem::fluid {

struct Viscosity_Morris1997 {
  double mu = 8.9e-4;   // dynamic viscosity μ [Pa s], the same for every particle
  double eta2 = 0.0;    // 0.01 h² [m²], the singularity guard

  Viscosity_Morris1997() = default;
  Viscosity_Morris1997(double dynamicViscosity, double h)
      : mu(dynamicViscosity), eta2(0.01 * h * h) {}

  /// The scalar that multiplies v_ij; gradFactor = (dW/dr)/r, r2 = r_ij².
  double coefficient(double rhoI, double rhoJ, double gradFactor, double r2) const {
    return 2.0 * mu * gradFactor * r2 / (rhoI * rhoJ * (r2 + eta2));
  }
};

}  // namespace sphdem::fluid
