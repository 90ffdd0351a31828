// Replay: a short coupled run is recorded with its messages; the coupler then plays the hub and
// one side from the record while the other side runs again for real. A deterministic side
// gives a state identical to the record; a perturbed one is reported at the right window,
// field and id.
#include <cmath>
#include <functional>

#include "CouplerFixture.hpp"
#include "Replay.hpp"

namespace sphdem::coupling::testing {
namespace {

/// A solid of three particles whose motion depends on the forces it receives (so a replay that
/// sent other forces would show in its state). `perturb(window, state)` may alter what it sends.
void runSolid(const ParticipantOptions& o,
              const std::function<void(std::uint64_t, InterfaceState&)>& perturb = {}) {
  Participant p(o);
  p.initialize();
  std::vector<double> x = {0.1, 0.11, 0.12}, vx = {1.0, 1.0, 1.0};
  while (p.isCouplingOngoing()) {
    if (p.isWindowStart()) {
      InterfaceState s;
      s.ids = {7, 3, 11};
      s.x = x;
      s.y = {0.0, 0.01, 0.02};
      s.vx = vx;
      s.vy = {0.0, 0.0, 0.0};
      s.radius = {0.005, 0.005, 0.005};
      if (perturb) perturb(p.window(), s);
      p.writeState(s);
      InterfaceForces f = p.readForces();
      for (std::size_t k = 0; k < 3; ++k) {
        vx[k] += 1e-3 * f.fx[k] / 0.2;  // m = 0.2 kg, dt = 1 ms
        x[k] += 1e-3 * vx[k];
      }
    }
    p.advance(std::min(p.maxTimeStepSize(), p.windowSize() / 4));
  }
  p.finalize();
}

/// A fluid whose force is a spring towards x = 0 plus a drag, with the exact opposite reaction.
void runFluid(const ParticipantOptions& o, double fyExtra = 0.0, std::uint64_t atWindow = 0) {
  Participant p(o);
  p.initialize();
  InterfaceState s;
  while (p.isCouplingOngoing()) {
    if (p.isWindowStart()) s = p.readState();
    p.advance(std::min(p.maxTimeStepSize(), p.windowSize() / 3));
    if (p.isWindowComplete()) {
      InterfaceForces f;
      f.ids = s.ids;
      f.fx.resize(s.size());
      f.fy.assign(s.size(), 0.5);
      if (fyExtra != 0 && p.window() == atWindow) f.fy[2] += fyExtra;
      for (std::size_t k = 0; k < s.size(); ++k) {
        f.fx[k] = -1000.0 * s.x[k] - 3.0 * s.vx[k];
        f.reactionX -= f.fx[k];
        f.reactionY -= f.fy[k];
      }
      p.writeForces(f);
    }
  }
  p.finalize();
}

class ReplayTest : public CouplerFixture {
 protected:
  /// Records a 5-window run with messages into dir_/coupling.h5.
  void record() {
    auto hub = startCoupler(couplerOptions(5));
    auto solid = std::async(std::launch::async, [&] { runSolid(participantOptions(Role::Solid)); });
    runFluid(participantOptions(Role::Fluid));
    ASSERT_EQ(errorOf(solid), "");
    ASSERT_EQ(errorOf(hub), "");
  }
  ReplayOptions replayOptions(Role side) {
    ReplayOptions r;
    r.endpoint = endpoint_;
    r.caseHash = "abc123";
    r.recordPath = (dir_ / "coupling.h5").string();
    r.side = side;
    r.timeoutSeconds = 5;
    r.connectTimeoutSeconds = 5;
    return r;
  }
  std::future<ReplayResult> startReplay(ReplayOptions r) {
    return std::async(std::launch::async, [r] { return Replay(r).run(); });
  }
};

}  // namespace

TEST_F(ReplayTest, DeterministicSolidIsIdenticalToTheRecord) {
  record();
  auto replay = startReplay(replayOptions(Role::Solid));
  runSolid(participantOptions(Role::Solid));
  ReplayResult r = replay.get();
  EXPECT_EQ(r.windows, 5u);
  EXPECT_TRUE(r.identical()) << r.verdict(Role::Solid);
  EXPECT_EQ(r.verdict(Role::Solid), "replay: 5 windows, state identical to the record");
}

TEST_F(ReplayTest, PerturbedSolidIsReportedAtTheWindowFieldAndId) {
  record();
  auto replay = startReplay(replayOptions(Role::Solid));
  // One ulp on the y of particle 3 (index 1) in window 3 only.
  runSolid(participantOptions(Role::Solid), [](std::uint64_t n, InterfaceState& s) {
    if (n == 3) s.y[1] = std::nextafter(s.y[1], 1.0);
  });
  ReplayResult r = replay.get();
  EXPECT_EQ(r.windows, 5u);
  ASSERT_FALSE(r.identical());
  EXPECT_EQ(r.differingWindows, 1u);
  EXPECT_EQ(r.firstDifference->rfind("window 3, field y, id 3: 0.01 vs 0.01000000000000000", 0),
            0u)
      << *r.firstDifference;
  EXPECT_NE(r.verdict(Role::Solid).find("first difference at window 3, field y, id 3"),
            std::string::npos);
}

TEST_F(ReplayTest, ToleranceAcceptsRoundOffButNotMore) {
  record();
  auto o = replayOptions(Role::Solid);
  o.tolerance = 1e-12;
  auto replay = startReplay(o);
  runSolid(participantOptions(Role::Solid), [](std::uint64_t n, InterfaceState& s) {
    if (n == 1) s.y[1] = std::nextafter(s.y[1], 1.0);   // within 1e-12: accepted
    if (n == 2) s.vx[2] *= 1.0 + 1e-9;                  // beyond: reported
  });
  ReplayResult r = replay.get();
  ASSERT_FALSE(r.identical());
  EXPECT_EQ(r.firstDifference->rfind("window 2, field vx, id 11:", 0), 0u) << *r.firstDifference;
}

TEST_F(ReplayTest, OtherInterfaceIdsStopTheSolidAndAreReported) {
  record();
  auto replay = startReplay(replayOptions(Role::Solid));
  std::string solidError;
  try {
    runSolid(participantOptions(Role::Solid), [](std::uint64_t n, InterfaceState& s) {
      if (n == 2) s.ids[0] = 8;
    });
  } catch (const std::exception& e) {
    solidError = e.what();
  }
  ReplayResult r = replay.get();
  EXPECT_TRUE(r.aborted);
  EXPECT_EQ(r.windows, 2u);
  ASSERT_FALSE(r.identical());
  EXPECT_EQ(*r.firstDifference, "window 2, field ids, index 0: 7 vs 8");
  EXPECT_NE(solidError.find("stopped the run"), std::string::npos) << solidError;
}

TEST_F(ReplayTest, FluidReplayComparesTheForces) {
  record();
  {
    auto replay = startReplay(replayOptions(Role::Fluid));
    runFluid(participantOptions(Role::Fluid));
    ReplayResult r = replay.get();
    EXPECT_EQ(r.windows, 5u);
    EXPECT_EQ(r.verdict(Role::Fluid), "replay: 5 windows, forces identical to the record");
  }
  auto replay = startReplay(replayOptions(Role::Fluid));
  runFluid(participantOptions(Role::Fluid), 0.25, 4);
  ReplayResult r = replay.get();
  ASSERT_FALSE(r.identical());
  EXPECT_EQ(*r.firstDifference, "window 4, field fy, id 11: 0.5 vs 0.75");
}

TEST_F(ReplayTest, RecordWithoutMessagesIsRefusedByName) {
  auto o = couplerOptions(2);
  o.recordMessages = false;
  auto hub = startCoupler(o);
  auto solid = std::async(std::launch::async, [&] { runSolid(participantOptions(Role::Solid)); });
  runFluid(participantOptions(Role::Fluid));
  ASSERT_EQ(errorOf(solid), "");
  ASSERT_EQ(errorOf(hub), "");
  try {
    Replay replay(replayOptions(Role::Solid));
    FAIL() << "a record without messages was accepted";
  } catch (const CouplingError& e) {
    EXPECT_NE(std::string(e.what()).find("record_messages = false"), std::string::npos)
        << e.what();
  }
}

}  // namespace sphdem::coupling::testing
