#include "schemes/SchemeRegistry.hpp"

#include "Protocol.hpp"
#include "schemes/ParallelExplicit.hpp"
#include "schemes/SerialExplicit.hpp"

namespace sphdem::coupling {

const std::vector<std::string>& schemeNames() {
  static const std::vector<std::string> names{"serial_explicit", "parallel_explicit"};
  return names;
}

std::unique_ptr<CouplingScheme> makeScheme(const std::string& name, SchemeContext context) {
  if (name == "serial_explicit") return std::make_unique<SerialExplicit>(context);
  if (name == "parallel_explicit") return std::make_unique<ParallelExplicit>(context);
  std::string valid;
  for (const auto& n : schemeNames()) valid += (valid.empty() ? "\"" : ", \"") + n + "\"";
  throw CouplingError("coupler: unknown coupling scheme \"" + name + "\"; valid: " + valid);
}

}  // namespace sphdem::coupling
