// Prints hashLine() of every buildComparisonVariants() case on 1 and 2 threads
// (CoupledFluidCase.hpp). Linked with the portable build of the solver (fluid_sph_portable_core)
// for PortableBuildTest, which compares these lines with those of the default build.
#include <cstdio>

#include "CoupledFluidCase.hpp"

int main() {
  using namespace sphdem::fluid::test;
  for (const CaseVariant& v : buildComparisonVariants())
    for (int threads : {1, 2})
      std::printf("%s\n", hashLine(v, threads, runCoupledCase(v, threads)).c_str());
  return 0;
}
