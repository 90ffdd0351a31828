"""Helpers of the hostile-input tests: the programs of a build, case files with a chosen
[coupling], raw ZeroMQ peers (a fake coupler ROUTER, fake participant DEALERs) that send
whatever bytes a test wants, and a process runner that keeps the output and refuses to hang.

ctest sets SPHDEM_BUILD (the build directory) and SPHDEM_PROTO_PYTHON (its generated
coupling_pb2); PYTHONPATH holds python/ for sphdem_coupling._proto."""
from __future__ import annotations

import os
import re
import shutil
import signal
import subprocess
import tempfile
import time

import zmq

from sphdem_coupling._proto import pb

# The exit codes of common/ExitCodes.hpp (README, "Exit codes"): a test names the one it expects.
SUCCESS, RUN_FAILURE, INPUT_ERROR, PEER_FAILURE, CHECK_FAILED = 0, 1, 2, 3, 4

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
BUILD = os.environ.get("SPHDEM_BUILD", os.path.join(ROOT, "build"))
GATE = os.path.join(ROOT, "tests", "integration", "gate_tiny.toml")

PROGRAMS = {
    "coupler": os.path.join(BUILD, "coupler", "coupler"),
    "fluid": os.path.join(BUILD, "fluid_sph", "fluid_sph"),
    "solid": os.path.join(BUILD, "solid_dem", "solid_dem"),
}

#: A participant's state, three discs at the gate's foot (inside the fluid's domain).
STATE = dict(ids=[1, 2, 3], x=[0.1, 0.1, 0.1], y=[0.001, 0.002, 0.003], vx=[0.0] * 3,
             vy=[0.0] * 3, radius=[0.000469] * 3)


def case_text(coupling: str, base: str = GATE) -> str:
    """`base` with its [coupling] section replaced by `coupling` (the keys, one per line)."""
    with open(base) as f:
        text = f.read()
    new = "[coupling]\n" + coupling.strip() + "\n\n"
    out, n = re.subn(r"\[coupling\]\n(?:(?!\n\[).)*\n\n", lambda m: new, text, count=1,
                     flags=re.S)
    assert n == 1, "no [coupling] section in " + base
    return out


def write_case(directory: str, coupling: str, name: str = "case.toml") -> str:
    path = os.path.join(directory, name)
    with open(path, "w") as f:
        f.write(case_text(coupling))
    return path


class Process:
    """A program of the build, its stdout and stderr together in a file."""

    def __init__(self, program: str, *args: str, directory: str):
        self.log_path = os.path.join(directory, f"{program}_{time.monotonic_ns()}.out")
        self._log = open(self.log_path, "w")
        self.process = subprocess.Popen([PROGRAMS[program], *args], stdout=self._log,
                                        stderr=subprocess.STDOUT)

    def wait(self, timeout: float = 30.0) -> int:
        """The exit status; kills the process and fails if it has not ended by `timeout`."""
        try:
            return self.process.wait(timeout)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
            raise AssertionError(f"{self.process.args[0]} did not exit within {timeout} s "
                                 f"(a hang); output:\n{self.output()}") from None

    def output(self) -> str:
        self._log.flush()
        with open(self.log_path, errors="replace") as f:
            return f.read()

    def kill(self) -> None:
        if self.process.poll() is None:
            self.process.kill()
            self.process.wait()
        self._log.close()


def run(program: str, *args: str, directory: str, timeout: float = 30.0) -> tuple[int, str]:
    p = Process(program, *args, directory=directory)
    try:
        return p.wait(timeout), p.output()
    finally:
        p.kill()


def envelope(body: str, version: int = 1, sequence: int = 1, **fields):
    """An Envelope whose `body` ("hello", "state", ...) has `fields` (lists extend)."""
    e = pb.Envelope(protocol_version=version, sequence=sequence)
    m = getattr(e, body)
    m.SetInParent()
    for k, v in fields.items():
        if isinstance(v, (list, tuple)):
            getattr(m, k).extend(v)
        else:
            setattr(m, k, v)
    return e


