// The default build compiles the neighbour lists and the pair loops twice (GCC target_clones,
// SPHDEM_FLUID_CLONES) and runs the AVX2 copies on a CPU that has AVX2, so the portable code
// (the "default" clones, the scalar list test) never runs on such a machine. The header
// claims both give the same bits (no FMA, no reassociation: -ffp-contract=off, no
// -ffast-math). This test runs the coupled case of CoupledFluidCase.hpp in this process (the
// default build: AVX2 clones here if the CPU has AVX2) and in fluid_case_hash_portable, the
// same cases linked with fluid_sph_portable_core (the same sources compiled for the x86-64
// baseline without clones: the code a CPU without AVX2 runs, scalar list test included), and
// compares the hashes of the final state and of every window's structure forces.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "CoupledFluidCase.hpp"

using namespace sphdem::fluid::test;

namespace {
std::vector<std::string> linesOf(const std::string& command) {
  std::vector<std::string> lines;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return lines;
  char buf[512];
  while (std::fgets(buf, sizeof buf, pipe)) {
    std::string line(buf);
    if (!line.empty() && line.back() == '\n') line.pop_back();
    lines.push_back(line);
  }
  EXPECT_EQ(pclose(pipe), 0) << command;
  return lines;
}
}  // namespace

TEST(PortableBuild, GivesTheBitsOfTheDefaultBuild) {
  std::vector<std::string> here;
  for (const auto& [v, threads] : buildComparisonRuns())
    here.push_back(hashLine(v, threads, runCoupledCase(v, threads)));
  const std::vector<std::string> portable = linesOf(SPHDEM_PORTABLE_CASE_HASH);
  ASSERT_EQ(portable.size(), here.size()) << SPHDEM_PORTABLE_CASE_HASH;
  for (std::size_t k = 0; k < here.size(); ++k)
    EXPECT_EQ(portable[k], here[k]) << "portable build (first) against the default build";
}
