#pragma once
// Conversion between the plain interface structs and their protobuf messages.
#include "InterfaceData.hpp"
#include "InterfaceWire.hpp"
#include "coupling.pb.h"

namespace sphdem::coupling {

void toMessage(const InterfaceState& s, v1::InterfaceState& m);
void fromMessage(const v1::InterfaceState& m, InterfaceState& s);
void toMessage(const InterfaceForces& f, v1::InterfaceForces& m);
void fromMessage(const v1::InterfaceForces& m, InterfaceForces& f);

/// The arrays of a decoded message in place, to validate it without copying it out.
InterfaceStateView view(const v1::InterfaceState& m);
InterfaceForcesView view(const v1::InterfaceForces& m);

/// The scalar fields of a body (window, time, final_window, timings, reactions).
BulkScalars scalarsOf(const v1::InterfaceState& m);
BulkScalars scalarsOf(const v1::InterfaceForces& m);

}  // namespace sphdem::coupling
