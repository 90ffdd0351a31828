// The coupler with two in-process participants: the window scheme, the third-law residual,
// the record, and the refusals and failures named by their messages.
#include <hdf5.h>
#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <thread>
#include <zmq.hpp>

#include "CouplerFixture.hpp"
#include "common/output/FrameWriter.hpp"
#include "coupling.pb.h"

namespace sphdem::coupling::testing {
namespace {

/// A solid of three particles moving at constant velocity; it checks that it gets back the
/// forces the fluid computed for the state it sent. `claimFinal`: it marks every state as the
/// final window (a flag only the coupler may set), `finals` gets the forces' flags.
void runSolid(const ParticipantOptions& o, std::vector<double>* receivedFx,
              bool claimFinal = false, std::vector<bool>* finals = nullptr) {
  Participant p(o);
  p.initialize();
  double x0 = 0.1;
  while (p.isCouplingOngoing()) {
    if (p.isWindowStart()) {
      InterfaceState s;
      s.ids = {7, 3, 11};
      double t = p.time();
      s.x = {x0 + t, x0 + 0.01 + t, x0 + 0.02 + t};
      s.y = {0.0, 0.01, 0.02};
      s.vx = {1.0, 1.0, 1.0};
      s.vy = {0.0, 0.0, 0.0};
      s.radius = {0.005, 0.005, 0.005};
      s.finalWindow = claimFinal;
      p.writeState(s);
      InterfaceForces f = p.readForces();
      receivedFx->insert(receivedFx->end(), f.fx.begin(), f.fx.end());
      if (finals) finals->push_back(f.finalWindow);
    }
    // Subcycle: four steps per window.
    p.advance(std::min(p.maxTimeStepSize(), p.windowSize() / 4));
  }
  p.finalize();
}

/// A fluid whose force on particle k is a spring towards x = 0 (f = -1000 x), with the
/// reaction it felt reported as the exact opposite sum, plus (n + 1) `reactionError` in window
/// n: a fluid that breaks the third law by a known amount.
void runFluid(const ParticipantOptions& o, std::vector<double>* sentFx,
              std::vector<bool>* finals = nullptr, std::array<double, 2> reactionError = {0, 0}) {
  Participant p(o);
  p.initialize();
  InterfaceState s;
  while (p.isCouplingOngoing()) {
    if (p.isWindowStart()) {
      s = p.readState();
      if (finals) finals->push_back(s.finalWindow);
    }
    p.advance(std::min(p.maxTimeStepSize(), p.windowSize() / 3));
    if (p.isWindowComplete()) {
      InterfaceForces f;
      f.ids = s.ids;
      f.fx.resize(s.size());
      f.fy.assign(s.size(), 0.5);
      for (std::size_t k = 0; k < s.size(); ++k) {
        f.fx[k] = -1000.0 * s.x[k];
        f.reactionX -= f.fx[k];
        f.reactionY -= f.fy[k];
      }
      const double n = static_cast<double>(s.window) + 1.0;
      f.reactionX += n * reactionError[0];
      f.reactionY += n * reactionError[1];
      sentFx->insert(sentFx->end(), f.fx.begin(), f.fx.end());
      p.writeForces(f);
    }
  }
  p.finalize();
}

/// Forces of zero on every particle of `s` (a fluid that only keeps the windows going).
InterfaceForces zeroForces(const InterfaceState& s) {
  InterfaceForces f;
  f.ids = s.ids;
  f.fx.assign(s.size(), 0.0);
  f.fy.assign(s.size(), 0.0);
  return f;
}

}  // namespace

TEST_F(CouplerFixture, RelaysEveryWindowAndRecordsIt) {
  auto o = couplerOptions(5);
  Coupler coupler(o);
  std::vector<WindowRecord> records;
  coupler.onWindow([&](const WindowRecord& w) { records.push_back(w); });
  auto hub = std::async(std::launch::async, [&] { coupler.run(); });
  std::vector<double> received, sent;
  auto solid = std::async(std::launch::async,
                          [&] { runSolid(participantOptions(Role::Solid), &received); });
  auto fluid = std::async(std::launch::async,
                          [&] { runFluid(participantOptions(Role::Fluid), &sent); });
  ASSERT_EQ(errorOf(solid), "");
  ASSERT_EQ(errorOf(fluid), "");
  ASSERT_EQ(errorOf(hub), "");

  ASSERT_EQ(records.size(), 5u);
  EXPECT_EQ(received, sent);  // bitwise: the coupler relays, it does not alter
  ASSERT_EQ(sent.size(), 15u);
  // The solid advanced: window 4 starts at t = 4 ms, so its first particle is at 0.104 m.
  EXPECT_DOUBLE_EQ(sent[12], -1000.0 * (0.1 + 4e-3));
  // Third law: the reaction is the exact negative sum, so the residual is round-off only
  // (forces ~100 N, double precision: well under 1e-10 N).
  EXPECT_LT(coupler.largestResidual(), 1e-10);
  EXPECT_NEAR(records[0].forceY, 1.5, 1e-12);

  // The record is written and readable: one row per window.
  std::string rec = o.recordPath;
  auto windows = output::readDataset(rec, "/windows/window");
  auto fx = output::readDataset(rec, "/windows/force_x");
  auto residual = output::readDataset(rec, "/windows/residual");
  ASSERT_EQ(windows.size(), 5u);
  EXPECT_DOUBLE_EQ(windows[4], 4);
  EXPECT_NEAR(fx[0], sent[0] + sent[1] + sent[2], 1e-9);
  EXPECT_LT(residual[4], 1e-10);
  auto ids = output::readDataset(rec, "/messages/w000002/state/ids");
  EXPECT_EQ(ids, (std::vector<double>{7, 3, 11}));
  EXPECT_GE(output::readDataset(rec, "/windows/fluid_compute_s")[0], 0.0);
}

// The residual is what shows a fluid whose forces and reaction disagree: a fluid whose reaction
// is off by (n + 1) (3, 4) N in window n must give |(3, 4)| (n + 1) = 5, 10, 15, 20 N, in the
// record and as the largest. The coupler's policy (Coupler::runWindow): it records the residual
// and reports the largest (coupling.h5 attribute; main's closing log line); it has no limit, so it
// neither warns nor stops: the run ends normally and the solid gets the fluid's forces as sent.
TEST_F(CouplerFixture, ThirdLawResidualIsTheMismatchOfAFluidsReaction) {
  // Everything logged at warn or above while the run lasts (the coupler and both participants
  // log to the default logger), to show that nothing warns.
  auto warnings = std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(16);
  warnings->set_level(spdlog::level::warn);
  struct Attach {
    std::shared_ptr<spdlog::sinks::sink> sink;
    explicit Attach(std::shared_ptr<spdlog::sinks::sink> s) : sink(std::move(s)) {
      spdlog::default_logger()->sinks().push_back(sink);
    }
    ~Attach() {
      auto& sinks = spdlog::default_logger()->sinks();
      sinks.erase(std::remove(sinks.begin(), sinks.end(), sink), sinks.end());
    }
  } attach(warnings);
  ASSERT_TRUE(spdlog::default_logger()->should_log(spdlog::level::warn));

  auto o = couplerOptions(4);
  Coupler coupler(o);
  std::vector<WindowRecord> records;
  coupler.onWindow([&](const WindowRecord& w) { records.push_back(w); });
  auto hub = std::async(std::launch::async, [&] { coupler.run(); });
  std::vector<double> received, sent;
  auto solid =
      std::async(std::launch::async, [&] { runSolid(participantOptions(Role::Solid), &received); });
  auto fluid = std::async(std::launch::async, [&] {
    runFluid(participantOptions(Role::Fluid), &sent, nullptr, {3.0, 4.0});
  });
  // Not stopped, not warned, not corrected (relayed bitwise).
  ASSERT_EQ(errorOf(solid), "");
  ASSERT_EQ(errorOf(fluid), "");
  ASSERT_EQ(errorOf(hub), "");
  EXPECT_EQ(warnings->last_formatted(), std::vector<std::string>{});
  EXPECT_EQ(received, sent);

  // The forces are ~100 N summed over three particles, and (3, 4) (n + 1) is added to their
  // opposite sum: the residual is the error's length to the round-off of those sums (~1e-13
  // N), so 1e-9 N is loose yet far below the 5 N steps. (A coupler that took |sum f - R|
  // would give ~2 |sum f| ~ 660 N; one that ignored R, ~330 N.)
  ASSERT_EQ(records.size(), 4u);
  const auto residual = output::readDataset(o.recordPath, "/windows/residual");
  ASSERT_EQ(residual.size(), 4u);
  for (std::size_t n = 0; n < 4; ++n) {
    const double expected = 5.0 * static_cast<double>(n + 1);
    EXPECT_NEAR(records[n].residual, expected, 1e-9) << "window " << n;
    EXPECT_NEAR(residual[n], expected, 1e-9) << "window " << n;
  }
  EXPECT_NEAR(coupler.largestResidual(), 20.0, 1e-9);
  EXPECT_NEAR(output::readAttribute(o.recordPath, "/windows", "largest_residual"), 20.0, 1e-9);
}

// The coupler forwards each message's bytes with its own sequence number and final_window
// appended (Channel::forward): the flag must reach both sides on the last window only, also
// when a solid wrongly sets it on every window (the coupler then encodes the state afresh).
TEST_F(CouplerFixture, FinalWindowFlagIsTheCouplersOnLastWindowOnly) {
  for (bool claimFinal : {false, true}) {
    auto o = couplerOptions(4);
    Coupler coupler(o);
    auto hub = std::async(std::launch::async, [&] { coupler.run(); });
    std::vector<double> received, sent;
    std::vector<bool> solidFinals, fluidFinals;
    auto solid = std::async(std::launch::async, [&] {
      runSolid(participantOptions(Role::Solid), &received, claimFinal, &solidFinals);
    });
    auto fluid = std::async(std::launch::async, [&] {
      runFluid(participantOptions(Role::Fluid), &sent, &fluidFinals);
    });
    ASSERT_EQ(errorOf(solid), "");
    ASSERT_EQ(errorOf(fluid), "");
    ASSERT_EQ(errorOf(hub), "");
    const std::vector<bool> expected{false, false, false, true};
    EXPECT_EQ(fluidFinals, expected) << "claimFinal " << claimFinal;
    EXPECT_EQ(solidFinals, expected) << "claimFinal " << claimFinal;
    EXPECT_EQ(received, sent);
    std::filesystem::remove(o.recordPath);
  }
}

TEST_F(CouplerFixture, RefusesWrongProtocolVersion) {
  auto hub = startCoupler(couplerOptions(2, 2.0));
  zmq::context_t ctx;
  zmq::socket_t s(ctx, zmq::socket_type::dealer);
  s.set(zmq::sockopt::routing_id, "fluid");
  s.set(zmq::sockopt::linger, 0);
  s.connect(endpoint_);
  v1::Envelope e;
  e.set_protocol_version(99);
  e.mutable_hello()->set_role(v1::ROLE_FLUID);
  e.mutable_hello()->set_case_hash("abc123");
  std::string bytes = e.SerializeAsString();
  s.send(zmq::buffer(bytes));
  zmq::message_t reply;
  zmq::pollitem_t item{s.handle(), 0, ZMQ_POLLIN, 0};
  ASSERT_EQ(zmq::poll(&item, 1, std::chrono::milliseconds(3000)), 1);
  (void)s.recv(reply);
  v1::Envelope answer;
  ASSERT_TRUE(answer.ParseFromArray(reply.data(), static_cast<int>(reply.size())));
  ASSERT_TRUE(answer.has_error());
  EXPECT_NE(answer.error().reason().find("protocol version 99 is not supported"),
            std::string::npos);
  EXPECT_NE(errorOf(hub).find("refused the fluid: protocol version 99"), std::string::npos);
}

TEST_F(CouplerFixture, RefusesMismatchedCase) {
  auto hub = startCoupler(couplerOptions(2, 2.0));
  auto o = participantOptions(Role::Solid, 2.0);
  o.caseHash = "other";
  Participant p(o);
  try {
    p.initialize();
    FAIL() << "initialize() accepted a mismatched case";
  } catch (const CouplingError& e) {
    EXPECT_NE(std::string(e.what()).find("case hash other differs"), std::string::npos)
        << e.what();
  }
  EXPECT_NE(errorOf(hub).find("the participants must be started with the same case file"),
            std::string::npos);
}

TEST_F(CouplerFixture, RefusesForcesWithOtherIdsAndStopsTheSolid) {
  auto hub = startCoupler(couplerOptions(3));
  auto solid = std::async(std::launch::async, [&] {
    std::vector<double> rx;
    runSolid(participantOptions(Role::Solid), &rx);
  });
  Participant fluid(participantOptions(Role::Fluid));
  fluid.initialize();
  InterfaceState s = fluid.readState();
  fluid.advance(fluid.maxTimeStepSize());
  // Bypass the library's own check of the ids by sending raw bytes is not needed: the library
  // refuses locally first, naming the field.
  InterfaceForces bad;
  bad.ids = {7, 3, 12};
  bad.fx = {0, 0, 0};
  bad.fy = {0, 0, 0};
  try {
    fluid.writeForces(bad);
    FAIL() << "writeForces accepted ids that were not the state's";
  } catch (const CouplingError& e) {
    EXPECT_NE(std::string(e.what()).find("'ids' index 2 is 12 but the state sent id 11"),
              std::string::npos)
        << e.what();
  }
  fluid.reportError("fluid gave up: bad forces");
  EXPECT_NE(errorOf(hub).find("the fluid (test_fluid) failed: fluid gave up"), std::string::npos);
  EXPECT_NE(errorOf(solid).find("the coupler stopped the run"), std::string::npos);
}

TEST_F(CouplerFixture, SilentSolidIsNamedAfterTheDeadline) {
  auto o = couplerOptions(3, 0.5);
  o.heartbeatSeconds = 0.1;  // below the timeout, as every side requires
  auto hub = startCoupler(o);
  // The solid connects and then never sends its state, nor a heartbeat: a frozen process (no
  // heartbeat thread; AHungSolverIsNoticedAfterComputeTimeout has the thread).
  auto so = participantOptions(Role::Solid);
  so.heartbeatThread = false;
  Participant solid(so);
  Participant fluid(participantOptions(Role::Fluid));
  auto fs = std::async(std::launch::async, [&] { solid.initialize(); });
  fluid.initialize();
  fs.get();
  auto t0 = std::chrono::steady_clock::now();
  std::string hubError = errorOf(hub);
  double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_NE(hubError.find("no InterfaceState from the solid (test_solid) and no heartbeat within 0.5 s"),
            std::string::npos)
      << hubError;
  EXPECT_LT(waited, 3.0);  // the deadline (0.5 s), not a hang
  // The fluid is told to stop rather than left waiting.
  try {
    fluid.readState();
    FAIL() << "the fluid was not stopped";
  } catch (const PeerError& e) {
    EXPECT_NE(std::string(e.what()).find("stopped the run"), std::string::npos) << e.what();
  }
}

}  // namespace sphdem::coupling::testing

