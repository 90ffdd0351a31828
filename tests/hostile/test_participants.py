#!/usr/bin/python3
"""solid_dem --coupled and fluid_sph --coupled against a fake coupler that sends them malformed,
truncated, oversized, out-of-order, wrong-version and non-finite messages. Each must refuse the
message with an error that names it, tell the coupler (an Error envelope, best effort), and
exit with its error status — never crash, never hang."""
import math
import os
import unittest

from hostile import (INPUT_ERROR, PEER_FAILURE, RUN_FAILURE, Peer, Process, TempDir,
                     assert_clean_exit, envelope, forces_fields, state_fields, welcome_fields,
                     write_case)

# A CouplingError (a peer's message refused) is a peer failure: both programs exit 3.
PEER_ERROR = PEER_FAILURE


class FakeCouplerTest(unittest.TestCase):
    def start(self, d, side):
        endpoint = "ipc://" + os.path.join(d, "fake.ipc")
        case = write_case(d, f'window = 4.0e-5\nendpoint = "{endpoint}"\ntimeout = 3.0\n'
                             'connect_timeout = 30.0\n')
        coupler = Peer(endpoint)
        proc = Process("fluid" if side == "fluid" else "solid", case, "--coupled", "--out",
                       os.path.join(d, "run"), "--threads", "1", directory=d)
        who, hello = coupler.recv_body("hello", timeout=60)
        # The role, then a unique suffix (proto/README.md section 1).
        self.assertRegex(who, rf"^{side}\.[0-9a-f]{{16}}$")
        return coupler, proc

    def refused(self, side, script, expected, code=PEER_ERROR, error_reply=True):
        """Runs `script(coupler)` after the side's Hello; the side must exit `code` with
        `expected` in its output (and in the Error it sends back)."""
        with TempDir() as d:
            coupler, proc = self.start(d, side)
            try:
                script(coupler)
                status = proc.wait(60)
                out = proc.output()
                assert_clean_exit(self, status, code, out)
                self.assertIn(expected, out)
                if error_reply:
                    _, err = coupler.recv_body("error", timeout=5)
                    self.assertIn(expected, err.error.reason)
            finally:
                proc.kill()
                coupler.close()
            return out

    # ---- the handshake ------------------------------------------------------------------

    def test_garbage_instead_of_welcome(self):
        for side in ("solid", "fluid"):
            with self.subTest(side=side):
                self.refused(side, lambda c: c.send_frames(b"\xff\xff\xff\xff", to=side),
                             "malformed message from the coupler: 4 bytes that are not a "
                             "valid Envelope")

    def test_truncated_welcome(self):
        data = envelope("welcome", **welcome_fields()).SerializeToString()
        self.refused("solid", lambda c: c.send_frames(data[:-3], to="solid"),
                     f"malformed message from the coupler: {len(data) - 3} bytes that are not "
                     "a valid Envelope")

    def test_two_frames(self):
        data = envelope("welcome", **welcome_fields()).SerializeToString()
        self.refused("solid", lambda c: c.send_frames(data, b"more", to="solid"),
                     "malformed message from the coupler: more than one frame")

    def test_oversized_message(self):
        # 64 MiB + 1 byte: one byte over the limit of kMaxMessageBytes (Channel.hpp).
        big = b"\x00" * ((64 << 20) + 1)
        self.refused("solid", lambda c: c.send_frames(big, to="solid"),
                     "message too large from the coupler: 67108865 bytes, more than the limit "
                     "of 64 MiB")

    def test_wrong_protocol_version(self):
        self.refused("fluid", lambda c: c.send(envelope("welcome", version=7, **welcome_fields()),
                                                to="fluid"),
                     "the coupler speaks protocol 7, this library speaks 1")

    def test_forces_before_welcome(self):
        self.refused("solid", lambda c: c.send(envelope("forces", **forces_fields()), to="solid"),
                     "expected Welcome from the coupler, got InterfaceForces")

    def test_sequence_out_of_order(self):
        def script(c):
            w = envelope("welcome", **welcome_fields())
            w.sequence = 5
            c.send(w, to="fluid", stamp=False)
            st = envelope("state", **state_fields())
            st.sequence = 4  # sent after 5: repeated or reordered
            c.send(st, to="fluid", stamp=False)
        self.refused("fluid", script, "message out of order from the coupler: InterfaceState has "
                                      "sequence 4 but the previous message had 5 (it must be "
                                      "larger, counting from 1)")

    def test_sequence_zero(self):
        def script(c):
            w = envelope("welcome", **welcome_fields())
            w.sequence = 0
            c.send(w, to="solid", stamp=False)
        self.refused("solid", script, "message out of order from the coupler: Welcome has "
                                      "sequence 0 but the previous message had 0")

    def test_invalid_welcome_fields(self):
        cases = [
            (dict(window_size=math.nan), "'window_size' is nan; it must be finite"),
            (dict(end_time=math.inf), "'end_time' is inf; it must be finite"),
            (dict(window_size=-1.0), "'window_size' is -1; it must be > 0"),
            (dict(end_time=0.0), "'end_time' 0 is not after 'start_time' 0"),
            (dict(windows=10 ** 12), "'windows' is 1000000000000 but (end_time - start_time) / "
                                     "window_size = 100"),
            (dict(windows=0), "'windows' is 0"),
            (dict(timeout_s=1e300), "'timeout_s' is 1.0000000000000001e+300; it must be in "
                                    "[0, 10000000] s"),
            (dict(heartbeat_interval_s=-math.inf), "'heartbeat_interval_s' is -inf"),
            (dict(scheme="implicit"), "'scheme' is \"implicit\"; this library speaks "
                                      "\"serial_explicit\", \"parallel_explicit\""),
        ]
        for override, expected in cases:
            with self.subTest(override=override):
                fields = welcome_fields()  # 100 windows of 40 us
                fields.update(override)
                self.refused("solid", lambda c: c.send(envelope("welcome", **fields), to="solid"),
                             "invalid Welcome from the coupler: " + expected)

    def test_error_and_stop_from_the_coupler(self):
        self.refused("solid", lambda c: c.send(envelope("error", participant="coupler",
                                                        reason="case hash differs"), to="solid"),
                     "the coupler refused: case hash differs")
        self.refused("fluid", lambda c: c.send(envelope("stop", reason="operator"), to="fluid"),
                     "the coupler stopped the run: operator")

    # ---- inside a window: the fluid gets a hostile InterfaceState ------------------------

    def fluid_gets(self, state, expected, code=PEER_ERROR):
        def script(c):
            c.send(envelope("welcome", **welcome_fields()), to="fluid")
            c.send(envelope("state", **state), to="fluid")
        return self.refused("fluid", script, expected, code)

    def test_fluid_refuses_non_finite_state(self):
        self.fluid_gets(state_fields(x=[0.1, math.nan, 0.1]),
                        "InterfaceState from the coupler: field 'x' of particle id 2 (index 1) "
                        "is nan; values must be finite")
        self.fluid_gets(state_fields(vy=[0.0, 0.0, -math.inf]),
                        "field 'vy' of particle id 3 (index 2) is -inf")
        self.fluid_gets(state_fields(time=math.inf), "InterfaceState from the coupler: 'time' "
                                                     "is inf; it must be finite")

    def test_fluid_refuses_duplicate_ids_and_short_arrays(self):
        self.fluid_gets(state_fields(ids=[1, 2, 1]),
                        "InterfaceState from the coupler: particle id 1 appears more than once "
                        "in 'ids'")
        self.fluid_gets(state_fields(radius=[0.000469] * 2),
                        "field 'radius' has 2 values but 'ids' has 3; all arrays must be of "
                        "equal length")
        self.fluid_gets(state_fields(radius=[0.000469, 0.0, 0.000469]),
                        "'radius' of particle id 2 is 0; radii must be > 0")

    def test_fluid_refuses_a_state_for_another_window(self):
        self.fluid_gets(state_fields(window=3), "InterfaceState from the coupler: window 3, "
                                                "expected 0")

    def test_fluid_refuses_particles_far_outside_its_domain(self):
        # Finite, but 1e12 m away: it would blow up the cell grid. The fluid names it.
        self.fluid_gets(state_fields(x=[0.1, 1e12, 0.1]),
                        "structure particle id 2 at (1e+12, 0.002) is outside the fluid's "
                        "domain", code=INPUT_ERROR)
        self.fluid_gets(state_fields(vx=[0.0, 0.0, 1e200]),
                        "structure particle id 3 moves at 1e+200 m/s", code=INPUT_ERROR)

    # ---- inside a window: the solid gets hostile InterfaceForces -------------------------

    def solid_gets(self, forces, expected, code=PEER_ERROR):
        def script(c):
            c.send(envelope("welcome", **welcome_fields()), to="solid")
            _, s = c.recv_body("state")
            f = forces(list(s.state.ids))
            c.send(f if hasattr(f, "SerializeToString") else envelope("forces", **f), to="solid")
        return self.refused("solid", script, expected, code)

    def test_solid_refuses_forces_for_other_ids(self):
        self.solid_gets(lambda ids: forces_fields(ids=[ids[0] + 1000] + ids[1:]),
                        "InterfaceForces from the coupler: 'ids' index 0 is ")
        self.solid_gets(lambda ids: forces_fields(ids=ids[:-1]),
                        "InterfaceForces from the coupler: ")

    def test_solid_refuses_non_finite_forces(self):
        self.solid_gets(lambda ids: forces_fields(ids=ids, fx=[math.nan] * len(ids)),
                        "InterfaceForces from the coupler: field 'fx' of particle id ")
        self.solid_gets(lambda ids: forces_fields(ids=ids, reaction_y=math.inf),
                        "'reaction_x'/'reaction_y' must be finite")
        self.solid_gets(lambda ids: forces_fields(ids=ids, fy=[0.0] * (len(ids) - 1)),
                        "field 'fy' has ")

    def test_solid_stops_on_finite_but_huge_forces(self):
        # 1e300 N passes the finiteness check; it flings the discs 1e280 m away within a step.
        # The solid names the particle before its contact grid asks for 1e570 cells.
        out = self.solid_gets(lambda ids: forces_fields(ids=ids, fx=[1e300] * len(ids)),
                              "it was flung away (non-finite or huge external forces",
                              code=RUN_FAILURE)  # the solid's own run blew up (NumericalError)
        self.assertRegex(out, r"solid: particle \d+ is at \(")

    def test_solid_refuses_forces_out_of_order(self):
        self.solid_gets(lambda ids: forces_fields(window=7, ids=ids),
                        "InterfaceForces from the coupler: window 7, expected 0")
        self.solid_gets(lambda ids: envelope("welcome", **welcome_fields()),
                        "expected InterfaceForces from the coupler, got Welcome")


if __name__ == "__main__":
    unittest.main()
