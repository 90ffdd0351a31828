"""The Participant's lifecycle against a fake coupler: the order of calls, the messages it
sends, the deadlines, and how it answers Stop, Error, heartbeats and malformed messages."""
import time
import unittest

from sphdem_coupling import CouplingError, Participant, PeerError
from sphdem_coupling._proto import pb

from .helpers import FakeCoupler, TempDir

STATE = dict(ids=[7, 3, 11], x=[0.1, 0.2, 0.3], y=[0, 0, 0], vx=[1, 1, 1], vy=[0, 0, 0],
             radius=[0.005] * 3)


def forces_envelope(window, ids=(7, 3, 11), fx=(1.0, 2.0, 3.0)):
    e = pb.Envelope()
    e.forces.window = window
    e.forces.ids.extend(ids)
    e.forces.fx.extend(fx)
    e.forces.fy.extend([0.0] * len(fx))
    e.forces.reaction_x = -sum(fx)
    return e


def state_envelope(window):
    e = pb.Envelope()
    m = e.state
    m.window = window
    m.ids.extend(STATE["ids"])
    for k in ("x", "y", "vx", "vy", "radius"):
        getattr(m, k).extend(STATE[k])
    return e


class LifecycleTest(unittest.TestCase):
    def participant(self, fake, role="solid", timeout_s=2.0):
        return Participant(f"test_{role}", role, fake.endpoint, "abc123", timeout_s, timeout_s)

    def test_solid_runs_two_windows_and_says_goodbye(self):
        def script(fake):
            who, hello = fake.recv()
            self.assertRegex(who, r"^solid\.[0-9a-f]{16}$")  # role, unique suffix (proto §1)
            self.assertEqual(hello.hello.role, pb.ROLE_SOLID)
            self.assertEqual(hello.hello.case_hash, "abc123")
            self.assertEqual(hello.protocol_version, 1)
            self.assertEqual(hello.sequence, 1)
            fake.welcome("solid", windows=2)
            for n in range(2):
                _, s = fake.recv()
                self.assertEqual(s.WhichOneof("body"), "state")
                self.assertEqual(s.state.window, n)
                self.assertAlmostEqual(s.state.time, n * 1e-3, delta=1e-15)
                self.assertEqual(list(s.state.ids), [7, 3, 11])
                fake.send("solid", forces_envelope(n))
            _, bye = fake.recv()
            self.assertEqual(bye.WhichOneof("body"), "goodbye")
            self.assertEqual(bye.goodbye.participant, "test_solid")
            self.assertEqual(bye.sequence, 4)

        with TempDir() as d, FakeCoupler(d, script) as fake:
            p = self.participant(fake)
            p.initialize()
            self.assertEqual((p.windows, p.window_size), (2, 1e-3))
            received = []
            while p.is_coupling_ongoing():
                if p.is_window_start():
                    p.write_state(**STATE)
                    f = p.read_forces()
                    received.append(f.fx.tolist())
                    self.assertFalse(p.is_window_start())
                p.advance(min(p.max_time_step_size(), p.window_size / 4))
            self.assertEqual(p.window(), 2)
            self.assertAlmostEqual(p.time(), 2e-3, delta=1e-15)
            p.finalize()
            self.assertEqual(received, [[1.0, 2.0, 3.0]] * 2)
            self.assertGreaterEqual(p.timing.wait_s, 0.0)

    def test_fluid_reads_state_and_writes_forces_at_the_window_end(self):
        def script(fake):
            fake.recv()
            fake.welcome("fluid", windows=1)
            fake.send("fluid", state_envelope(0))
            _, f = fake.recv()
            self.assertEqual(f.WhichOneof("body"), "forces")
            self.assertEqual(list(f.forces.ids), [7, 3, 11])
            self.assertEqual(f.forces.reaction_x, -6.0)
            _, bye = fake.recv()
            self.assertEqual(bye.WhichOneof("body"), "goodbye")

        with TempDir() as d, FakeCoupler(d, script) as fake:
            p = self.participant(fake, "fluid")
            p.initialize()
            s = p.read_state()
            self.assertEqual(s.ids.tolist(), [7, 3, 11])
            with self.assertRaisesRegex(CouplingError, r"write_forces\(\) called inside a window; "
                                                       "it belongs at a window end"):
                p.write_forces(s.ids, [1, 2, 3], [0, 0, 0], -6, 0)
            p.advance(p.max_time_step_size() / 3)
            p.advance(p.max_time_step_size())
            self.assertTrue(p.is_window_complete())
            with self.assertRaisesRegex(CouplingError, r"'ids' index 2 is 12 but the state sent id 11"):
                p.write_forces([7, 3, 12], [1, 2, 3], [0, 0, 0], -6, 0)
            p.write_forces(s.ids, [1, 2, 3], [0, 0, 0], -6, 0)
            self.assertFalse(p.is_coupling_ongoing())
            p.finalize()

    def test_misuse_of_the_lifecycle_is_named(self):
        def script(fake):
            fake.recv()
            fake.welcome("solid", windows=1)
            fake.recv()  # the state
            fake.send("solid", forces_envelope(0))

        with TempDir() as d, FakeCoupler(d, script) as fake:
            p = self.participant(fake)
            with self.assertRaisesRegex(CouplingError, r"write_state\(\) called before initialize\(\); "
                                                       "it belongs at a window start"):
                p.write_state(**STATE)
            self.assertFalse(p.is_coupling_ongoing())
            p.initialize()
            with self.assertRaisesRegex(CouplingError, r"initialize\(\) called at a window start"):
                p.initialize()
            with self.assertRaisesRegex(CouplingError, r"read_state\(\) is the fluid's call"):
                p.read_state()
            with self.assertRaisesRegex(CouplingError, r"write_forces\(\) is the fluid's call"):
                p.write_forces([1], [0], [0])
            with self.assertRaisesRegex(CouplingError, r"read_forces\(\) called at a window start; "
                                                       "it belongs after write_state"):
                p.read_forces()
            with self.assertRaisesRegex(CouplingError, r"advance\(\) called at a window start"):
                p.advance(1e-4)
            with self.assertRaisesRegex(CouplingError, "field 'radius' has 2 values"):
                p.write_state(**{**STATE, "radius": [1, 1]})
            p.write_state(**STATE)
            p.read_forces()
            with self.assertRaisesRegex(CouplingError, r"advance\(0.002\) outside \(0, "
                                                       r"max_time_step_size\(\) = 0.001\]"):
                p.advance(2e-3)
            with self.assertRaisesRegex(CouplingError, r"advance\(0\) outside"):
                p.advance(0)
            p.close()
        with self.assertRaisesRegex(CouplingError, "role must be 'fluid' or 'solid'"):
            Participant("x", "structure", "ipc://nowhere", "abc")

    def test_early_finalize_reports_an_error(self):
        def script(fake):
            fake.recv()
            fake.welcome("solid", windows=3)
            _, e = fake.recv()
            self.assertEqual(e.WhichOneof("body"), "error")
            self.assertIn("finalize() before the last window (at window 0)", e.error.reason)

        with TempDir() as d, FakeCoupler(d, script) as fake:
            p = self.participant(fake)
            p.initialize()
            p.finalize()

    def test_an_exception_in_a_with_block_is_reported(self):
        def script(fake):
            fake.recv()
            fake.welcome("fluid", windows=3)
            _, e = fake.recv()
            self.assertEqual(e.error.reason, "RuntimeError: solver diverged")

        with TempDir() as d, FakeCoupler(d, script) as fake:
            with self.assertRaises(RuntimeError):
                with self.participant(fake, "fluid") as p:
                    p.initialize()
                    raise RuntimeError("solver diverged")


