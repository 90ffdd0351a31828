#pragma once
// The one place that lists the coupling schemes and makes one by its [coupling] scheme name.
#include <memory>
#include <string>
#include <vector>

#include "schemes/CouplingScheme.hpp"
#include "schemes/ImplicitOptions.hpp"

namespace sphdem::coupling {

/// Valid scheme names, in registry order.
const std::vector<std::string>& schemeNames();

/// Throws CouplingError naming the valid schemes unless `name` is one.
void checkSchemeName(const std::string& name);

/// The schemes that iterate windows: both sides must be able to redo one.
bool schemeIteratesWindows(const std::string& name);

/// The scheme `name` (an implicit one with `implicit`). Throws CouplingError naming the valid
/// ones for an unknown name, ConfigError for implicit options that are not valid.
std::unique_ptr<CouplingScheme> makeScheme(const std::string& name, SchemeContext context,
                                           const ImplicitOptions& implicit);

}  // namespace sphdem::coupling
