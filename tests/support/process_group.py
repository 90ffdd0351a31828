"""Processes the tests start, each the leader of a session and process group of its own, so that
a test that gives up on one (a timeout, a failed assertion, an interrupt) kills the whole group
and reaps it. Killing only the process started would orphan what it started:
scripts/run_coupled.sh's coupler, fluid_sph, solid_dem (and its `tail -F`), replay.sh's coupler.

Import it from a test with the tests/support directory on sys.path:

    sys.path.insert(0, os.path.join(ROOT, "tests", "support"))
    import process_group
"""
from __future__ import annotations

import contextlib
import os
import signal
import subprocess
from typing import Iterator


def kill_group(process: subprocess.Popen) -> None:
    """SIGKILL to every process left in `process`'s group, then reaps `process`.

    The group's id is the leader's pid, which Linux gives no new process while the leader is
    unreaped or any member of its group is alive: while there is anything to kill, the signal
    reaches this group only."""
    try:
        os.killpg(process.pid, signal.SIGKILL)
    except ProcessLookupError:  # the group has ended
        pass
    process.wait()


@contextlib.contextmanager
def started(cmd, **popen_args) -> Iterator[subprocess.Popen]:
    """subprocess.Popen(cmd, **popen_args) in a new session; when the block is left, however it
    is left, whatever is still running in the group is killed, the leader reaped and its pipes
    closed. A block that waits for the process itself (communicate, wait) leaves nothing to
    kill, unless the leader left children behind."""
    with subprocess.Popen(cmd, start_new_session=True, **popen_args) as process:
        try:
            yield process
        finally:
            kill_group(process)


def run(cmd, timeout: float, **popen_args) -> subprocess.CompletedProcess:
    """subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, ...), the command in
    a group of its own: on a timeout the whole group is killed and reaped, and TimeoutExpired
    carries the output so far."""
    with started(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                 **popen_args) as process:
        try:
            stdout, stderr = process.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            kill_group(process)
            stdout, stderr = process.communicate()  # the group is gone: the pipes end
            raise subprocess.TimeoutExpired(cmd, timeout, stdout, stderr) from None
    return subprocess.CompletedProcess(cmd, process.returncode, stdout, stderr)