namespace sphdem::coupling::testing {

// Slow is not dead: a fluid that needs 2 s per window, 2.5 times the silence deadline of
// 0.8 s, finishes because its advance() calls send heartbeats (every 0.1 s) and the coupler
// heartbeats the waiting solid. (The deadline is 8 heartbeat intervals: a loaded CI machine may
// delay a thread, but not by 0.7 s.)
TEST_F(CouplerFixture, HeartbeatsKeepASlowSideAlive) {
  auto o = couplerOptions(2, 0.8);
  o.heartbeatSeconds = 0.1;
  auto hub = startCoupler(o);
  std::vector<double> rx;
  auto solid = std::async(std::launch::async,
                          [&] { runSolid(participantOptions(Role::Solid), &rx); });
  Participant fluid(participantOptions(Role::Fluid));
  fluid.initialize();
  while (fluid.isCouplingOngoing()) {
    InterfaceState s = fluid.readState();
    while (!fluid.isWindowComplete()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      fluid.advance(std::min(fluid.maxTimeStepSize(), fluid.windowSize() / 40));
    }
    fluid.writeForces(zeroForces(s));
  }
  fluid.finalize();
  EXPECT_EQ(errorOf(solid), "");
  EXPECT_EQ(errorOf(hub), "");
  EXPECT_EQ(rx.size(), 6u);
}

}  // namespace sphdem::coupling::testing

