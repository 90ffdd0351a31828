#pragma once
// XSPH velocity correction of Monaghan (1989), paper Eq. (53):
//   dr_i/dt = v_i + ε Σ_j m_j (v_j − v_i) / ρ̄_ij W_ij,   ρ̄_ij = (ρ_i + ρ_j)/2,
// summed over fluid neighbours only (walls would act as a drag on the position update).
// The correction moves particles with a locally averaged velocity; it does not change the
// momentum, only the position update.
namespace sphdem::fluid {

struct Xsph_Monaghan1989 {
  double epsilon = 0.5;  // ε; 0 switches the correction off

  /// The weight that multiplies (v_j − v_i) for one neighbour.
  double weight(double mJ, double rhoI, double rhoJ, double w) const {
    return epsilon * mJ * w * 2.0 / (rhoI + rhoJ);
  }
};

}  // namespace sphdem::fluid
