// Tait EOS (paper Eqs. 44, 46, 47).
#include <gtest/gtest.h>

#include <cmath>

#include "fluid_sph/Eos_Tait.hpp"

using sphdem::fluid::Eos_Tait;

TEST(EosTait, RoundTripAndReference) {
  const double vMax = std::sqrt(2 * 9.81 * 0.292);
  const Eos_Tait eos(1000.0, Eos_Tait::soundSpeedFor(vMax, 10.0), 7.0);
  EXPECT_EQ(eos.pressure(1000.0), 0.0);
  // Eq. (47): B = 100 ρ0 v_max² / γ; Eq. (46): c_s² = γ B / ρ0.
  EXPECT_NEAR(eos.pressureConstant(), 100 * 1000 * vMax * vMax / 7, 1e-9 * eos.pressureConstant());
  EXPECT_NEAR(7 * eos.pressureConstant() / 1000, eos.soundSpeed() * eos.soundSpeed(), 1e-9);
  for (double p : {-2000.0, -10.0, 0.0, 1.0, 2864.5, 1e5}) {
    const double rho = eos.density(p);
    // pow and its inverse: a few ulps of relative error, amplified by γ in P = B (s^γ − 1);
    // 1e-9 of B is far below any physical pressure of interest and far above round-off.
    EXPECT_NEAR(eos.pressure(rho), p, 1e-9 * eos.pressureConstant()) << p;
  }
  // The fast γ = 7 path agrees with the general one.
  const Eos_Tait general(1000.0, eos.soundSpeed(), 7.000000000001);
  EXPECT_NEAR(eos.pressure(1003.0), general.pressure(1003.0), 1e-6 * eos.pressure(1003.0));
  // Monotone: compression raises the pressure.
  EXPECT_GT(eos.pressure(1001.0), eos.pressure(1000.5));
}
