#include "schemes/SchemeRegistry.hpp"

#include <stdexcept>

#include "Protocol.hpp"
#include "schemes/ParallelExplicit.hpp"
#include "schemes/ParallelImplicit.hpp"
#include "schemes/SerialExplicit.hpp"
#include "schemes/SerialImplicit.hpp"

namespace sphdem::coupling {

const std::vector<std::string>& schemeNames() {
  static const std::vector<std::string> names{"serial_explicit", "parallel_explicit",
                                              "serial_implicit", "parallel_implicit"};
  return names;
}

void checkSchemeName(const std::string& name) {
  for (const auto& n : schemeNames())
    if (n == name) return;
  std::string valid;
  for (const auto& n : schemeNames()) valid += (valid.empty() ? "\"" : ", \"") + n + "\"";
  throw CouplingError("coupler: unknown coupling scheme \"" + name + "\"; valid: " + valid);
}

bool schemeIteratesWindows(const std::string& name) {
  return name == "serial_implicit" || name == "parallel_implicit";
}

std::unique_ptr<CouplingScheme> makeScheme(const std::string& name, SchemeContext context,
                                           const ImplicitOptions& implicit) {
  if (name == "serial_explicit") return std::make_unique<SerialExplicit>(context);
  if (name == "parallel_explicit") return std::make_unique<ParallelExplicit>(context);
  if (name == "serial_implicit") return std::make_unique<SerialImplicit>(context, implicit);
  if (name == "parallel_implicit") return std::make_unique<ParallelImplicit>(context, implicit);
  checkSchemeName(name);
  throw std::logic_error("makeScheme: scheme \"" + name + "\" is listed but not made");
}

}  // namespace sphdem::coupling
