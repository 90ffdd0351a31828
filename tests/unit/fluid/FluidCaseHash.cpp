// Prints hashLine() of every run of buildComparisonRuns() (CoupledFluidCase.hpp). Linked with the
// portable build of the solver (fluid_sph_portable_core) for PortableBuildTest, which compares
// these lines with those of the default build.
#include <cstdio>

#include "CoupledFluidCase.hpp"

int main() {
  using namespace sphdem::fluid::test;
  for (const auto& [v, threads] : buildComparisonRuns())
    std::printf("%s\n", hashLine(v, threads, runCoupledCase(v, threads)).c_str());
  return 0;
}
