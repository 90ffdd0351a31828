#include "fluid_sph/KernelRegistry.hpp"

#include "common/Error.hpp"

namespace sphdem::fluid {

const std::vector<std::string>& kernelNames() {
  static const std::vector<std::string> names{"wendland", "cubic_spline"};
  return names;
}

AnyKernel makeKernel(const std::string& name, double h) {
  if (name == "wendland") return Kernel_Wendland(h);
  if (name == "cubic_spline") return Kernel_CubicSpline(h);
  std::string valid;
  for (const auto& n : kernelNames()) valid += (valid.empty() ? "\"" : ", \"") + n + "\"";
  throw ConfigError("unknown kernel \"" + name + "\"; valid kernels: " + valid);
}

const Kernel& asKernel(const AnyKernel& k) {
  return std::visit([](const auto& kernel) -> const Kernel& { return kernel; }, k);
}

}  // namespace sphdem::fluid
