#pragma once
// Parallel implicit: both sides compute each iteration of window n at once, the fluid on the
// iterate's motion d_k, the solid on the iterate's forces f_k; the acceleration works on the
// whole vector [d, f] (blocks scaled one by one: BlockScaling). Iteration k:
//
//   k = 0: solid --S_n--> hub --S_n (as it came)--> fluid        d_0 = v_n dt
//                         hub --f_0--> solid                     f_0 = F of window n-1
//   k > 0: solid --S_n again--> hub --(x_n, d_k/dt)--> fluid
//                               hub --f_k--> solid
//          fluid --F_k-->  hub  <--E_k (state at t_n+1)-- solid  (either order)
//          hub: converged on |E_k - x_n - d_k| and |F_k - f_k|?  --IterationVerdict--> both;
//               not: [d, f]_k+1 = acceleration([d_k, f_k], [E_k - x_n, F_k])
//
// The first window (0, or the first after a restart) has no F of the window before: its
// iteration 0 is serial (the solid waits for F_0, so f_0 = F_0), as parallel explicit's is;
// iteration 0 of any window is parallel explicit's window.
#include <optional>

#include "InterfaceData.hpp"
#include "schemes/CouplingScheme.hpp"
#include "schemes/ImplicitOptions.hpp"
#include "schemes/IterationControl.hpp"

namespace sphdem::coupling {

class ParallelImplicit final : public CouplingScheme {
 public:
  ParallelImplicit(SchemeContext context, const ImplicitOptions& options);
  std::string_view name() const override { return "parallel_implicit"; }
  void runWindow(std::uint64_t n) override;

 private:
  SchemeContext ctx_;
  IterationControl control_;
  std::optional<InterfaceForces> accepted_;  // the fluid's forces of the last accepted window
  std::vector<std::int64_t> lastIds_;
};

}  // namespace sphdem::coupling
