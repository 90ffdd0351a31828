// [solid] interface_layers: how deep into a body the coupled fluid sees particles.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "SolidTestUtil.hpp"
#include "solid_dem/solver/Solver.hpp"

using namespace sphdem::solid;
using namespace sphdem::solid::test;

namespace {

/// A vertical gate, 6 discs thick with rows along y, like configs/elastic_gate.toml.
Solver gate(int layers) {
  SolidConfig c = aluminium();
  c.interfaceLayers = layers;
  BodyConfig b;
  b.rowDirection = "y";
  b.radius = kR;
  b.size = {2 * kR + 5 * std::sqrt(3.0) * kR + 1e-9, 40 * kR};  // 6 columns, 20 discs high
  c.bodies.push_back(b);
  return Solver(c, {0, 0});
}

std::set<std::int64_t> idsOf(const InterfaceParticles& v) {
  return {v.ids.begin(), v.ids.end()};
}

}  // namespace

TEST(InterfaceLayers, EachLayerAddsTheBondedNeighboursInward) {
  Solver one = gate(1), two = gate(2), all = gate(100);
  InterfaceParticles v1, v2, vAll;
  one.interfaceParticles(v1);
  two.interfaceParticles(v2);
  all.interfaceParticles(vAll);
  const std::size_t n = one.particles().size();
  // Layer 1 is exactly the particles with fewer than 6 intact bonds.
  std::size_t surface = 0;
  for (std::size_t i = 0; i < n; ++i) surface += one.intactBonds(i) < 6;
  EXPECT_EQ(v1.ids.size(), surface);
  // Layer 2 contains layer 1 and more; enough layers reach every particle of the body.
  const auto s1 = idsOf(v1), s2 = idsOf(v2);
  EXPECT_TRUE(std::includes(s2.begin(), s2.end(), s1.begin(), s1.end()));
  EXPECT_GT(s2.size(), s1.size());
  EXPECT_LT(s2.size(), n);  // 6 columns: two layers from each face leave two columns inside
  EXPECT_EQ(vAll.ids.size(), n);
  // Ids are unique (the coupler refuses duplicates).
  EXPECT_EQ(s2.size(), v2.ids.size());
}
