#pragma once
// Serial implicit: the serial explicit window, iterated until it converges. Iteration k of
// window n:
//
//   k = 0: solid --S_n--> hub --S_n (as it came)--> fluid      fluid steps on S_n's motion v_n dt
//   k > 0: solid --S_n again--> hub --(x_n, d_k/dt)--> fluid   fluid steps on the iterate d_k
//          fluid --F_k--> hub --F_k--> solid                   solid steps on F_k
//          solid --E_k (state at t_n+1)--> hub
//          hub: d~_k = E_k - x_n; converged on |d~_k - d_k| and |F_k - F_k-1|?
//          hub --IterationVerdict(accepted or not)--> both; not: d_k+1 = acceleration(d_k, d~_k)
//
// (F_-1: the last window's accepted forces.) Iteration 0 is the explicit window, message for
// message, so a window that converges at once is bit for bit serial explicit's. Only the
// displacement is accelerated: it is what the fluid is given; the solid gets the fluid's F_k
// as it came. The end velocities are not in the vector: the fluid's motion in an iteration is
// the straight line x_n -> x_n + d, which does not read them.
#include <optional>

#include "InterfaceData.hpp"
#include "schemes/CouplingScheme.hpp"
#include "schemes/ImplicitOptions.hpp"
#include "schemes/IterationControl.hpp"

namespace sphdem::coupling {

class SerialImplicit final : public CouplingScheme {
 public:
  SerialImplicit(SchemeContext context, const ImplicitOptions& options);
  std::string_view name() const override { return "serial_implicit"; }
  void runWindow(std::uint64_t n) override;

 private:
  SchemeContext ctx_;
  IterationControl control_;
  std::optional<InterfaceForces> accepted_;  // the last window's accepted forces
  std::vector<std::int64_t> lastIds_;        // the last window's interface ids
};

}  // namespace sphdem::coupling
