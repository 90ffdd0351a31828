#pragma once
// What fluid_sph writes into fluid.h5: the declared blocks and fields (with units, meanings and
// the codes of `kind`), and the frame writer that fills them. `fluid_sph --output-reference`
// prints the same declarations.
//
// Three particle blocks, each in id order (the solver reorders its arrays for locality; the
// output does not, so a block's ids, kinds and the walls are written once and linked after):
//   fluid      Kind::Fluid
//   walls      Kind::Boundary (fixed wall particles)
//   structure  Kind::Structure (the solid's interface particles, set each coupling window)
#include <string>

#include "common/output/FrameWriter.hpp"
#include "common/output/OutputSpec.hpp"

namespace sphdem::fluid {

class FluidSolver;

/// The declaration of fluid.h5.
output::OutputSpec fluidOutputSpec();

/// Writes the solver's current state as one frame at `time` (the solver's own time, or in a
/// coupled run the coupling window's start time, which the solid writes too).
void writeFrame(output::FrameWriter& w, const FluidSolver& s, double time);
/// The same at the solver's time.
void writeFrame(output::FrameWriter& w, const FluidSolver& s);

/// The Markdown reference of fluid.h5 (`fluid_sph --output-reference`).
std::string outputReference();

}  // namespace sphdem::fluid
