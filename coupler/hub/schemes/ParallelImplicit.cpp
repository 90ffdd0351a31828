#include "schemes/ParallelImplicit.hpp"

#include "HubLink.hpp"
#include "WindowRecord.hpp"
#include "schemes/ImplicitExchange.hpp"
#include "schemes/WindowInterface.hpp"

namespace sphdem::coupling {

ParallelImplicit::ParallelImplicit(SchemeContext context, const ImplicitOptions& options)
    : ctx_(context), control_(options) {}

void ParallelImplicit::runWindow(std::uint64_t n) {
  HubLink& link = ctx_.link;
  ImplicitExchange exchange(ctx_);
  const HubStopwatch busy(link);
  WindowRecord w;
  w.window = n;
  w.time = ctx_.clock.time(n);
  Received in = exchange.receiveWindowStart(n, w);
  WindowInterface iface(in.toState(), ctx_.clock.windowSize);
  const std::size_t m = 2 * iface.particles();
  const auto layout = iface.displacementAndForceLayout();  // accelerated and measured
  control_.beginWindow(layout, iface.start().ids == lastIds_);
  // input = [d_k, f_k] (what the sides were given), output = [d~_k, F_k] (their answers).
  std::vector<double> input(2 * m, 0.0), output(2 * m, 0.0), next(2 * m);
  std::span<double> d(input.data(), m), f(input.data() + m, m);
  std::span<double> dEnd(output.data(), m), fOut(output.data() + m, m);
  iface.startDisplacement(d);
  if (!link.relay(in, Role::Fluid, RelayStamp{ctx_.clock.isLast(n)}))
    failValues(view(iface.start()), link.label(Role::Solid));
  InterfaceForces forces;  // the fluid's, of the iteration
  for (std::uint32_t k = 0;; ++k) {
    bool forcesDue = true;
    if (k == 0 && !accepted_) {
      // The first window: its iteration 0 is serial, f_0 = F_0.
      auto a = exchange.receiveAnswers(n, k, true, false);
      exchange.checkForces(a.forces, iface, k, w);
      WindowInterface::forceVector(a.forces.forcesView(), f);
      if (!a.forces.copyTo(forces)) failValues(a.forces.forcesView(), link.label(Role::Fluid));
      std::copy(f.begin(), f.end(), fOut.begin());
      exchange.sendSolidForces(iface, f, k);
      forcesDue = false;
    } else {
      if (k == 0) {
        iface.forcesFrom(*accepted_, f);
      } else {
        exchange.receiveStartAgain(iface, n, k, w);
        exchange.sendFluidState(iface, d, k);
      }
      exchange.sendSolidForces(iface, f, k);
    }
    ImplicitExchange::Answers a = exchange.receiveAnswers(n, k, forcesDue, true);
    if (forcesDue) {
      exchange.checkForces(a.forces, iface, k, w);
      WindowInterface::forceVector(a.forces.forcesView(), fOut);
      if (!a.forces.copyTo(forces)) failValues(a.forces.forcesView(), link.label(Role::Fluid));
    }
    exchange.takeEnd(a.end, iface, k, dEnd, w);
    const Judgement j = control_.judge(n, w.time, k, layout, input, output);
    if (j.accept) {
      control_.endWindow(input, output);
      exchange.accept(n, k, j.displacementResidual, j.forceResidual, busy.seconds(), w, iface,
                      forces);
      accepted_ = std::move(forces);
      lastIds_ = iface.start().ids;
      return;
    }
    control_.next(input, output, next);
    std::copy(next.begin(), next.end(), input.begin());
    exchange.sendVerdict(n, k, false);
  }
}

}  // namespace sphdem::coupling