def state_fields(window: int = 0, **override):
    f = dict(window=window, time=0.0, **{k: list(v) for k, v in STATE.items()})
    f.update(override)
    return f


def forces_fields(window: int = 0, ids=None, **override):
    ids = list(STATE["ids"] if ids is None else ids)
    f = dict(window=window, time=0.0, ids=ids, fx=[0.0] * len(ids), fy=[0.0] * len(ids))
    f.update(override)
    return f


def welcome_fields(windows: int = 100, window_size: float = 4e-5, **override):
    f = dict(window_size=window_size, start_time=0.0, end_time=windows * window_size,
             windows=windows, scheme="serial_explicit", timeout_s=5.0,
             heartbeat_interval_s=0.5)
    f.update(override)
    return f


class Peer:
    """A raw ZeroMQ socket: a ROUTER that binds (the fake coupler) or a DEALER that connects
    with a routing id (a fake participant). It sends exactly the frames it is given."""

    def __init__(self, endpoint: str, routing_id: str | bytes | None = None):
        self.context = zmq.Context()
        self.router = routing_id is None
        self.socket = self.context.socket(zmq.ROUTER if self.router else zmq.DEALER)
        self.socket.setsockopt(zmq.LINGER, 0)
        if self.router:
            self.socket.bind(endpoint)
        else:
            rid = routing_id.encode() if isinstance(routing_id, str) else routing_id
            self.socket.setsockopt(zmq.ROUTING_ID, rid)
            self.socket.connect(endpoint)
        self.sequence = 0
        # The fake coupler: a role's routing id as its participant chose it ("solid.3f9a...",
        # proto/README.md section 1), so a test can send `to="solid"`.
        self.routing_ids: dict[str, str] = {}

    def send_frames(self, *frames: bytes, to: str | None = None) -> None:
        to = self.routing_ids.get(to, to) if to is not None else None
        head = [to.encode()] if self.router else []
        self.socket.send_multipart(head + list(frames))

    def send(self, e, to: str | None = None, stamp: bool = True) -> None:
        """Sends Envelope `e`; `stamp` gives it this peer's next sequence number."""
        if stamp:
            self.sequence += 1
            e.sequence = self.sequence
        self.send_frames(e.SerializeToString(), to=to)

    def recv(self, timeout: float = 30.0):
        """(routing id or None, Envelope); AssertionError after `timeout`."""
        if not self.socket.poll(int(timeout * 1000)):
            raise AssertionError(f"nothing received within {timeout} s")
        frames = self.socket.recv_multipart()
        who = frames[0].decode(errors="replace") if self.router else None
        if who:
            role = who.split(".", 1)[0]
            if role in ("fluid", "solid") and who != role:
                self.routing_ids[role] = who
        e = pb.Envelope()
        e.ParseFromString(frames[-1])
        return who, e

    def recv_body(self, body: str, timeout: float = 30.0):
        """The next Envelope that is not a Heartbeat; AssertionError unless its body is `body`."""
        deadline = time.monotonic() + timeout
        while True:
            who, e = self.recv(max(0.05, deadline - time.monotonic()))
            kind = e.WhichOneof("body")
            if kind == "heartbeat":
                continue
            if kind != body:
                raise AssertionError(f"expected {body}, got {kind}: {e}")
            return who, e

    def close(self) -> None:
        self.socket.close()
        self.context.term()


class TempDir:
    def __enter__(self) -> str:
        self.path = tempfile.mkdtemp(prefix="sphdem_hostile_")
        return self.path

    def __exit__(self, *exc) -> None:
        shutil.rmtree(self.path, ignore_errors=True)


def assert_clean_exit(test, code: int, expected: int, output: str) -> None:
    """`code` is the program's documented error status, not a signal (a crash)."""
    if code < 0:
        test.fail(f"killed by signal {signal.Signals(-code).name}; output:\n{output}")
    test.assertEqual(code, expected, output)
    for crash in ("AddressSanitizer", "runtime error:", "terminate called", "Segmentation"):
        test.assertNotIn(crash, output)
