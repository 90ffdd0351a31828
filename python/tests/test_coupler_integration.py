"""The Python participant against the real coupler binary (a subprocess on a tiny case file):
a Python solid and a Python fluid run a few windows; the record has one row per window and the
third-law residual is round-off; refusals and a silent or failing side end the run cleanly."""
import os
import time
import unittest

import h5py
import numpy as np
import zmq

from sphdem_coupling import CouplingError, Participant, PeerError, participant_options
from sphdem_coupling._proto import pb

from .helpers import CouplerProcess, TempDir, Worker, coupler_binary

WINDOWS = 5
WINDOW = 1e-3
CASE = f"""# tiny case for the Python participant's integration test
[case]
name = "python_pair"
end_time = {WINDOWS * WINDOW!r}

[coupling]
window = {WINDOW!r}
timeout = {{timeout}}
record_messages = true

[output]
enabled = false
"""


# Until Coupler::farewell() takes the Goodbyes in either order (see the expected failure below),
# solids in these tests say Goodbye a little late, so that a loaded machine cannot make the
# solid's Goodbye overtake the fluid's.
GOODBYE_GRACE_S = 0.2


def run_solid(options, received, finalize_delay_s=GOODBYE_GRACE_S):
    """Three particles moving at 1 m/s in x, four substeps per window."""
    p = Participant("py_solid", "solid", **options)
    with p:
        p.initialize()
        ids = np.array([7, 3, 11])
        while p.is_coupling_ongoing():
            if p.is_window_start():
                t = p.time()
                x = 0.1 + np.array([0.0, 0.01, 0.02]) + t
                p.write_state(ids, x, [0.0, 0.01, 0.02], np.ones(3), np.zeros(3), np.full(3, 5e-3))
                received.append(p.read_forces())
            p.advance(min(p.max_time_step_size(), p.window_size / 4))
        time.sleep(finalize_delay_s)
        p.finalize()


def run_fluid(options, sent, finalize_delay_s=0.0):
    """A spring towards x = 0 on each particle (f = -1000 x), reaction the exact opposite sum."""
    p = Participant("py_fluid", "fluid", **options)
    with p:
        p.initialize()
        while p.is_coupling_ongoing():
            if p.is_window_start():
                s = p.read_state()
            p.advance(min(p.max_time_step_size(), p.window_size / 3))
            if p.is_window_complete():
                fx = -1000.0 * s.x
                fy = np.full(len(s), 0.5)
                sent.append(fx)
                p.write_forces(s.ids, fx, fy, -fx.sum(), -fy.sum())
        time.sleep(finalize_delay_s)
        p.finalize()


