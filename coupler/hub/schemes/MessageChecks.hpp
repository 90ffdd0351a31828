#pragma once
// The hub's checks of a state or forces message, inside the frame it came in (a frame read
// in place has its values checked later, as it is relayed or copied): the window, the shape,
// and the values of one that protobuf parsed. Every scheme checks every message with these.
#include <cstdint>
#include <span>
#include <string>

#include "Channel.hpp"
#include "schemes/CouplingScheme.hpp"

namespace sphdem::coupling {

/// An InterfaceState of window `n` from `from` ("solid (solid_dem)"), its time t_n (t_n+1 for a
/// state at the window's end) on `clock`. Throws CouplingError.
void checkStateMessage(const Received& in, std::uint64_t n, const std::string& from,
                       const WindowClock& clock);
/// An InterfaceForces of window `n` from `from`, for the ids `ids` in their order, at t_n.
void checkForcesMessage(const Received& out, std::uint64_t n, std::span<const std::int64_t> ids,
                        const std::string& from, const WindowClock& clock);

}  // namespace sphdem::coupling
