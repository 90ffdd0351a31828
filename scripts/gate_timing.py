#!/usr/bin/python3
"""Where the wall time of a coupled run went: fluid compute, solid compute, coupling.

    /usr/bin/python3 scripts/gate_timing.py RUN_DIR [RUN_DIR ...] [--json FILE]

Reads RUN_DIR/coupling.h5 (the per-window columns fluid_compute_s, fluid_wait_s,
solid_compute_s, solid_wait_s, coupler_relay_s the coupler records, and the participants' totals
from their Goodbye as attributes) and RUN_DIR/coupler.log (time stamps: the wall time from both
sides connected to the end of the last window). The serial-explicit scheme runs the two solvers
one after the other, so

    wall = fluid compute + solid compute + coupling (messages, encode/decode, checks, relay)

and the coupling part is what is left of the wall time once both computes are taken out. The
participants count compute as CPU time of their calling thread (proto/README.md §2), so time
the machine gave to other programs lands in "coupling" too: read it from a quiet machine. With
several run directories (e.g. before and after) it prints them side by side.
"""
import argparse
import json
import re
import sys
from pathlib import Path

import h5py
import numpy as np

STAMP = re.compile(r"^\[(\d\d):(\d\d):(\d\d(?:\.\d+)?)\]")


def stamp_seconds(line):
    m = STAMP.match(line)
    if not m:
        return None
    return int(m.group(1)) * 3600 + int(m.group(2)) * 60 + float(m.group(3))


def log_wall(log_path):
    """(seconds from both participants connected to the run's end, whole coupler run) or None."""
    if not log_path.exists():
        return None, None
    first = connected = finished = None
    day = 0.0
    last = None
    for line in log_path.read_text(errors="replace").splitlines():
        t = stamp_seconds(line)
        if t is None:
            continue
        if last is not None and t + day < last - 43200:  # passed midnight
            day += 86400
        t += day
        last = t
        if first is None:
            first = t
        if "connected as the" in line:
            connected = t  # the later of the two
        if "coupled run finished" in line:
            finished = t
    if finished is None:
        return None, None
    return (finished - connected if connected is not None else None), finished - first


def summarise(run_dir):
    run_dir = Path(run_dir)
    h5 = run_dir / "coupling.h5"
    if not h5.exists():
        sys.exit(f"gate_timing: {h5} not found (is {run_dir} a coupled run directory?)")
    with h5py.File(h5, "r") as f:
        g = f["windows"]
        cols = {k: np.asarray(g[k][...], dtype=float) for k in g.keys()}
        attrs = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in g.attrs.items()}
    n = len(cols["window"])
    sums = {k: float(cols[k].sum()) for k in
            ("fluid_compute_s", "fluid_wait_s", "solid_compute_s", "solid_wait_s",
             "coupler_relay_s")}
    loop_wall, run_wall = log_wall(run_dir / "coupler.log")
    # Without a log, the solid's own clock: it is always either computing or waiting.
    wall = loop_wall if loop_wall else sums["solid_compute_s"] + sums["solid_wait_s"]
    fluid = sums["fluid_compute_s"]
    solid = sums["solid_compute_s"]
    coupling = wall - fluid - solid
    return {
        "run": str(run_dir),
        "windows": n,
        "window_size_s": float(attrs.get("window_size", float("nan"))),
        "interface_particles_median": float(np.median(cols["interface_particles"])),
        "wall_s": wall,
        "wall_source": "coupler.log" if loop_wall else "solid compute + wait",
        "coupler_run_wall_s": run_wall,
        "fluid_compute_s": fluid,
        "solid_compute_s": solid,
        "coupling_s": coupling,
        "fluid_wait_s": sums["fluid_wait_s"],
        "solid_wait_s": sums["solid_wait_s"],
        "coupler_relay_s": sums["coupler_relay_s"],
        "per_window_us": {
            "fluid_compute_median": 1e6 * float(np.median(cols["fluid_compute_s"])),
            "solid_compute_median": 1e6 * float(np.median(cols["solid_compute_s"])),
            "coupling_mean": 1e6 * coupling / n if n else float("nan"),
            "coupler_relay_median": 1e6 * float(np.median(cols["coupler_relay_s"])),
        },
        "goodbye_totals_s": {k: float(attrs[k]) for k in
                             ("fluid_compute_s", "fluid_wait_s", "solid_compute_s",
                              "solid_wait_s") if k in attrs},
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+", help="run directories (with coupling.h5, coupler.log)")
    ap.add_argument("--json", help="also write the figures here")
    args = ap.parse_args()
    rows = [summarise(r) for r in args.runs]

    def pct(x, w):
        return f"{x:9.1f} s {100 * x / w:5.1f} %" if w > 0 else f"{x:9.1f} s"

    width = max(24, *(len(r["run"]) for r in rows))
    print(f"{'':28s}" + "".join(f"{r['run']:>{width}s}" for r in rows))
    lines = [
        ("windows", lambda r: f"{r['windows']:d}"),
        ("interface particles", lambda r: f"{r['interface_particles_median']:.0f}"),
        ("wall (windows)", lambda r: f"{r['wall_s']:9.1f} s"),
        ("  fluid compute", lambda r: pct(r["fluid_compute_s"], r["wall_s"])),
        ("  solid compute", lambda r: pct(r["solid_compute_s"], r["wall_s"])),
        ("  coupling (the rest)", lambda r: pct(r["coupling_s"], r["wall_s"])),
        ("    of which hub relay", lambda r: pct(r["coupler_relay_s"], r["wall_s"])),
        ("fluid waiting", lambda r: f"{r['fluid_wait_s']:9.1f} s"),
        ("solid waiting", lambda r: f"{r['solid_wait_s']:9.1f} s"),
        ("per window: fluid med", lambda r: f"{r['per_window_us']['fluid_compute_median']:9.1f} us"),
        ("per window: solid med", lambda r: f"{r['per_window_us']['solid_compute_median']:9.1f} us"),
        ("per window: coupling", lambda r: f"{r['per_window_us']['coupling_mean']:9.1f} us"),
        ("per window: relay med", lambda r: f"{r['per_window_us']['coupler_relay_median']:9.1f} us"),
    ]
    for name, fmt in lines:
        print(f"{name:28s}" + "".join(f"{fmt(r):>{width}s}" for r in rows))
    print("wall: " + "; ".join(f"{r['run']}: {r['wall_source']}" for r in rows))
    if args.json:
        Path(args.json).write_text(json.dumps(rows if len(rows) > 1 else rows[0], indent=1) + "\n")


if __name__ == "__main__":
    main()
