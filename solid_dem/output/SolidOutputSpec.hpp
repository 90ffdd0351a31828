#pragma once
// What solid_dem writes into solid.h5: two blocks, the discs ("particles") and the parallel
// bonds between them ("bonds", line cells), each field with its unit, meaning and codes (flags,
// bond_state, bond_mode from the solver's own enums). SolidWriter fills them;
// `solid_dem --output-reference` prints them. A new field is declared here, beside the others.
#include <string>

#include "common/output/OutputSpec.hpp"

namespace sphdem::solid {

/// The declaration of solid.h5.
output::OutputSpec solidOutputSpec();

/// The Markdown reference of solid.h5 (`solid_dem --output-reference`).
std::string outputReference();

}  // namespace sphdem::solid
