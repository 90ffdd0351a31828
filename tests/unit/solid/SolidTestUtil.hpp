#pragma once
// Small configurations shared by the solid tests (Table 1 material unless changed).
#include "solid_dem/config/SolidConfig.hpp"

namespace sphdem::solid::test {

constexpr double kR = 5e-4;  // particle radius [m]

inline SolidConfig aluminium() {
  SolidConfig c;
  c.density = 2800;
  c.youngsModulus = 70e9;
  c.poissonRatio = 0.33;
  c.tensileStrength = 310e6;
  return c;
}

/// Two touching discs at (r, r) and (3r, r): one bond if `bonded`.
inline SolidConfig twoDiscs(bool bonded = true) {
  SolidConfig c = aluminium();
  BodyConfig b;
  b.size = {4 * kR, 2 * kR};
  b.radius = kR;
  b.bonded = bonded;
  c.bodies.push_back(b);
  return c;
}

inline BoundaryConfig clampNearest(double x, double y) {
  BoundaryConfig b;
  b.name = "clamp";
  b.kind = "clamp";
  b.region = "nearest";
  b.point = {x, y};
  return b;
}

inline BoundaryConfig velocityNearest(double x, double y, double vx, double vy) {
  BoundaryConfig b;
  b.name = "driver";
  b.kind = "velocity";
  b.region = "nearest";
  b.point = {x, y};
  b.velocity = {vx, vy};
  b.fixRotation = true;
  return b;
}

}  // namespace sphdem::solid::test