namespace sphdem::coupling::testing {

// Slow outside the library is not dead either: a fluid that, after the Welcome, spends 1.5 s
// (twice the 0.8 s deadline) before its first readState (a large case's first frame), 1.5 s
// inside one step of the first window without calling advance() (one long step), and 1.5 s
// after the last window before finalize() (the final frame) finishes: the library's heartbeat
// thread speaks for it while the solver is away. Before the thread existed, each of the three
// ended the run ("no InterfaceForces from the fluid ... dead or hung").
TEST_F(CouplerFixture, HeartbeatThreadCoversSetupLongStepsAndTheLastWindow) {
  auto o = couplerOptions(2, 0.8);
  o.heartbeatSeconds = 0.1;
  auto hub = startCoupler(o);
  std::vector<double> rx;
  auto solid = std::async(std::launch::async,
                          [&] { runSolid(participantOptions(Role::Solid), &rx); });
  const auto away = std::chrono::milliseconds(1500);
  Participant fluid(participantOptions(Role::Fluid));
  fluid.initialize();
  std::this_thread::sleep_for(away);  // setup, first frame
  while (fluid.isCouplingOngoing()) {
    InterfaceState s = fluid.readState();
    if (s.window == 0) std::this_thread::sleep_for(away);  // one long step
    while (!fluid.isWindowComplete())
      fluid.advance(std::min(fluid.maxTimeStepSize(), fluid.windowSize() / 4));
    fluid.writeForces(zeroForces(s));
  }
  std::this_thread::sleep_for(away);  // the last frame, before Goodbye
  fluid.finalize();
  EXPECT_EQ(errorOf(solid), "");
  EXPECT_EQ(errorOf(hub), "");
  EXPECT_EQ(rx.size(), 6u);
}

}  // namespace sphdem::coupling::testing

