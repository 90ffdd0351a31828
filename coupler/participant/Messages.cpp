#include "Messages.hpp"

namespace sphdem::coupling {
namespace {

template <class T, class Repeated>
void copyIn(const std::vector<T>& v, Repeated* r) {
  r->Clear();
  r->Add(v.begin(), v.end());
}
template <class T>
std::span<const T> span(const google::protobuf::RepeatedField<T>& r) {
  return {r.data(), static_cast<std::size_t>(r.size())};
}
template <class T, class Repeated>
void copyOut(const Repeated& r, std::vector<T>& v) {
  v.assign(r.begin(), r.end());
}

}  // namespace

void toMessage(const InterfaceState& s, v1::InterfaceState& m) {
  m.set_window(s.window);
  m.set_time(s.time);
  copyIn(s.ids, m.mutable_ids());
  copyIn(s.x, m.mutable_x());
  copyIn(s.y, m.mutable_y());
  copyIn(s.vx, m.mutable_vx());
  copyIn(s.vy, m.mutable_vy());
  copyIn(s.radius, m.mutable_radius());
  m.set_final_window(s.finalWindow);
  m.set_iteration(s.iteration);
  m.set_window_end(s.windowEnd);
}

void fromMessage(const v1::InterfaceState& m, InterfaceState& s) {
  s.window = m.window();
  s.time = m.time();
  copyOut(m.ids(), s.ids);
  copyOut(m.x(), s.x);
  copyOut(m.y(), s.y);
  copyOut(m.vx(), s.vx);
  copyOut(m.vy(), s.vy);
  copyOut(m.radius(), s.radius);
  s.finalWindow = m.final_window();
  s.iteration = m.iteration();
  s.windowEnd = m.window_end();
}

void toMessage(const InterfaceForces& f, v1::InterfaceForces& m) {
  m.set_window(f.window);
  m.set_time(f.time);
  copyIn(f.ids, m.mutable_ids());
  copyIn(f.fx, m.mutable_fx());
  copyIn(f.fy, m.mutable_fy());
  m.set_reaction_x(f.reactionX);
  m.set_reaction_y(f.reactionY);
  m.set_final_window(f.finalWindow);
  m.set_iteration(f.iteration);
}

void fromMessage(const v1::InterfaceForces& m, InterfaceForces& f) {
  f.window = m.window();
  f.time = m.time();
  copyOut(m.ids(), f.ids);
  copyOut(m.fx(), f.fx);
  copyOut(m.fy(), f.fy);
  f.reactionX = m.reaction_x();
  f.reactionY = m.reaction_y();
  f.finalWindow = m.final_window();
  f.iteration = m.iteration();
}

InterfaceStateView view(const v1::InterfaceState& m) {
  return {m.time(), span(m.ids()), span(m.x()), span(m.y()), span(m.vx()), span(m.vy()),
          span(m.radius())};
}

InterfaceForcesView view(const v1::InterfaceForces& m) {
  return {m.window(), m.time(), span(m.ids()), span(m.fx()), span(m.fy()), m.reaction_x(),
          m.reaction_y()};
}

namespace {
// The scalars both bodies have, under the same names.
template <class Body>
BulkScalars commonScalars(const Body& m) {
  BulkScalars s;
  s.window = m.window();
  s.time = m.time();
  s.finalWindow = m.final_window();
  s.computeSeconds = m.compute_s();
  s.waitSeconds = m.wait_s();
  s.iteration = m.iteration();
  return s;
}
}  // namespace

BulkScalars scalarsOf(const v1::InterfaceState& m) {
  BulkScalars s = commonScalars(m);
  s.windowEnd = m.window_end();
  return s;
}

BulkScalars scalarsOf(const v1::InterfaceForces& m) {
  BulkScalars s = commonScalars(m);
  s.reactionX = m.reaction_x();
  s.reactionY = m.reaction_y();
  return s;
}

}  // namespace sphdem::coupling
