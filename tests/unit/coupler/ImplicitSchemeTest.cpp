// The implicit schemes (serial_implicit, parallel_implicit) against two fake participants in
// this process (CouplerFixture), on a linear problem whose implicit answer is known: the
// iterations of each window, who waits for whom, the checkpoint calls, the record, the
// iteration limit's two policies and a side that dies in the middle of an iteration.
//
// The problem, per interface particle (x only; y stays 0), window dt:
//   fluid:  F = -k (x_n + d)                 a spring on the end position it is given
//   solid:  v' = v + F dt / m,  d~ = v' dt   symplectic Euler over the window
// The fixed point d = dt v - c (x_n + d), c = k dt^2 / m, is d = (dt v - c x_n) / (1 + c). With
// c = 2 the plain fixed-point iteration (and the explicit scheme) diverges: the accelerations
// must do the work, as they do for a light body in water.
#include <hdf5.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "CouplerFixture.hpp"
#include "common/output/FrameWriter.hpp"

namespace sphdem::coupling::testing {
namespace {

constexpr double kWindow = 1e-3;        // s (CouplerFixture)
constexpr double kMass = 1.0;           // kg
constexpr double kStiffness = 2.0e6;    // N/m: c = k dt^2 / m = 2
constexpr double kC = kStiffness * kWindow * kWindow / kMass;

/// Events the two fake sides report, in the order they happen.
class EventLog {
 public:
  void add(std::string e) {
    std::lock_guard<std::mutex> lock(m_);
    events_.push_back(std::move(e));
    changed_.notify_all();
  }
  bool waitFor(const std::string& e, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(m_);
    return changed_.wait_for(lock, timeout, [&] { return has(e); });
  }
  std::vector<std::string> events() {
    std::lock_guard<std::mutex> lock(m_);
    return events_;
  }
  /// Position of `e` in the log (events().size() if absent).
  std::size_t at(const std::string& e) {
    std::lock_guard<std::mutex> lock(m_);
    return static_cast<std::size_t>(std::find(events_.begin(), events_.end(), e) - events_.begin());
  }