namespace sphdem::coupling::testing {

// ... but hung is dead: a fluid that stays away from the library for 3 s with compute_timeout
// 0.6 s is heartbeated for 0.6 s, then falls silent, and the coupler names it within its
// 0.5 s deadline (after 0.6 + 0.5 s plus scheduling; well before the 3 s are over).
TEST_F(CouplerFixture, AHungSolverIsNoticedAfterComputeTimeout) {
  auto o = couplerOptions(2, 0.5);
  o.heartbeatSeconds = 0.05;
  auto hub = startCoupler(o);
  std::vector<double> rx;
  auto solid = std::async(std::launch::async, [&] {
    try {
      runSolid(participantOptions(Role::Solid), &rx);
    } catch (const std::exception&) {
    }
  });
  auto fo = participantOptions(Role::Fluid);
  fo.computeTimeoutSeconds = 0.6;
  Participant fluid(fo);
  fluid.initialize();
  fluid.readState();  // window 0's state; then the fluid stays away
  const auto t0 = std::chrono::steady_clock::now();
  hub.wait_for(std::chrono::seconds(3));
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string hubError = errorOf(hub);
  EXPECT_NE(hubError.find("from the fluid (test_fluid) and no heartbeat within 0.5 s"),
            std::string::npos) << hubError;
  EXPECT_GT(waited, 0.9);  // heartbeated for compute_timeout (0.6 s), then the 0.5 s deadline
  EXPECT_LT(waited, 2.5);
  solid.get();
}

}  // namespace sphdem::coupling::testing
