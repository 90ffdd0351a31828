#!/usr/bin/python3
"""Plots the gauges of a run (fluid_sph standalone or coupled) to PNG: one figure per gauge
kind found in RUN_DIR/gauges.h5 — pressure.png, water_level.png, force.png (force and moment
on the structure) — written into RUN_DIR/gauges/ (or --out DIR), each curve labelled with its
gauge name and each axis with the units stored in the file.

  /usr/bin/python3 scripts/plot_gauges.py RUN_DIR [--out DIR]

Gauges are declared in the case file ([gauges], see the README, "Gauges"); a run without them
has no gauges.h5. Samples that are NaN (a dry probe, an empty column) are left as gaps.
Exit codes: 0 plotted; 2 input error (no RUN_DIR, no gauges.h5, unreadable file).
"""
import argparse
import os
import sys

KINDS = [  # (prefix of the columns, file, title)
    ("pressure_", "pressure.png", "Pressure probes"),
    ("water_level_", "water_level.png", "Water level"),
    ("force_", "force.png", "Force and moment on the structure and walls"),
]


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def read(path):
    import h5py
    import numpy as np
    cols = {}
    with h5py.File(path, "r") as f:
        if "gauges" not in f:
            raise ValueError(f"{path}: no group /gauges")
        g = f["gauges"]
        for name, ds in g.items():
            cols[name] = (np.asarray(ds[:], dtype=float), text(ds.attrs.get("units", "")))
    if "time" not in cols:
        raise ValueError(f"{path}: no /gauges/time")
    return cols


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="\n\n".join(__doc__.split("\n\n")[1:]))
    ap.add_argument("run_dir", help="run directory holding gauges.h5")
    ap.add_argument("--out", help="output directory (default RUN_DIR/gauges)")
    a = ap.parse_args(argv)
    path = os.path.join(a.run_dir, "gauges.h5")
    if not os.path.isfile(path):
        print(f"plot_gauges: {path} not found (does the case file declare [gauges]?)",
              file=sys.stderr)
        return 2
    try:
        cols = read(path)
    except (OSError, ValueError, KeyError) as e:
        print(f"plot_gauges: {e}", file=sys.stderr)
        return 2
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    out = a.out or os.path.join(a.run_dir, "gauges")
    os.makedirs(out, exist_ok=True)
    t, tu = cols["time"]
    written = []
    for prefix, fname, title in KINDS:
        names = sorted(n for n in cols if n.startswith(prefix) or
                       (prefix == "force_" and n.startswith("moment_")))
        if not names:
            continue
        if prefix == "force_":
            structures = sorted({n.split("_", 2)[2] for n in names})
            fig, axs = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
            for s in structures:
                for comp in ("x", "y"):
                    v, u = cols[f"force_{comp}_{s}"]
                    axs[0].plot(t, v, label=f"{s}: F_{comp}")
                v, u = cols[f"moment_z_{s}"]
                axs[1].plot(t, v, label=f"{s}: M_z")
            axs[0].set_ylabel(f"force [{cols[names[0]][1]}]")
            axs[1].set_ylabel(f"moment [{cols['moment_z_' + structures[0]][1]}]")
            axs[1].set_xlabel(f"time [{tu}]")
            for ax in axs:
                ax.grid(True, alpha=0.3)
                ax.legend()
            axs[0].set_title(title)
        else:
            fig, ax = plt.subplots(figsize=(8, 4.5))
            for n in names:
                v, u = cols[n]
                ax.plot(t, v, label=n[len(prefix):])
            ax.set_xlabel(f"time [{tu}]")
            ax.set_ylabel(f"{prefix.rstrip('_').replace('_', ' ')} [{cols[names[0]][1]}]")
            ax.set_title(title)
            ax.grid(True, alpha=0.3)
            ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(out, fname), dpi=120)
        plt.close(fig)
        written.append(os.path.join(out, fname))
    if not written:
        print(f"plot_gauges: {path} holds no gauge columns", file=sys.stderr)
        return 2
    for w in written:
        print(w)
    return 0


if __name__ == "__main__":
    sys.exit(main())