class DeadlineAndRefusalTest(unittest.TestCase):
    def participant(self, fake, role="solid", timeout_s=0.3):
        return Participant(f"test_{role}", role, fake.endpoint, "abc123", timeout_s, timeout_s)

    def test_silent_coupler_is_named_after_the_deadline(self):
        with TempDir() as d, FakeCoupler(d, lambda fake: fake.recv()) as fake:
            p = self.participant(fake)
            t0 = time.monotonic()
            with self.assertRaisesRegex(PeerError, r"no Welcome from the coupler at ipc://.* within "
                                                   r"0.3 s; the coupler \(or the fluid behind it\) "
                                                   "is dead or hung"):
                p.initialize()
            self.assertLess(time.monotonic() - t0, 2.0)  # the deadline, not a hang
            p.close()

    def test_heartbeats_extend_the_deadline(self):
        def script(fake):
            fake.recv()
            fake.welcome("fluid", windows=1)
            for _ in range(4):  # 4 x 0.15 s = 0.6 s > the 0.3 s deadline, but never silent
                time.sleep(0.15)
                hb = pb.Envelope()
                hb.heartbeat.time = 0.0
                fake.send("fluid", hb)
            fake.send("fluid", state_envelope(0))

        with TempDir() as d, FakeCoupler(d, script) as fake:
            p = self.participant(fake, "fluid")
            p.initialize()
            self.assertEqual(p.read_state().ids.tolist(), [7, 3, 11])
            p.close()

    def test_advance_sends_heartbeats_while_computing_and_none_after_goodbye(self):
        def script(fake):
            fake.recv()
            fake.welcome("fluid", windows=1, heartbeat_interval_s=0.05)
            # While the fluid waits in read_state() it sends nothing (the coupler is the one
            # that owes it a message).
            with self.assertRaisesRegex(AssertionError, "nothing received"):
                fake.recv(0.2)
            fake.send("fluid", state_envelope(0))
            bodies = []
            while not bodies or bodies[-1] != "goodbye":
                bodies.append(fake.recv()[1].WhichOneof("body"))
            # 10 steps of 30 ms with a 50 ms interval: a heartbeat every second step or so.
            self.assertGreaterEqual(bodies.count("heartbeat"), 3, bodies)
            self.assertEqual(bodies[-2:], ["forces", "goodbye"], bodies)
            with self.assertRaisesRegex(AssertionError, "nothing received"):
                fake.recv(0.2)  # silent after the Goodbye

        with TempDir() as d, FakeCoupler(d, script) as fake:
            p = self.participant(fake, "fluid", 2.0)
            p.initialize()
            self.assertEqual(p.heartbeat_interval_s, 0.05)
            s = p.read_state()
            for _ in range(10):
                time.sleep(0.03)  # "computing"
                p.advance(p.window_size / 10)
            self.assertTrue(p.is_window_complete())
            p.write_forces(s.ids, [0, 0, 0], [0, 0, 0])
            p.finalize()

    def test_the_welcome_deadline_is_connect_timeout(self):
        with TempDir() as d, FakeCoupler(d, lambda fake: fake.recv()) as fake:
            # The other participant may take long to start: the Welcome gets connect_timeout_s,
            # not the (shorter) silence deadline of the exchanges.
            p = Participant("test_solid", "solid", fake.endpoint, "abc123", timeout_s=0.1,
                            connect_timeout_s=0.5)
            t0 = time.monotonic()
            with self.assertRaisesRegex(PeerError, r"no Welcome from the coupler at .* within "
                                                   r"0.5 s; the coupler \(or the fluid behind "
                                                   r"it\) is dead or hung"):
                p.initialize()
            self.assertGreater(time.monotonic() - t0, 0.45)
            self.assertLess(time.monotonic() - t0, 1.5)
            p.close()

    def test_after_welcome_the_couplers_timeout_applies(self):
        def script(fake):
            fake.recv()
            fake.welcome("fluid", windows=1, timeout_s=0.2, heartbeat_interval_s=0.05)
            time.sleep(0.6)

        with TempDir() as d, FakeCoupler(d, script) as fake:
            p = self.participant(fake, "fluid", 5.0)
            p.initialize()
            self.assertEqual(p.timeout_s, 0.2)
            with self.assertRaisesRegex(PeerError, "no InterfaceState from the coupler .* within "
                                                   r"0.2 s; the coupler \(or the solid behind it\)"):
                p.read_state()
            p.close()

    def test_stop_becomes_a_peer_error(self):
        def script(fake):
            fake.recv()
            fake.welcome("fluid", windows=2)
            e = pb.Envelope()
            e.stop.reason = "the solid (s) failed: diverged"
            fake.send("fluid", e)

        with TempDir() as d, FakeCoupler(d, script) as fake:
            p = self.participant(fake, "fluid", 2.0)
            p.initialize()
            with self.assertRaisesRegex(PeerError, "the coupler stopped the run: the solid \\(s\\) "
                                                   "failed: diverged"):
                p.read_state()
            p.close()

    def test_refused_handshake_is_a_coupling_error(self):
        def script(fake):
            fake.recv()
            e = pb.Envelope()
            e.error.participant = "coupler"
            e.error.reason = "case hash abc123 differs from the coupler's 0123"
            fake.send("solid", e)

        with TempDir() as d, FakeCoupler(d, script) as fake:
            p = self.participant(fake, "solid", 2.0)
            with self.assertRaisesRegex(CouplingError, "the coupler refused: case hash abc123 differs"):
                p.initialize()
            p.close()

    def test_wrong_version_wrong_body_wrong_window_and_bad_bytes(self):
        cases = []

        def welcome_with(version):
            def script(fake):
                fake.recv()
                e = pb.Envelope()
                e.welcome.window_size = 1e-3
                e.welcome.end_time = 1e-3
                e.welcome.windows = 1
                fake.send("fluid", e, version=version)
            return script

        def wrong_body(fake):
            fake.recv()
            fake.send("fluid", state_envelope(0))

        def bad_bytes(fake):
            fake.recv()
            fake.send_raw("fluid", b"\xff\xff\xff not protobuf")

        def two_frames(fake):
            fake.recv()
            fake.send_raw("fluid", b"", b"")

        def bad_welcome(fake):
            fake.recv()
            e = pb.Envelope()
            e.welcome.window_size = 0.0
            fake.send("fluid", e)

        cases = [(welcome_with(2), "the coupler speaks protocol 2, this library speaks 1"),
                 (wrong_body, "expected Welcome from the coupler, got InterfaceState"),
                 (bad_bytes, "bytes that are not a valid Envelope"),
                 (two_frames, "more than one frame"),
                 (bad_welcome, "invalid Welcome")]
        for script, pattern in cases:
            with self.subTest(pattern=pattern), TempDir() as d, FakeCoupler(d, script) as fake:
                p = self.participant(fake, "fluid", 2.0)
                with self.assertRaisesRegex(CouplingError, pattern):
                    p.initialize()
                p.close()

        def window_skipped(fake):
            fake.recv()
            fake.welcome("fluid", windows=3)
            fake.send("fluid", state_envelope(1))

        with TempDir() as d, FakeCoupler(d, window_skipped) as fake:
            p = self.participant(fake, "fluid", 2.0)
            p.initialize()
            with self.assertRaisesRegex(CouplingError, "InterfaceState from the coupler: window 1, "
                                                       "expected 0"):
                p.read_state()
            p.close()

    def test_forces_with_other_ids_from_the_coupler_are_refused(self):
        def script(fake):
            fake.recv()
            fake.welcome("solid", windows=1)
            fake.recv()
            fake.send("solid", forces_envelope(0, ids=(7, 3, 12)))

        with TempDir() as d, FakeCoupler(d, script) as fake:
            p = self.participant(fake, "solid", 2.0)
            p.initialize()
            p.write_state(**STATE)
            with self.assertRaisesRegex(CouplingError, "InterfaceForces from the coupler: 'ids' "
                                                       "index 2 is 12 but the state sent id 11"):
                p.read_forces()
            p.close()


if __name__ == "__main__":
    unittest.main()
