// The participant's lifecycle checks and message validation, and its deadline when no coupler
// answers.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "InterfaceData.hpp"
#include "Participant.hpp"

using namespace sphdem::coupling;

TEST(Participant, NoCouplerIsADeadlineNotAHang) {
  ParticipantOptions o;
  o.name = "lonely";
  o.role = Role::Solid;
  o.endpoint = "ipc:///tmp/sphdem_no_coupler_here.ipc";
  o.connectTimeoutSeconds = 0.3;
  Participant p(o);
  auto t0 = std::chrono::steady_clock::now();
  try {
    p.initialize();
    FAIL() << "initialize() returned without a coupler";
  } catch (const PeerError& e) {
    EXPECT_NE(std::string(e.what()).find("no Welcome from the coupler"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("dead or hung"), std::string::npos);
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
}

TEST(Participant, LifecycleMisuseIsNamed) {
  ParticipantOptions o;
  o.name = "solid_x";
  o.role = Role::Solid;
  Participant p(o);
  try {
    p.readForces();
    FAIL();
  } catch (const CouplingError& e) {
    EXPECT_NE(std::string(e.what()).find("readForces() called before initialize()"),
              std::string::npos)
        << e.what();
  }
  try {
    p.readState();
    FAIL();
  } catch (const CouplingError& e) {
    EXPECT_NE(std::string(e.what()).find("readState() is the fluid's call"), std::string::npos);
  }
}

TEST(InterfaceValidation, RefusesBadArrays) {
  InterfaceState s;
  s.ids = {1, 2};
  s.x = {0, 0};
  s.y = {0, 0};
  s.vx = {0, NAN};
  s.vy = {0, 0};
  s.radius = {1, 1};
  try {
    validate(s, "solid");
    FAIL();
  } catch (const CouplingError& e) {
    EXPECT_NE(std::string(e.what()).find("field 'vx' of particle id 2 (index 1) is nan"),
              std::string::npos)
        << e.what();
  }
  s.vx = {0, 0};
  s.ids = {5, 5};
  try {
    validate(s, "solid");
    FAIL();
  } catch (const CouplingError& e) {
    EXPECT_NE(std::string(e.what()).find("particle id 5 appears more than once"),
              std::string::npos);
  }
  s.ids = {1, 2};
  s.y = {0};
  try {
    validate(s, "solid");
    FAIL();
  } catch (const CouplingError& e) {
    EXPECT_NE(std::string(e.what()).find("field 'y' has 1 values but 'ids' has 2"),
              std::string::npos);
  }
}
