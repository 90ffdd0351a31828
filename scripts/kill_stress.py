#!/usr/bin/python3
"""kill -9 one process of the coupled stack at a random moment, many times, and check what the
issue asks: the other two stop by themselves, and every frame of every HDF5 file reads back.

  scripts/kill_stress.py [--trials 20] [--build build] [--seed 1] [--out runs/kill_stress]

Uses the small gate case of the integration tests (tests/integration/gate_tiny.toml) made long
enough never to finish, with frames every 0.5 ms, so kills often land near a frame write. Prints
one line per trial and a summary; exits 1 if any trial left a survivor running for more than
timeout + 1.5 s or an unreadable frame."""
import argparse
import os
import random
import shutil
import signal
import subprocess
import sys
import time

import h5py

import h5frames

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TIMEOUT = 2.0


def alive(pid):
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:  # gone (ENOENT, or ESRCH while reading)
        return False


def readable(path):
    """Frames that read back completely, or an error string."""
    try:
        with h5py.File(path, "r") as f:
            group = f["frames"] if "frames" in f else f["windows"]
            n = 0
            for name in group:
                obj = group[name]
                items = ([d for _, d in h5frames.datasets(obj)] if isinstance(obj, h5py.Group)
                         else [obj])
                for ds in items:
                    ds[()]
                n += 1
            return n
    except Exception as e:  # noqa: BLE001 - any failure to read is the finding
        return f"unreadable: {e}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--trials", type=int, default=20)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default=os.path.join(ROOT, "runs", "kill_stress"))
    a = ap.parse_args()
    rng = random.Random(a.seed)
    os.makedirs(a.out, exist_ok=True)
    text = open(os.path.join(ROOT, "tests", "integration", "gate_tiny.toml")).read()
    text = text.replace("end_time = 0.004", "end_time = 1.0", 1)
    text = text.replace("timeout = 10.0\n", f"timeout = {TIMEOUT}\nheartbeat_interval = 0.25\n", 1)
    text = text.replace("frame_interval = 0.001", "frame_interval = 0.0005", 1)
    case = os.path.join(a.out, "case.toml")
    open(case, "w").write(text)
    failures, worst = 0, 0.0
    for trial in range(a.trials):
        victim = rng.choice(["coupler", "fluid", "solid"])
        delay = rng.uniform(1.0, 6.0)
        out = os.path.join(a.out, f"t{trial:02d}")
        shutil.rmtree(out, ignore_errors=True)
        env = dict(os.environ, SPHDEM_STOP_GRACE="30")
        p = subprocess.Popen([os.path.join(ROOT, "scripts", "run_coupled.sh"), case, "--out", out,
                              "--build", a.build], stdout=subprocess.DEVNULL,
                             stderr=subprocess.PIPE, text=True, env=env)
        pids_file = os.path.join(out, "pids")
        while not os.path.exists(pids_file):
            time.sleep(0.02)
        time.sleep(0.2)
        pids = {k: int(v) for k, v in (l.strip().split("=") for l in open(pids_file) if "=" in l)}
        time.sleep(delay)
        t0 = time.monotonic()
        os.kill(pids[victim], signal.SIGKILL)
        others = [k for k in pids if k != victim]
        stop = {}
        while len(stop) < len(others) and time.monotonic() - t0 < 30:
            for k in others:
                if k not in stop and not alive(pids[k]):
                    stop[k] = time.monotonic() - t0
            time.sleep(0.01)
        _, err = p.communicate(timeout=60)
        files = {n: readable(os.path.join(out, n)) for n in ("fluid.h5", "solid.h5", "coupling.h5")}
        slow = max(stop.values()) if len(stop) == len(others) else float("inf")
        worst = max(worst, slow)
        ok = (slow < TIMEOUT + 1.5 and p.returncode != 0 and f"the {victim} was killed" in err
              and all(isinstance(v, int) for v in files.values()))
        failures += not ok
        print(f"trial {trial:2d}: kill -9 {victim:7s} after {delay:4.2f} s: others stopped in "
              f"{slow:4.2f} s, script exit {p.returncode}, frames {files} {'ok' if ok else 'FAILED'}",
              flush=True)
    print(f"{a.trials} trials, {failures} failed; slowest stop {worst:.2f} s (timeout {TIMEOUT} s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
