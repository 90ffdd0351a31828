#pragma once
// The one place that lists the kernels. A kernel is chosen by name in the case file
// ([fluid] kernel = "wendland"); an unknown name is a ConfigError listing the valid ones.
// The solver holds an AnyKernel and instantiates its neighbour loop once per alternative
// (std::visit), so the inner loop calls the concrete kernel inline.
#include <string>
#include <variant>
#include <vector>

#include "fluid_sph/Kernel_CubicSpline.hpp"
#include "fluid_sph/Kernel_Wendland.hpp"

namespace sphdem::fluid {

using AnyKernel = std::variant<Kernel_Wendland, Kernel_CubicSpline>;

/// Valid kernel names, in registry order (the first is the default).
const std::vector<std::string>& kernelNames();

/// The kernel called `name` with smoothing length h. Throws ConfigError listing kernelNames().
AnyKernel makeKernel(const std::string& name, double h);

/// The generic interface of whichever kernel `k` holds.
const Kernel& asKernel(const AnyKernel& k);

}  // namespace sphdem::fluid