@unittest.skipIf(coupler_binary() is None, "SPHDEM_COUPLER is not set (ctest sets it)")
class RealCouplerTest(unittest.TestCase):
    def setUp(self):
        self._dir = TempDir()
        self.dir = self._dir.__enter__()
        self.run_dir = os.path.join(self.dir, "run")
        self.case = os.path.join(self.dir, "case.toml")

    def tearDown(self):
        self._dir.__exit__(None, None, None)

    def start(self, timeout=3.0, extra=""):
        with open(self.case, "w") as f:
            f.write(CASE.format(timeout=timeout).replace("[output]", extra + "\n[output]"))
        options = participant_options(self.case, self.run_dir)
        return CouplerProcess(self.case, self.run_dir), options

    def test_python_solid_and_fluid_run_windows_through_the_coupler(self):
        coupler, options = self.start()
        with coupler:
            received, sent = [], []
            solid = Worker(lambda: run_solid(options, received))
            fluid = Worker(lambda: run_fluid(options, sent))
            solid.start()
            fluid.start()
            solid.outcome()
            fluid.outcome()
            self.assertEqual(coupler.wait(), 0, coupler.output())
        self.assertEqual(len(received), WINDOWS)
        for f, fx in zip(received, sent):
            np.testing.assert_array_equal(f.fx, fx)  # bitwise: the coupler relays, not alters
            self.assertEqual(f.ids.tolist(), [7, 3, 11])
        self.assertTrue(received[-1].final_window)
        # The solid advanced: window 4 starts at t = 4 ms, its first particle at 0.104 m.
        self.assertEqual(sent[4][0], -1000.0 * (0.1 + 4e-3))
        with h5py.File(os.path.join(self.run_dir, "coupling.h5"), "r") as h5:
            w = h5["windows"]
            self.assertEqual(w["window"][:].tolist(), list(range(WINDOWS)))
            np.testing.assert_allclose(w["time"][:], np.arange(WINDOWS) * WINDOW, atol=1e-15)
            self.assertEqual(w["interface_particles"][:].tolist(), [3] * WINDOWS)
            np.testing.assert_allclose(w["force_x"][:], [fx.sum() for fx in sent], rtol=1e-12)
            np.testing.assert_allclose(w["force_y"][:], 1.5, rtol=1e-12)
            # Third law: the reaction is the exact negative sum, so the residual is the round-off
            # of summing three forces of ~100 N in double precision (<< 1e-10 N).
            self.assertLess(float(np.max(w["residual"][:])), 1e-10)
            self.assertTrue(np.all(w["solid_compute_s"][:] >= 0))
            ids = h5["messages/w000002/state/ids"][:]
            self.assertEqual(ids.tolist(), [7, 3, 11])
            self.assertIn("solid_compute_s", h5["windows"].attrs.keys() | h5.attrs.keys())

    def test_a_case_hash_that_differs_is_refused(self):
        coupler, options = self.start()
        with coupler:
            options["case_hash"] = "0123456789abcdef"
            p = Participant("py_fluid", "fluid", **options)
            with self.assertRaisesRegex(CouplingError, "case hash 0123456789abcdef differs"):
                p.initialize()
            p.close()
            self.assertNotEqual(coupler.wait(), 0)
            self.assertIn("the participants must be started with the same case file",
                          coupler.output())

    def test_a_silent_fluid_is_named_and_the_solid_is_stopped(self):
        coupler, options = self.start(timeout=1.0)
        with coupler:
            # A fluid that says Hello and then hangs: a raw DEALER, so not even heartbeats.
            context = zmq.Context()
            fluid = context.socket(zmq.DEALER)
            fluid.setsockopt(zmq.LINGER, 0)
            fluid.setsockopt(zmq.ROUTING_ID, b"fluid")
            fluid.connect(options["endpoint"])
            hello = pb.Envelope(protocol_version=1, sequence=1)
            hello.hello.participant = "hung_fluid"
            hello.hello.role = pb.ROLE_FLUID
            hello.hello.case_hash = options["case_hash"]
            fluid.send(hello.SerializeToString())
            solid = Worker(lambda: run_solid(options, []))
            solid.start()
            t0 = time.monotonic()
            # The coupler heartbeats the waiting solid, names the hung fluid and stops the solid.
            try:
                with self.assertRaisesRegex(PeerError, r"stopped the run: coupler: no "
                                                       r"InterfaceForces from the fluid "
                                                       r"\(hung_fluid\) and no heartbeat within 1 s"):
                    solid.outcome()
                self.assertLess(time.monotonic() - t0, 6.0)  # the deadline, not a hang
            finally:
                fluid.close()
                context.term()
            self.assertEqual(coupler.wait(), 3)  # a peer failure (README, exit codes)
            self.assertIn("no InterfaceForces from the fluid (hung_fluid)", coupler.output())

    def test_a_window_longer_than_the_timeout_completes_on_heartbeats(self):
        coupler, options = self.start(timeout=0.6, extra="heartbeat_interval = 0.1\n")
        with coupler:
            def slow_fluid():
                with Participant("slow_fluid", "fluid", **options) as p:
                    p.initialize()
                    while p.is_coupling_ongoing():
                        if p.is_window_start():
                            s = p.read_state()
                        if p.window() == 1:
                            time.sleep(0.1)  # 12 steps of 0.1 s: window 1 takes 1.2 s > 0.6 s
                        p.advance(min(p.max_time_step_size(), p.window_size / 12))
                        if p.is_window_complete():
                            p.write_forces(s.ids, np.zeros(len(s)), np.zeros(len(s)))
                    p.finalize()
            fluid = Worker(slow_fluid)
            solid = Worker(lambda: run_solid(options, []))
            fluid.start()
            solid.start()
            fluid.outcome()
            solid.outcome()
            self.assertEqual(coupler.wait(), 0, coupler.output())

    # The coupler takes the two Goodbyes in either order.
    def test_goodbyes_may_come_in_either_order(self):
        coupler, options = self.start()
        with coupler:
            solid = Worker(lambda: run_solid(options, [], finalize_delay_s=0.0))
            fluid = Worker(lambda: run_fluid(options, [], finalize_delay_s=0.3))
            solid.start()
            fluid.start()
            solid.outcome()
            fluid.outcome()
            self.assertEqual(coupler.wait(), 0, coupler.output())

    def test_a_failing_fluid_stops_the_coupler_and_the_solid(self):
        coupler, options = self.start()
        with coupler:
            def fluid_fails():
                with Participant("py_fluid", "fluid", **options) as p:
                    p.initialize()
                    p.read_state()
                    raise RuntimeError("fluid diverged")
            fluid = Worker(fluid_fails)
            solid = Worker(lambda: run_solid(options, []))
            fluid.start()
            solid.start()
            with self.assertRaisesRegex(RuntimeError, "fluid diverged"):
                fluid.outcome()
            with self.assertRaisesRegex(PeerError, r"stopped the run: coupler: the fluid \(py_fluid\) "
                                                   "failed: RuntimeError: fluid diverged"):
                solid.outcome()
            self.assertEqual(coupler.wait(), 3)  # a peer failure (README, exit codes)


