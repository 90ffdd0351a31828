#pragma once
// Serial explicit (the default; DESIGN.md §1): in window n the solid's state at t_n drives the
// fluid over the window, and the fluid's window-averaged forces drive the solid over the same
// window, one side after the other:
//
//   solid --InterfaceState(n)--> hub --> fluid     (fluid steps t_n -> t_n+1)
//   fluid --InterfaceForces(n)--> hub --> solid    (solid steps t_n -> t_n+1)
//
// Each message is checked inside the frame it came in and passed on as that frame, its
// sequence restamped in place (Channel::forward); only an exchange record copies it out.
#include "schemes/CouplingScheme.hpp"
#include "InterfaceData.hpp"

namespace sphdem::coupling {

class SerialExplicit final : public CouplingScheme {
 public:
  explicit SerialExplicit(SchemeContext context) : ctx_(context) {}
  std::string_view name() const override { return "serial_explicit"; }
  void runWindow(std::uint64_t n) override;

 private:
  SchemeContext ctx_;
  InterfaceState state_;  // copies of the window's messages, for a record of every message
  InterfaceForces forces_;
};

}  // namespace sphdem::coupling
