#pragma once
// The one place that lists the coupling schemes and makes one by its [coupling] scheme name.
#include <memory>
#include <string>
#include <vector>

#include "schemes/CouplingScheme.hpp"

namespace sphdem::coupling {

/// Valid scheme names, in registry order.
const std::vector<std::string>& schemeNames();

/// The scheme `name`. Throws CouplingError naming the valid ones for an unknown name.
std::unique_ptr<CouplingScheme> makeScheme(const std::string& name, SchemeContext context);

}  // namespace sphdem::coupling
