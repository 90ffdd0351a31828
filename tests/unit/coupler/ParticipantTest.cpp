// The participant's lifecycle checks and message validation, and its deadline when no coupler
// answers.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <vector>

#include "InterfaceData.hpp"
#include "Participant.hpp"
#include "tests/support/TempDir.hpp"

using namespace sphdem::coupling;

TEST(Participant, NoCouplerIsADeadlineNotAHang) {
  ParticipantOptions o;
  o.name = "lonely";
  o.role = Role::Solid;
  const sphdem::testutil::TempDir tmp("sphdem_no_coupler");  // nothing listens in it
  o.endpoint = "ipc://" + tmp.file("coupler.ipc");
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

// The finite and > 0 tests read the bits of each value (InterfaceData.cpp); every kind of
// double that should fail must fail, with its field and index named, and the edge cases that
// should pass must pass.
TEST(InterfaceValidation, BitTestsAgreeWithTheFloatingPointDefinitions) {
  InterfaceState s;
  s.ids = {1, 2, 3};
  s.x = {0, -0.0, 1e308};
  s.y = {-1e308, 4.9e-324, -4.9e-324};  // the largest and the subnormal ones are finite
  s.vx = {0, 0, 0};
  s.vy = {0, 0, 0};
  s.radius = {4.9e-324, 1, 1e308};  // a positive subnormal is > 0
  EXPECT_NO_THROW(validate(s, "solid"));
  auto messageOf = [&] {
    try {
      validate(s, "solid");
    } catch (const CouplingError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  for (double bad : {HUGE_VAL, -HUGE_VAL, std::nan(""), -std::nan("")}) {
    s.vy = {0, 0, bad};
    EXPECT_NE(messageOf().find("field 'vy' of particle id 3 (index 2)"), std::string::npos)
        << bad;
  }
  s.vy = {0, 0, 0};
  for (double bad : {0.0, -0.0, -4.9e-324, -1.0, -HUGE_VAL}) {
    s.radius = {1, bad, 1};
    EXPECT_NE(messageOf().find("particle id 2"), std::string::npos) << bad;
  }
  s.radius = {1, 1, 1};
  s.ids = {1, 3, 2};  // not increasing but unique: accepted after the sort
  EXPECT_EQ(messageOf(), "");
  s.ids = {3, 1, 3};
  EXPECT_NE(messageOf().find("particle id 3 appears more than once"), std::string::npos);
}

// The sides and the coupler check the values while they copy them (copyChecked, in 4 KiB
// chunks): its answer must be validateValues()' for a bad value anywhere, at either edge of a
// chunk or in the short last one, and the copy must be exact whatever the answer.
TEST(InterfaceValidation, CheckedCopyAgreesWithValidateValues) {
  const std::size_t n = 1300;  // two full chunks of 512 and a short one
  InterfaceState s;
  s.ids.resize(n);
  for (std::size_t k = 0; k < n; ++k) s.ids[k] = static_cast<std::int64_t>(3 * k + 1);
  s.x.assign(n, 0.25);
  s.y.assign(n, -0.0);
  s.vx.assign(n, 4.9e-324);
  s.vy.assign(n, -1e308);
  s.radius.assign(n, 1e-3);
  auto valuesValid = [&] {
    try {
      validateValues(view(s), "solid");
    } catch (const CouplingError&) {
      return false;
    }
    return true;
  };
  InterfaceState out;
  ASSERT_TRUE(copyArraysChecked(view(s), out));
  ASSERT_TRUE(valuesValid());
  for (std::size_t at : {std::size_t{0}, std::size_t{511}, std::size_t{512}, std::size_t{1023},
                         std::size_t{1024}, n - 1}) {
    for (double bad : {std::nan(""), HUGE_VAL, -HUGE_VAL}) {
      s.vx[at] = bad;
      EXPECT_FALSE(copyArraysChecked(view(s), out)) << at << " " << bad;
      EXPECT_FALSE(valuesValid());
      EXPECT_EQ(std::memcmp(out.vx.data(), s.vx.data(), 8 * n), 0);  // copied all the same
      s.vx[at] = 4.9e-324;
    }
    for (double bad : {0.0, -0.0, -1.0, HUGE_VAL}) {  // a radius must also be > 0
      s.radius[at] = bad;
      EXPECT_FALSE(copyArraysChecked(view(s), out)) << at << " " << bad;
      EXPECT_FALSE(valuesValid());
      s.radius[at] = 1e-3;
    }
  }
  EXPECT_TRUE(copyArraysChecked(view(s), out));
  EXPECT_EQ(out.ids, s.ids);
  EXPECT_EQ(out.radius, s.radius);
  // The same check at an odd address (inside a received frame).
  std::vector<unsigned char> frame(8 * n + 1), copy(8 * n + 1);
  std::memcpy(frame.data() + 1, s.y.data(), 8 * n);
  EXPECT_TRUE(copyChecked(copy.data() + 1, frame.data() + 1, n));
  EXPECT_FALSE(copyChecked(copy.data() + 1, frame.data() + 1, n, true));  // -0.0 is not > 0
  EXPECT_EQ(std::memcmp(copy.data() + 1, frame.data() + 1, 8 * n), 0);
}
