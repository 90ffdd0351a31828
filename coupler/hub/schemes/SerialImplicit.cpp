#include "schemes/SerialImplicit.hpp"

#include "HubLink.hpp"
#include "WindowRecord.hpp"
#include "schemes/ImplicitExchange.hpp"
#include "schemes/WindowInterface.hpp"

namespace sphdem::coupling {

SerialImplicit::SerialImplicit(SchemeContext context, const ImplicitOptions& options)
    : ctx_(context), control_(options) {}

void SerialImplicit::runWindow(std::uint64_t n) {
  HubLink& link = ctx_.link;
  ImplicitExchange exchange(ctx_);
  const HubStopwatch busy(link);
  WindowRecord w;
  w.window = n;
  w.time = ctx_.clock.time(n);
  Received in = exchange.receiveWindowStart(n, w);
  WindowInterface iface(in.toState(), ctx_.clock.windowSize);
  const std::size_t m = 2 * iface.particles();
  const auto accelerated = iface.displacementLayout();
  const auto measured = iface.displacementAndForceLayout();
  control_.beginWindow(accelerated, iface.start().ids == lastIds_);
  // input = [d_k, F_k-1], output = [d~_k, F_k]: the measure's vectors; the acceleration's
  // are their first halves, the displacement.
  std::vector<double> input(2 * m, 0.0), output(2 * m, 0.0), next(m);
  std::span<double> d(input.data(), m), dEnd(output.data(), m);
  std::span<double> fLast(input.data() + m, m), f(output.data() + m, m);
  iface.startDisplacement(d);
  if (accepted_) iface.forcesFrom(*accepted_, fLast);
  // Iteration 0 gives the fluid S_n as it came (the explicit window).
  if (!link.relay(in, Role::Fluid, RelayStamp{ctx_.clock.isLast(n)}))
    failValues(view(iface.start()), link.label(Role::Solid));
  for (std::uint32_t k = 0;; ++k) {
    if (k > 0) {
      exchange.receiveStartAgain(iface, n, k, w);
      exchange.sendFluidState(iface, d, k);
    }
    ImplicitExchange::Answers a = exchange.receiveAnswers(n, k, true, false);
    exchange.checkForces(a.forces, iface, k, w);
    WindowInterface::forceVector(a.forces.forcesView(), f);
    InterfaceForces forces;
    if (!a.forces.copyTo(forces)) failValues(a.forces.forcesView(), link.label(Role::Fluid));
    if (!link.relay(a.forces, Role::Solid, RelayStamp{ctx_.clock.isLast(n)}))
      failValues(view(forces), link.label(Role::Fluid));
    a = exchange.receiveAnswers(n, k, false, true);
    exchange.takeEnd(a.end, iface, k, dEnd, w);
    const Judgement j = control_.judge(n, w.time, k, measured, input, output);
    if (j.accept) {
      control_.endWindow(d, dEnd);
      exchange.accept(n, k, j.displacementResidual, j.forceResidual, busy.seconds(), w, iface,
                      forces);
      accepted_ = std::move(forces);
      lastIds_ = iface.start().ids;
      return;
    }
    control_.next(d, dEnd, next);
    std::copy(next.begin(), next.end(), d.begin());
    std::copy(f.begin(), f.end(), fLast.begin());
    exchange.sendVerdict(n, k, false);
  }
}

}  // namespace sphdem::coupling
