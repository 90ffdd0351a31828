#!/usr/bin/python3
"""The real coupler against fake participants (raw DEALERs) that send it malformed, truncated,
oversized, wrong-version, out-of-order and non-finite messages and unknown or duplicate ids.
Each must be refused with an error that names the sender and the field, the other participant
told to stop, and the coupler must exit 3 (a peer failure) — never crash, never hang."""
import math
import os
import time
import unittest

from hostile import (PEER_FAILURE, STATE, Peer, Process, TempDir, assert_clean_exit, envelope,
                     forces_fields, state_fields, write_case)

COUPLER_ERROR = PEER_FAILURE  # a peer broke the protocol
COUPLING = "window = 4.0e-5\ntimeout = 3.0\nconnect_timeout = 20.0\n"


class HostileParticipantsTest(unittest.TestCase):
    def setUp(self):
        self._dir = TempDir()
        self.dir = self._dir.__enter__()
        self.run_dir = os.path.join(self.dir, "run")
        self.endpoint = "ipc://" + os.path.join(self.run_dir, "coupler.ipc")
        case = write_case(self.dir, COUPLING)
        with open(case) as f:
            self.case_hash = fnv1a(f.read())
        self.coupler = Process("coupler", case, "--out", self.run_dir, directory=self.dir)
        self.peers = []

    def tearDown(self):
        self.coupler.kill()
        for p in self.peers:
            p.close()
        self._dir.__exit__(None, None, None)

    def peer(self, routing_id):
        p = Peer(self.endpoint, routing_id)
        self.peers.append(p)
        return p

    def hello(self, side, **override):
        fields = dict(participant=f"fake_{side}", role=1 if side == "fluid" else 2,
                      case_hash=self.case_hash, program="test_coupler.py")
        fields.update(override)
        return envelope("hello", **fields)

    def both_welcomed(self):
        fluid, solid = self.peer("fluid"), self.peer("solid")
        fluid.send(self.hello("fluid"))
        solid.send(self.hello("solid"))
        fluid.recv_body("welcome")
        solid.recv_body("welcome")
        return fluid, solid

    def refused(self, expected, stopped=()):
        """The coupler exits 3 (a peer failure) with `expected` in its log; each peer in `stopped` got a Stop
        with the same reason."""
        status = self.coupler.wait(30)
        out = self.coupler.output()
        assert_clean_exit(self, status, COUPLER_ERROR, out)
        self.assertIn(expected, out)
        for p in stopped:
            _, stop = p.recv_body("stop", timeout=5)
            self.assertIn(expected, stop.stop.reason)
        return out

    # ---- the handshake ------------------------------------------------------------------

    def test_garbage_bytes(self):
        solid = self.peer("solid")
        solid.send(self.hello("solid"))
        time.sleep(0.5)  # the solid's Hello first, so that it is connected and told to stop
        self.peer("fluid").send_frames(b"\x0a\xff\xff\xff\xff")
        self.refused("malformed message from the fluid: 5 bytes that are not a valid Envelope",
                     stopped=[solid])

    def test_truncated_hello(self):
        data = self.hello("fluid").SerializeToString()
        self.peer("fluid").send_frames(data[:len(data) // 2])
        self.refused(f"malformed message from the fluid: {len(data) // 2} bytes that are not a "
                     "valid Envelope")

    def test_oversized_message(self):
        self.peer("solid").send_frames(b"\x00" * ((64 << 20) + 1))
        self.refused("message too large from the solid: 67108865 bytes, more than the limit of "
                     "64 MiB")

    def test_two_frames(self):
        self.peer("fluid").send_frames(self.hello("fluid").SerializeToString(), b"x")
        self.refused("malformed message from the fluid: more than one frame")

    def test_wrong_protocol_version(self):
        fluid = self.peer("fluid")
        e = self.hello("fluid")
        e.protocol_version = 2
        fluid.send(e)
        _, err = fluid.recv_body("error", timeout=10)
        self.assertIn("protocol version 2 is not supported; this coupler speaks version 1",
                      err.error.reason)
        self.refused("refused the fluid: protocol version 2 is not supported")

    def test_heartbeat_first(self):
        self.peer("solid").send(envelope("heartbeat"))
        self.refused("refused the solid: the first message must be Hello, got Heartbeat")

    def test_empty_frame(self):
        # Zero bytes parse as an Envelope with every field unset: version 0.
        self.peer("fluid").send_frames(b"")
        self.refused("refused the fluid: protocol version 0 is not supported")

    def test_empty_envelope(self):
        e = envelope("heartbeat")
        e.ClearField("heartbeat")
        self.peer("fluid").send(e)
        self.refused("refused the fluid: the first message must be Hello, got an empty Envelope")

    def test_unknown_routing_id(self):
        self.peer("gas").send(self.hello("fluid"))
        self.refused("refused the gas: role 'fluid' does not match the connection's routing id "
                     "'gas' (must be 'fluid' or 'solid')")

    def test_unspecified_role(self):
        self.peer("solid").send(self.hello("solid", role=0))
        self.refused("role 'unspecified' does not match the connection's routing id 'solid'")

    def test_duplicate_hello(self):
        fluid = self.peer("fluid")
        fluid.send(self.hello("fluid"))
        fluid.send(self.hello("fluid"))
        self.refused("refused the fluid: a fluid participant is already connected")

    def test_a_second_fluid_is_refused_and_the_run_goes_on(self):
        # Routing ids with suffixes, as our libraries make them: the second fluid is a
        # connection of its own, answered with an Error; its Error back is not heard; the first
        # fluid and the solid are welcomed.
        first, second = self.peer("fluid.a1"), self.peer("fluid.b2")
        first.send(self.hello("fluid"))
        time.sleep(0.2)  # the first fluid's Hello is in first
        second.send(self.hello("fluid", participant="intruder"))
        _, err = second.recv_body("error", timeout=10)
        self.assertIn("this run already has its fluid, fake_fluid (test_coupler.py); a second "
                      "fluid is refused", err.error.reason)
        second.send(envelope("error", participant="intruder", reason="refused"))
        solid = self.peer("solid.c3")
        solid.send(self.hello("solid"))
        first.recv_body("welcome", timeout=10)
        solid.recv_body("welcome", timeout=10)
        self.assertIsNone(self.coupler.process.poll(), "the coupler must go on")

    def test_repeated_sequence_number(self):
        fluid = self.peer("fluid")
        fluid.send(self.hello("fluid"))
        fluid.send(self.hello("fluid"), stamp=False)  # sequence 1 again
        self.refused("message out of order from the fluid: Hello has sequence 1 but the "
                     "previous message had 1 (it must be larger")

    # ---- inside a window -----------------------------------------------------------------

    def solid_sends(self, state, expected):
        fluid, solid = self.both_welcomed()
        solid.send(envelope("state", **state))
        self.refused(expected, stopped=[fluid])

    def test_non_finite_state(self):
        self.solid_sends(state_fields(x=[0.1, math.nan, 0.1]),
                         "InterfaceState from the solid (fake_solid): field 'x' of particle id 2 "
                         "(index 1) is nan; values must be finite")

    def test_infinite_velocity(self):
        self.solid_sends(state_fields(vx=[math.inf, 0.0, 0.0]),
                         "field 'vx' of particle id 1 (index 0) is inf")

    def test_duplicate_ids(self):
        self.solid_sends(state_fields(ids=[4, 4, 5]),
                         "InterfaceState from the solid (fake_solid): particle id 4 appears more "
                         "than once in 'ids'")

    def test_truncated_arrays(self):
        self.solid_sends(state_fields(y=[0.0]), "field 'y' has 1 values but 'ids' has 3")

    def test_state_for_another_window(self):
        self.solid_sends(state_fields(window=4),
                         "InterfaceState from the solid is for window 4, expected 0")

    def test_state_at_another_time(self):
        # Window 0 starts at t = 0; a state that says 1 s was accepted silently before.
        self.solid_sends(state_fields(time=1.0),
                         "InterfaceState from the solid (fake_solid) for window 0 has time 1 s, "
                         "expected 0 s")

    def test_forces_from_the_solid_out_of_order(self):
        fluid, solid = self.both_welcomed()
        solid.send(envelope("forces", **forces_fields()))
        self.refused("expected InterfaceState from the solid, got InterfaceForces (messages out "
                     "of order)", stopped=[fluid])

    def test_fluid_speaks_out_of_turn(self):
        fluid, solid = self.both_welcomed()
        fluid.send(envelope("state", **state_fields()))
        self.refused("unexpected InterfaceState from the fluid while waiting for InterfaceState "
                     "from the solid", stopped=[solid])

    def test_wrong_protocol_version_mid_run(self):
        fluid, solid = self.both_welcomed()
        solid.send(envelope("state", version=3, **state_fields()))
        self.refused("coupler: the solid sent protocol version 3, expected 1", stopped=[fluid])

    def test_goodbye_before_the_last_window(self):
        fluid, solid = self.both_welcomed()
        solid.send(envelope("goodbye", participant="fake_solid"))
        self.refused("expected InterfaceState from the solid, got Goodbye (messages out of "
                     "order)", stopped=[fluid])

    def test_a_stranger_mid_run(self):
        fluid, solid = self.both_welcomed()
        self.peer("gas").send(envelope("state", **state_fields()))
        self.refused("unexpected InterfaceState from the gas while waiting for InterfaceState "
                     "from the solid", stopped=[fluid, solid])

    def fluid_answers(self, forces, expected):
        fluid, solid = self.both_welcomed()
        solid.send(envelope("state", **state_fields()))
        fluid.recv_body("state")
        fluid.send(envelope("forces", **forces))
        self.refused(expected, stopped=[solid])

    def test_forces_for_unknown_ids(self):
        self.fluid_answers(forces_fields(ids=[1, 99, 3]),
                           "InterfaceForces from the fluid (fake_fluid): 'ids' index 1 is 99 but "
                           "the state sent id 2 there")

    def test_forces_for_fewer_ids(self):
        self.fluid_answers(forces_fields(ids=STATE["ids"][:2]),
                           "InterfaceForces from the fluid (fake_fluid): 2 ids, but the "
                           "InterfaceState of window 0 had 3")

    def test_non_finite_forces(self):
        self.fluid_answers(forces_fields(fy=[0.0, -math.inf, 0.0]),
                           "InterfaceForces from the fluid (fake_fluid): field 'fy' of particle "
                           "id 2 (index 1) is -inf")

    def test_non_finite_reaction(self):
        self.fluid_answers(forces_fields(reaction_x=math.nan),
                           "'reaction_x'/'reaction_y' must be finite")

    def test_forces_for_another_window(self):
        self.fluid_answers(forces_fields(window=1),
                           "InterfaceForces from the fluid is for window 1, expected 0")


def fnv1a(text: str) -> str:
    h = 14695981039346656037
    for b in text.encode():
        h = ((h ^ b) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return f"{h:016x}"


if __name__ == "__main__":
    unittest.main()