 private:
  bool has(const std::string& e) const {
    return std::find(events_.begin(), events_.end(), e) != events_.end();
  }
  std::mutex m_;
  std::condition_variable changed_;
  std::vector<std::string> events_;
};

std::string tag(const char* what, std::uint64_t n, std::uint32_t k) {
  return std::string(what) + " " + std::to_string(n) + "." + std::to_string(k);
}

/// What the fake solid saw.
struct SolidLog {
  std::vector<int> saves, loads;  // checkpoint calls per window
  std::vector<double> x, v;       // accepted state after each window (particle 0)
};

/// The solid of the problem above: three particles, two substeps per window, its state saved
/// and loaded as the library asks.
void implicitSolid(const ParticipantOptions& o, EventLog& log, SolidLog& out) {
  ParticipantOptions opts = o;
  opts.supportsWindowIterations = true;
  Participant p(opts);
  p.initialize();
  std::vector<double> x{0.01, 0.02, 0.03}, v{0.5, -0.5, 1.0};
  std::vector<double> savedX, savedV, xStart;
  InterfaceState s;
  s.ids = {7, 3, 11};
  s.y.assign(3, 0.0);
  s.vy.assign(3, 0.0);
  s.radius.assign(3, 0.005);
  InterfaceForces f;
  while (p.isCouplingOngoing()) {
    const std::uint64_t n = p.window();
    if (p.requiresWritingCheckpoint()) {
      savedX = x, savedV = v;
      out.saves.resize(n + 1), out.loads.resize(n + 1);
      ++out.saves[n];
      if (n > 0) out.x.push_back(x[0]), out.v.push_back(v[0]);
    }
    if (p.requiresReadingCheckpoint()) {
      x = savedX, v = savedV;
      ++out.loads[n];
    }
    if (p.isWindowStart()) {
      s.x = x, s.vx = v;
      xStart = x;
      p.writeState(s);
      f = p.readForces();
      log.add(tag("solid got forces", n, p.iteration()));
    }
    const double dt = std::min(p.maxTimeStepSize(), p.windowSize() / 2);
    p.advance(dt);
    if (p.isWindowComplete()) {
      // Symplectic Euler over the whole window (the substeps only move the library's clock).
      for (std::size_t i = 0; i < 3; ++i) {
        v[i] += f.fx[i] * kWindow / kMass;
        x[i] = xStart[i] + v[i] * kWindow;
      }
      s.x = x, s.vx = v;
      log.add(tag("solid sent end", n, p.iteration()));
      p.writeState(s);
    }
  }
  out.x.push_back(x[0]), out.v.push_back(v[0]);
  p.finalize();
}

/// How the fake fluid behaves.
struct FluidBehaviour {
  std::chrono::milliseconds waitForSolid{0};  // before sending F of iteration k (n, k > 0)
  double noise = 0;                           // N, added as noise * (k + 1): never converges
  std::int64_t dieAtWindow = -1;              // stops answering in iteration 1 of this window
};

/// The fluid of the problem above: F = -k (x + vx dt) for the state it is given.
void implicitFluid(const ParticipantOptions& o, EventLog& log, const FluidBehaviour& b,
                   std::atomic<bool>* release = nullptr) {
  ParticipantOptions opts = o;
  opts.supportsWindowIterations = true;
  // A fluid that dies plays a frozen process: no heartbeat thread speaking for it.
  if (b.dieAtWindow >= 0) opts.heartbeatThread = false;
  Participant p(opts);
  p.initialize();
  InterfaceState s;
  while (p.isCouplingOngoing()) {
    const std::uint64_t n = p.window();
    if (p.isWindowStart()) s = p.readState();
    p.advance(std::min(p.maxTimeStepSize(), p.windowSize() / 3));
    if (p.isWindowComplete()) {
      const std::uint32_t k = p.iteration();
      if (static_cast<std::int64_t>(n) == b.dieAtWindow && k == 1) {
        // Killed: not another message, not a heartbeat, until the test is over.
        log.add("fluid died");
        while (release && !release->load()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
        return;
      }
      if (b.waitForSolid.count() > 0 && (n > 0 || k > 0))
        log.waitFor(tag("solid got forces", n, k), b.waitForSolid);
      InterfaceForces f;
      f.ids = s.ids;
      for (std::size_t i = 0; i < s.size(); ++i)
        f.fx.push_back(-kStiffness * (s.x[i] + s.vx[i] * kWindow) + b.noise * (k + 1));
      f.fy.assign(s.size(), 0.0);
      for (double v : f.fx) f.reactionX -= v;
      log.add(tag("fluid sent forces", n, k));
      p.writeForces(f);
    }
  }
  p.finalize();
}

/// The implicit answer of the problem, window by window (particle 0).
void exactImplicit(int windows, std::vector<double>& x, std::vector<double>& v) {
  double xn = 0.01, vn = 0.5;
  for (int n = 0; n < windows; ++n) {
    const double d = (kWindow * vn - kC * xn) / (1 + kC);
    vn += -kStiffness * (xn + d) * kWindow / kMass;
    xn += d;
    x.push_back(xn), v.push_back(vn);
  }
}

class ImplicitSchemeTest : public CouplerFixture {
 protected:
  CouplerOptions implicitOptions(const std::string& scheme, std::uint64_t windows,
                                 const std::string& method = "iqn_ils") const {
    auto o = couplerOptions(windows);
    o.scheme = scheme;
    o.implicit.maxIterations = 30;
    o.implicit.displacement = acceleration::BlockLimit{"displacement", 1e-14, 1e-10};
    o.implicit.force = acceleration::BlockLimit{"force", 1e-8, 1e-10};
    o.implicit.acceleration.method = method;
    o.implicit.acceleration.relaxation = 0.3;
    return o;
  }

  struct Outcome {
    std::string hub, solid, fluid;
    std::vector<WindowRecord> records;
    SolidLog solidLog;
    std::vector<std::string> events;
  };
  Outcome run(const CouplerOptions& o, const FluidBehaviour& b = {}) {
    Outcome out;
    Coupler coupler(o);
    coupler.onWindow([&](const WindowRecord& w) { out.records.push_back(w); });
    auto hub = std::async(std::launch::async, [&] { coupler.run(); });
    EventLog log;
    std::atomic<bool> release{false};
    auto solid = std::async(std::launch::async, [&] {
      implicitSolid(participantOptions(Role::Solid, o.timeoutSeconds), log, out.solidLog);
    });
    auto fluid = std::async(std::launch::async, [&] {
      implicitFluid(participantOptions(Role::Fluid, o.timeoutSeconds), log, b, &release);
    });
    out.hub = errorOf(hub);
    out.solid = errorOf(solid);
    release = true;
    out.fluid = errorOf(fluid);
    out.events = log.events();
    return out;
  }

  /// Both sides and the hub finished; every window converged in more than one iteration and
  /// its accepted state is the implicit answer.
  void expectImplicitAnswer(const Outcome& r, int windows, std::uint32_t maxIterations) {
    ASSERT_EQ(r.hub, "");
    ASSERT_EQ(r.solid, "");
    ASSERT_EQ(r.fluid, "");
    ASSERT_EQ(r.records.size(), static_cast<std::size_t>(windows));
    std::vector<double> x, v;
    exactImplicit(windows, x, v);
    ASSERT_EQ(r.solidLog.x.size(), static_cast<std::size_t>(windows));
    for (int n = 0; n < windows; ++n) {
      const auto& w = r.records[n];
      EXPECT_EQ(w.window, static_cast<std::uint64_t>(n));
      EXPECT_GT(w.iterations, 1u) << "window " << n;
      EXPECT_LE(w.iterations, maxIterations) << "window " << n;
      EXPECT_TRUE(std::isfinite(w.displacementResidual));
      EXPECT_TRUE(std::isfinite(w.forceResidual));
      EXPECT_NEAR(r.solidLog.x[n], x[n], 1e-9 * std::abs(x[n]) + 1e-12) << "window " << n;
      EXPECT_NEAR(r.solidLog.v[n], v[n], 1e-7 * std::abs(v[n]) + 1e-9) << "window " << n;
      // The library asked once per window to save and once per redone iteration to load.
      EXPECT_EQ(r.solidLog.saves[n], 1) << "window " << n;
      EXPECT_EQ(r.solidLog.loads[n], static_cast<int>(w.iterations) - 1) << "window " << n;
    }
  }
};

}  // namespace

// Serial implicit: in every iteration the fluid computes from the coupler's displacement, then
// the solid from the fluid's forces (relayed), then the coupler judges; IQN-ILS makes the
// divergent map (c = 2) converge, to the implicit answer.
TEST_F(ImplicitSchemeTest, SerialImplicitConvergesToTheImplicitAnswerInOrder) {
  const int windows = 5;
  const auto o = implicitOptions("serial_implicit", windows);
  const Outcome r = run(o);
  expectImplicitAnswer(r, windows, o.implicit.maxIterations);
  // Window 0 from a first guess; later ones reuse past windows' columns.
  EXPECT_LE(r.records[windows - 1].iterations, r.records[0].iterations);
  for (int n = 0; n < windows; ++n)
    for (std::uint32_t k = 0; k < r.records[n].iterations; ++k) {
      EventLog copy;
      for (const auto& e : r.events) copy.add(e);
      const auto sent = copy.at(tag("fluid sent forces", n, k));
      const auto got = copy.at(tag("solid got forces", n, k));
      const auto end = copy.at(tag("solid sent end", n, k));
      ASSERT_LT(sent, r.events.size()) << n << "." << k;
      EXPECT_LT(sent, got) << "window " << n << " iteration " << k << ": serial";
      EXPECT_LT(got, end);
    }
  // The record has the iterations and residuals of every window.
  const auto iterations = output::readDataset(o.recordPath, "/windows/iterations");
  ASSERT_EQ(iterations.size(), static_cast<std::size_t>(windows));
  for (int n = 0; n < windows; ++n) EXPECT_EQ(iterations[n], r.records[n].iterations);
  const auto dres = output::readDataset(o.recordPath, "/windows/displacement_residual");
  ASSERT_EQ(dres.size(), static_cast<std::size_t>(windows));
  for (int n = 0; n < windows; ++n) EXPECT_EQ(dres[n], r.records[n].displacementResidual);
}

// Aitken on the same problem: slower than IQN-ILS but converges to the same answer.
TEST_F(ImplicitSchemeTest, SerialImplicitWithAitkenConverges) {
  const auto o = implicitOptions("serial_implicit", 3, "aitken");
  expectImplicitAnswer(run(o), 3, o.implicit.maxIterations);
}

// Parallel implicit: both sides compute iteration k at once, each from the coupler's iterate;
// after window 0's first (serial) iteration the solid has its forces before the fluid sends
// the iteration's own (the fluid waits for that, up to 3 s; a serial order would reverse it).
TEST_F(ImplicitSchemeTest, ParallelImplicitRunsBothSidesAtOnceAndConverges) {
  const int windows = 4;
  const auto o = implicitOptions("parallel_implicit", windows);
  FluidBehaviour b;
  b.waitForSolid = std::chrono::milliseconds(3000);
  const Outcome r = run(o, b);
  expectImplicitAnswer(r, windows, o.implicit.maxIterations);
  EventLog copy;
  for (const auto& e : r.events) copy.add(e);
  for (int n = 0; n < windows; ++n)
    for (std::uint32_t k = (n == 0 ? 1 : 0); k < r.records[n].iterations; ++k)
      EXPECT_LT(copy.at(tag("solid got forces", n, k)), copy.at(tag("fluid sent forces", n, k)))
          << "window " << n << " iteration " << k << ": the solid waited for the fluid";
}

// A window that never converges, policy "stop": the run ends at max_iterations naming the
// window and its residuals, and both sides are stopped.
TEST_F(ImplicitSchemeTest, NeverConvergingWindowStopsTheRunAsConfigured) {
  auto o = implicitOptions("serial_implicit", 3);
  o.implicit.maxIterations = 4;
  FluidBehaviour b;
  b.noise = 1.0;  // N per iteration: the forces never settle
  const Outcome r = run(o, b);
  EXPECT_NE(r.hub.find("window 0 (t = 0 s) did not converge in 4 iterations"), std::string::npos)
      << r.hub;
  EXPECT_NE(r.hub.find("on_max_iterations = \"stop\""), std::string::npos) << r.hub;
  EXPECT_NE(r.hub.find("force |r| = "), std::string::npos) << r.hub;
  EXPECT_NE(r.solid.find("stopped the run"), std::string::npos) << r.solid;
  EXPECT_NE(r.fluid.find("stopped the run"), std::string::npos) << r.fluid;
  EXPECT_TRUE(r.records.empty());
}

// The same, policy "accept": every window is accepted after max_iterations, with a warning.
TEST_F(ImplicitSchemeTest, NeverConvergingWindowIsAcceptedWhenConfigured) {
  auto o = implicitOptions("parallel_implicit", 3);
  o.implicit.maxIterations = 4;
  o.implicit.acceptAtMaxIterations = true;
  FluidBehaviour b;
  b.noise = 1.0;
  const Outcome r = run(o, b);
  ASSERT_EQ(r.hub, "");
  ASSERT_EQ(r.solid, "");
  ASSERT_EQ(r.fluid, "");
  ASSERT_EQ(r.records.size(), 3u);
  for (const auto& w : r.records) EXPECT_EQ(w.iterations, 4u);
  for (int loads : r.solidLog.loads) EXPECT_EQ(loads, 3);
}

// The fluid dies in iteration 1 of window 1 (no more messages, no heartbeats): the coupler
// names it within its deadline and stops the solid, which is waiting for the verdict.
TEST_F(ImplicitSchemeTest, ASideKilledMidIterationIsNamedWithinTheDeadline) {
  auto o = implicitOptions("serial_implicit", 4);
  o.timeoutSeconds = 0.5;
  o.heartbeatSeconds = 0.05;
  FluidBehaviour b;
  b.dieAtWindow = 1;
  const auto t0 = std::chrono::steady_clock::now();
  const Outcome r = run(o, b);
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_NE(r.hub.find("InterfaceForces of iteration 1 from the fluid (test_fluid)"),
            std::string::npos)
      << r.hub;
  EXPECT_NE(r.hub.find("within 0.5 s"), std::string::npos) << r.hub;
  EXPECT_NE(r.solid.find("stopped the run"), std::string::npos) << r.solid;
  EXPECT_LT(waited, 3.0);  // the deadline, not a hang
  ASSERT_EQ(r.records.size(), 1u);  // window 0 was accepted before
}

// A side that cannot redo windows is refused for an implicit scheme at the handshake, with
// its reason.
TEST_F(ImplicitSchemeTest, ASideThatCannotRedoWindowsIsRefusedWithItsReason) {
  auto o = implicitOptions("serial_implicit", 2);
  auto hub = startCoupler(o);
  auto solidOptions = participantOptions(Role::Solid);
  solidOptions.noWindowIterationsReason = "it keeps its state in LAMMPS";
  Participant solid(solidOptions);
  auto fluidOptions = participantOptions(Role::Fluid);
  fluidOptions.supportsWindowIterations = true;
  Participant fluid(fluidOptions);
  auto fs = std::async(std::launch::async, [&] { fluid.initialize(); });
  const std::string solidError = [&] {
    try {
      solid.initialize();
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  }();
  const std::string hubError = errorOf(hub);
  errorOf(fs);
  EXPECT_NE(hubError.find("\"serial_implicit\" redoes a window"), std::string::npos) << hubError;
  EXPECT_NE(hubError.find("it keeps its state in LAMMPS"), std::string::npos) << hubError;
  EXPECT_NE(solidError.find("it keeps its state in LAMMPS"), std::string::npos) << solidError;
}

}  // namespace sphdem::coupling::testing
