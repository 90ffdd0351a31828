#!/usr/bin/python3
"""Shared helpers for the fluid validation scripts: running fluid_sph, reading its frames."""
import json
import os
import subprocess
import sys
import time

import h5py
import numpy as np

import h5frames

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def fluid_binary():
    exe = os.environ.get("FLUID_SPH", os.path.join(ROOT, "build", "fluid_sph", "fluid_sph"))
    if not os.path.exists(exe):
        sys.exit(f"{exe} not found: build first (scripts/build.sh) or set FLUID_SPH")
    return exe


def run_case(config, out_dir, threads, end_time=None):
    """Runs fluid_sph on configs/<config>.toml into out_dir; returns its summary.json."""
    config_dir = os.environ.get("FLUID_CONFIG_DIR", os.path.join(ROOT, "configs"))
    cmd = [fluid_binary(), os.path.join(config_dir, config + ".toml"), "--out", out_dir,
           "--threads", str(threads), "--log-level", "warn"]
    if end_time is not None:
        cmd += ["--end-time", str(end_time)]
    t0 = time.time()
    print(f"  running {config} ...", flush=True)
    subprocess.run(cmd, check=True)
    with open(os.path.join(out_dir, "summary.json")) as f:
        s = json.load(f)
    print(f"  {config}: {s['particles']} particles, {s['steps']} steps, {time.time() - t0:.1f} s")
    return s


class Frames:
    """The frames of a fluid.h5, each as a dict of arrays sorted by particle id."""

    def __init__(self, path):
        self.f = h5py.File(path, "r")
        self.names = sorted(self.f["frames"].keys())
        self.times = np.array([self.f["frames"][n].attrs["time"] for n in self.names])

    def frame(self, k):
        g = self.f["frames"][self.names[k]]
        a = h5frames.frame_arrays(g)  # the blocks (fluid, walls, structure) together
        ids = a["id"]
        o = np.argsort(ids)
        d = {"id": ids[o], "time": float(g.attrs["time"])}
        pos = a["position"]
        vel = a["velocity"]
        d["x"], d["y"] = pos[o, 0], pos[o, 1]
        d["vx"], d["vy"] = vel[o, 0], vel[o, 1]
        for name in ("density", "pressure", "kind"):
            d[name] = a[name][o]
        return d

    def nearest(self, t):
        return int(np.argmin(np.abs(self.times - t)))
