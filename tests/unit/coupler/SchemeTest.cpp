// The coupling schemes' message sequences (coupler/hub/schemes/), run for real between the hub
// and two fake participants in this process (CouplerFixture): which forces the solid gets in
// which window, who waits for whom, what the record holds.
#include <hdf5.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>

#include "CouplerFixture.hpp"
#include "common/output/FrameWriter.hpp"

namespace sphdem::coupling::testing {
namespace {

/// Events the two fake sides report, in the order they happen.
class EventLog {
 public:
  void add(std::string e) {
    std::lock_guard<std::mutex> lock(m_);
    events_.push_back(std::move(e));
    changed_.notify_all();
  }
  /// Waits (at most `timeout`) until `e` has happened; false if it did not.
  bool waitFor(const std::string& e, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(m_);
    return changed_.wait_for(lock, timeout, [&] {
      return std::find(events_.begin(), events_.end(), e) != events_.end();
    });
  }
  std::vector<std::string> events() {
    std::lock_guard<std::mutex> lock(m_);
    return events_;
  }

 private:
  std::mutex m_;
  std::condition_variable changed_;
  std::vector<std::string> events_;
};

/// A solid of three particles moving at 1 m/s in x; logs "solid got forces n" and keeps the
/// forces' fx of each window.
void explicitSolid(const ParticipantOptions& o, EventLog& log, std::vector<std::vector<double>>& fx) {
  Participant p(o);
  p.initialize();
  while (p.isCouplingOngoing()) {
    if (p.isWindowStart()) {
      InterfaceState s;
      s.ids = {7, 3, 11};
      const double t = p.time();
      s.x = {0.1 + t, 0.11 + t, 0.12 + t};
      s.y = {0.0, 0.01, 0.02};
      s.vx = {1.0, 1.0, 1.0};
      s.vy = {0.0, 0.0, 0.0};
      s.radius = {0.005, 0.005, 0.005};
      p.writeState(s);
      InterfaceForces f = p.readForces();
      fx.push_back(f.fx);
      log.add("solid got forces " + std::to_string(p.window()));
    }
    p.advance(std::min(p.maxTimeStepSize(), p.windowSize() / 4));
  }
  p.finalize();
}

/// A fluid whose force on a particle is -1000 x (the reaction its exact opposite). Before it
/// sends window n's forces it waits up to `waitForSolid` for "solid got forces n": a parallel
/// scheme gives the solid its forces without them, a serial one cannot.
void explicitFluid(const ParticipantOptions& o, EventLog& log, std::vector<std::vector<double>>& fx,
                   std::chrono::milliseconds waitForSolid) {
  Participant p(o);
  p.initialize();
  InterfaceState s;
  while (p.isCouplingOngoing()) {
    if (p.isWindowStart()) s = p.readState();
    p.advance(std::min(p.maxTimeStepSize(), p.windowSize() / 3));
    if (p.isWindowComplete()) {
      const std::uint64_t n = p.window();
      if (n > 0) log.waitFor("solid got forces " + std::to_string(n), waitForSolid);
      InterfaceForces f;
      f.ids = s.ids;
      for (double x : s.x) f.fx.push_back(-1000.0 * x);
      f.fy.assign(s.size(), 0.0);
      for (double v : f.fx) f.reactionX -= v;
      fx.push_back(f.fx);
      log.add("fluid sent forces " + std::to_string(n));
      p.writeForces(f);
    }
  }
  p.finalize();
}

}  // namespace

// Parallel explicit: window 0 is serial (the solid waits for F_0); from window 1 on the solid
// gets the fluid's forces of the window before, at once, while the fluid computes window n:
// so the solid has its forces of window n before the fluid sends F_n, which the fluid here
// waits for (up to 3 s; serial would make it wait all 3 s, and then the order is reversed).
TEST_F(CouplerFixture, ParallelExplicitAnswersTheSolidWithTheForcesOfTheWindowBefore) {
  auto o = couplerOptions(5);
  o.scheme = "parallel_explicit";
  Coupler coupler(o);
  std::vector<WindowRecord> records;
  coupler.onWindow([&](const WindowRecord& w) { records.push_back(w); });
  auto hub = std::async(std::launch::async, [&] { coupler.run(); });
  EventLog log;
  std::vector<std::vector<double>> received, sent;
  auto solid = std::async(std::launch::async,
                          [&] { explicitSolid(participantOptions(Role::Solid), log, received); });
  auto fluid = std::async(std::launch::async, [&] {
    explicitFluid(participantOptions(Role::Fluid), log, sent, std::chrono::milliseconds(3000));
  });
  ASSERT_EQ(errorOf(solid), "");
  ASSERT_EQ(errorOf(fluid), "");
  ASSERT_EQ(errorOf(hub), "");

  ASSERT_EQ(sent.size(), 5u);
  ASSERT_EQ(received.size(), 5u);
  EXPECT_EQ(received[0], sent[0]);  // bitwise: relayed, not altered
  for (std::size_t n = 1; n < 5; ++n) EXPECT_EQ(received[n], sent[n - 1]) << "window " << n;
  const auto events = log.events();
  for (std::size_t n = 1; n < 5; ++n) {
    const auto got = std::find(events.begin(), events.end(), "solid got forces " + std::to_string(n));
    const auto sentAt =
        std::find(events.begin(), events.end(), "fluid sent forces " + std::to_string(n));
    EXPECT_LT(got, sentAt) << "window " << n << ": the solid waited for the fluid's F_n";
  }
  // Every window recorded once, with its own forces (F_n of S_n: the sum of -1000 x at t_n).
  ASSERT_EQ(records.size(), 5u);
  for (std::size_t n = 0; n < 5; ++n) {
    EXPECT_EQ(records[n].window, n);
    double sum = 0;
    for (double v : sent[n]) sum += v;
    EXPECT_EQ(records[n].forceX, sum) << "window " << n;  // the same additions in the same order
    EXPECT_EQ(records[n].iterations, 1u);
    EXPECT_TRUE(std::isnan(records[n].displacementResidual));
  }
  const auto rows = output::readDataset(o.recordPath, "/windows/window");
  EXPECT_EQ(rows, (std::vector<double>{0, 1, 2, 3, 4}));
  EXPECT_EQ(output::readDataset(o.recordPath, "/windows/iterations"),
            (std::vector<double>{1, 1, 1, 1, 1}));
}

// Serial explicit with the same fakes: the solid's forces of window n are the fluid's F_n,
// which the fluid sends before the solid can have them (its 0.3 s wait each window times out).
TEST_F(CouplerFixture, SerialExplicitAnswersTheSolidWithTheForcesOfItsWindow) {
  auto o = couplerOptions(3);
  auto hub = startCoupler(o);
  EventLog log;
  std::vector<std::vector<double>> received, sent;
  auto solid = std::async(std::launch::async,
                          [&] { explicitSolid(participantOptions(Role::Solid), log, received); });
  auto fluid = std::async(std::launch::async, [&] {
    explicitFluid(participantOptions(Role::Fluid), log, sent, std::chrono::milliseconds(300));
  });
  ASSERT_EQ(errorOf(solid), "");
  ASSERT_EQ(errorOf(fluid), "");
  ASSERT_EQ(errorOf(hub), "");
  EXPECT_EQ(received, sent);
  const auto events = log.events();
  for (std::size_t n = 1; n < 3; ++n) {
    const auto got = std::find(events.begin(), events.end(), "solid got forces " + std::to_string(n));
    const auto sentAt =
        std::find(events.begin(), events.end(), "fluid sent forces " + std::to_string(n));
    EXPECT_GT(got, sentAt) << "window " << n;
  }
}

}  // namespace sphdem::coupling::testing
