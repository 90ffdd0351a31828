#include "WindowRecord.hpp"

#include <algorithm>
#include <cmath>

#include "ExchangeRecord.hpp"

namespace sphdem::coupling {

void addForceBalance(WindowRecord& w, const InterfaceForcesView& forces) {
  // Newton's third law: total force on the solid + total force of the solid on the fluid = 0.
  for (std::size_t k = 0; k < forces.fx.size(); ++k) {
    w.forceX += forces.fx[k];
    w.forceY += forces.fy[k];
  }
  w.residual = std::hypot(w.forceX + forces.reactionX, w.forceY + forces.reactionY);
  w.interfaceParticles = forces.ids.size();
}

WindowRecorder::WindowRecorder(ExchangeRecord* record,
                               std::function<void(const WindowRecord&)> onWindow,
                               double largestResidual)
    : record_(record), onWindow_(std::move(onWindow)), largestResidual_(largestResidual) {}

bool WindowRecorder::wantsMessages() const { return record_ && record_->recordsMessages(); }

void WindowRecorder::add(const WindowRecord& w, const InterfaceState& state,
                         const InterfaceForces& forces) {
  largestResidual_ = std::max(largestResidual_, w.residual);
  if (record_) record_->append(w, state, forces);
  if (onWindow_) onWindow_(w);
}

void WindowRecorder::flush() {
  if (record_) record_->flush();
}

}  // namespace sphdem::coupling