if __name__ == "__main__":
    unittest.main()


def run_implicit_solid(options, accepted, loads):
    """The solid of tests/unit/coupler/ImplicitSchemeTest.cpp: v' = v + F dt / m, x' = x + v' dt,
    its state saved and loaded as the library asks."""
    p = Participant("py_solid", "solid", supports_window_iterations=True, **options)
    with p:
        p.initialize()
        ids = np.array([7, 3, 11])
        x, v = np.array([0.01, 0.02, 0.03]), np.array([0.5, -0.5, 1.0])
        saved = None
        while p.is_coupling_ongoing():
            if p.requires_writing_checkpoint():
                saved = (x.copy(), v.copy())
            if p.requires_reading_checkpoint():
                x, v = saved[0].copy(), saved[1].copy()
                loads.append(p.window())
            if p.is_window_start():
                p.write_state(ids, x, np.zeros(3), v, np.zeros(3), np.full(3, 5e-3))
                f = p.read_forces()
            p.advance(min(p.max_time_step_size(), p.window_size / 2))
            if p.is_window_complete():
                v = v + f.fx * p.window_size / 1.0
                x = x + v * p.window_size
                p.write_state(ids, x, np.zeros(3), v, np.zeros(3), np.full(3, 5e-3))
                if p.is_state_final():
                    accepted.append(x[0])
        time.sleep(GOODBYE_GRACE_S)
        p.finalize()


def run_implicit_fluid(options, k=2.0e6):
    """F = -k (x + vx dt): a spring on the end position the fluid is given."""
    p = Participant("py_fluid", "fluid", supports_window_iterations=True, **options)
    with p:
        p.initialize()
        while p.is_coupling_ongoing():
            if p.is_window_start():
                s = p.read_state()
            p.advance(min(p.max_time_step_size(), p.window_size / 3))
            if p.is_window_complete():
                fx = -k * (s.x + s.vx * p.window_size)
                p.write_forces(s.ids, fx, np.zeros(len(s)), -fx.sum(), 0.0)
        p.finalize()


@unittest.skipIf(coupler_binary() is None, "SPHDEM_COUPLER is not set (ctest sets it)")
class RealCouplerImplicitTest(unittest.TestCase):
    """serial_implicit with Python sides (the same case file as RealCouplerTest)."""
    setUp = RealCouplerTest.setUp
    tearDown = RealCouplerTest.tearDown
    start = RealCouplerTest.start
    IMPLICIT = ('scheme = "serial_implicit"\n\n[coupling.implicit]\nmax_iterations = 30\n'
                'displacement_absolute = 1e-14\ndisplacement_relative = 1e-10\n'
                'force_absolute = 1e-8\nforce_relative = 1e-10\n\n'
                '[coupling.acceleration]\nmethod = "iqn_ils"\nrelaxation = 0.3\n')

    def test_python_sides_iterate_windows_to_the_implicit_answer(self):
        coupler, options = self.start(extra=self.IMPLICIT)
        with coupler:
            accepted, loads = [], []
            solid = Worker(lambda: run_implicit_solid(options, accepted, loads))
            fluid = Worker(lambda: run_implicit_fluid(options))
            solid.start()
            fluid.start()
            solid.outcome()
            fluid.outcome()
            self.assertEqual(coupler.wait(), 0, coupler.output())
        # c = k dt^2 / m = 2: d = (dt v - c x) / (1 + c), window by window.
        x, v, c, dt = 0.01, 0.5, 2.0, WINDOW
        for n in range(WINDOWS):
            d = (dt * v - c * x) / (1 + c)
            v += -2.0e6 * (x + d) * dt
            x += d
            self.assertAlmostEqual(accepted[n] / x, 1.0, places=8)
        with h5py.File(os.path.join(self.run_dir, "coupling.h5"), "r") as h5:
            iterations = h5["windows/iterations"][:]
        self.assertTrue(np.all(iterations > 1))
        self.assertEqual(len(loads), int(np.sum(iterations - 1)))

    def test_a_side_that_cannot_redo_windows_is_refused_with_its_reason(self):
        coupler, options = self.start(extra=self.IMPLICIT)
        with coupler:
            p = Participant("py_solid", "solid", no_window_iterations_reason="no saved state",
                            **options)
            with self.assertRaisesRegex(CouplingError, r"redoes a window until it converges.*"
                                                       r"no saved state"):
                p.initialize()
            p.close()
            self.assertNotEqual(coupler.wait(), 0)
