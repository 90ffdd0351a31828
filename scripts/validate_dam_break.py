#!/usr/bin/python3
"""Dam break of Koshizuka & Oka (1996), paper §3.8.2-3.8.3 (Figs. 13-15).

Runs configs/dam_break.toml (dp = 0.005 m, h = 1.25 dp) and, with --all, the paper's variants
(dp = 0.006 / 0.004 m; h = 1.0 / 1.5 dp). For each: the surge front in the dimensionless form
of validation/reference/dam_break/ (T = t sqrt(2g/L), Z = x/L, L = 0.146 m, x from the left
wall), Z at T = 1, 2, 3 against Koshizuka & Oka as read off its curve (1.40, 2.30, 3.47) with
the % error; plots of the front beside Koshizuka & Oka and Martin & Moyce, and snapshots at
t = 0.2 ... 1.0 s coloured by speed (Fig. 13), one row per variant (Figs. 14-15).
The front is Δp/2 beyond the largest x of fluid particles within 3 Δp of the bed that have at
least 4 fluid neighbours (so a detached splash does not count); fluid_sph samples it every
probe_interval (2 ms) into the run's summary.json.
Target: within 5 % of Koshizuka & Oka at T = 1, 2, 3 at the default resolution.
Writes runs/validation/dam_break/summary.json and PNGs there.
"""
import argparse
import csv
import json
import math
import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from plot_fluid_common import ROOT, Frames, run_case
from validation.targets import finish_case

REF_DIR = os.path.join(ROOT, "validation", "reference", "dam_break")
VARIANTS = [("dam_break", "dp 0.005, h 1.25dp (default)"),
            ("dam_break_dp006", "dp 0.006, h 1.25dp"),
            ("dam_break_dp004", "dp 0.004, h 1.25dp"),
            ("dam_break_h100", "dp 0.005, h 1.0dp"),
            ("dam_break_h150", "dp 0.005, h 1.5dp")]
FRONT_T = [1.0, 2.0, 3.0]
REF_Z = [1.40, 2.30, 3.47]  # Koshizuka & Oka, read off its curve (issue #3)
TARGET_PCT = 5.0


def read_csv(name):
    with open(os.path.join(REF_DIR, name)) as f:
        rows = list(csv.reader(f))[1:]
    return np.array([[float(a), float(b)] for a, b in rows])


def front(s):
    """(T, Z) of the run's front samples; T, Z already dimensionless."""
    L = s["geometry"]["column_width"]
    g = s["gravity"]
    t = np.array(s["probes"]["t"])
    x = np.array(s["probes"]["front_x"]) - s["geometry"]["left_x"]
    return t * math.sqrt(2 * g / L), x / L


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--all", action="store_true", help="also run the four variants")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--out", default=os.path.join(ROOT, "runs", "validation", "dam_break"))
    ap.add_argument("--skip-run", action="store_true", help="post-process existing runs only")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    ko = read_csv("pysph_koshizuka_oka_1996.csv")
    mm1 = read_csv("pysph_martin_moyce_1952_n2_2_a1.125in.csv")
    mm2 = read_csv("pysph_martin_moyce_1952_n2_2_a2.25in.csv")
    variants = VARIANTS if a.all else VARIANTS[:1]
    results = {}
    for config, label in variants:
        run_dir = os.path.join(a.out, config)
        if a.skip_run:
            if not os.path.exists(os.path.join(run_dir, "summary.json")):
                continue
            s = json.load(open(os.path.join(run_dir, "summary.json")))
        else:
            s = run_case(config, run_dir, a.threads)
        T, Z = front(s)
        z = [float(np.interp(t, T, Z)) for t in FRONT_T]
        ko_interp = [float(np.interp(t, ko[:, 0], ko[:, 1])) for t in FRONT_T]
        err = [100 * (zi - ri) / ri for zi, ri in zip(z, REF_Z)]
        results[config] = {
            "label": label, "front_T": FRONT_T, "front_Z": z, "ref_Z": REF_Z,
            "ref_Z_interpolated_csv": ko_interp, "error_pct": err,
            "max_abs_error_pct": max(abs(e) for e in err),
            "max_density_fluctuation": s["max_density_fluctuation"],
            "particles": s["particles"], "fluid_particles": s["fluid_particles"],
            "steps": s["steps"], "wall_s": s["wall_s"], "time_step": s["time_step"],
            "particle_spacing": s["particle_spacing"], "smoothing_ratio": s["smoothing_ratio"],
            "series": {"T": T.tolist(), "Z": Z.tolist()}, "run_dir": run_dir}

    print("\nDam break: surge front Z = x/L at T = t sqrt(2g/L), against Koshizuka & Oka "
          "(1.40, 2.30, 3.47)")
    print(f"{'variant':<30} {'Z(T=1)':>8} {'err%':>6} {'Z(T=2)':>8} {'err%':>6} {'Z(T=3)':>8} "
          f"{'err%':>6} {'max drho':>9} {'particles':>9} {'steps':>7} {'wall s':>7}")
    for config, r in results.items():
        cells = " ".join(f"{z:8.3f} {e:6.1f}" for z, e in zip(r["front_Z"], r["error_pct"]))
        print(f"{r['label']:<30} {cells} {r['max_density_fluctuation']:9.4f} "
              f"{r['particles']:9d} {r['steps']:7d} {r['wall_s']:7.1f}")
    if "dam_break" in results:
        r = results["dam_break"]
        ok = r["max_abs_error_pct"] <= TARGET_PCT
        print(f"default resolution: max |error| = {r['max_abs_error_pct']:.1f} % -> "
              f"{'PASS' if ok else 'FAIL'} (target <= {TARGET_PCT} %)")
    summary = {"case": "dam_break", "target_pct": TARGET_PCT, "variants": results}
    if "dam_break" in results:  # the default run's numbers at the top level
        for key in ("front_T", "front_Z", "ref_Z", "error_pct", "max_density_fluctuation",
                    "particles", "steps", "wall_s"):
            summary[key] = results["dam_break"][key]
        summary["pass"] = results["dam_break"]["max_abs_error_pct"] <= TARGET_PCT
    with open(os.path.join(a.out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)

    fig, ax = plt.subplots(figsize=(6, 4.5))
    for config, r in results.items():
        ax.plot(r["series"]["T"], r["series"]["Z"], "-", lw=1.2, label=f"SPH {r['label']}")
    ax.plot(ko[:, 0], ko[:, 1], "ks", label="Koshizuka & Oka 1996")
    ax.plot(mm1[:, 0], mm1[:, 1], "o", mfc="none", label="Martin & Moyce a = 1.125 in")
    ax.plot(mm2[:, 0], mm2[:, 1], "^", mfc="none", label="Martin & Moyce a = 2.25 in")
    ax.plot(FRONT_T, REF_Z, "r+", ms=12, label="K&O read at T = 1, 2, 3")
    ax.set_xlim(0, 3.6), ax.set_ylim(1, 4.1)
    ax.set_xlabel("T = t sqrt(2g/L)"), ax.set_ylabel("Z = x/L"), ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout(), fig.savefig(os.path.join(a.out, "front.png"), dpi=120)

    times = [0.2, 0.4, 0.6, 0.8, 1.0]
    fig, axes = plt.subplots(len(results), len(times), figsize=(3.0 * len(times),
                             1.9 * len(results) + 0.6), squeeze=False)
    for row, (config, r) in enumerate(results.items()):
        fr = Frames(os.path.join(r["run_dir"], "fluid.h5"))
        for col, t in enumerate(times):
            ax = axes[row, col]
            f = fr.frame(fr.nearest(t))
            m = f["kind"] == 0
            sc = ax.scatter(f["x"][m], f["y"][m], s=0.6, c=np.hypot(f["vx"], f["vy"])[m],
                            cmap="jet", vmin=0, vmax=2.5)
            ax.scatter(f["x"][~m], f["y"][~m], s=0.2, c="0.5")
            ax.set_aspect("equal"), ax.set_xlim(-0.01, 0.595), ax.set_ylim(-0.01, 0.6)
            ax.set_title(f"{r['label']}, t = {f['time']:.1f} s", fontsize=7)
            ax.tick_params(labelsize=5)
    fig.colorbar(sc, ax=axes, shrink=0.6, label="speed [m/s]")
    fig.savefig(os.path.join(a.out, "snapshots_fig13.png"), dpi=130)
    print(f"\nwrote {a.out}/summary.json, front.png, snapshots_fig13.png")
    finish_case("validate_dam_break", "dam_break", summary)


if __name__ == "__main__":
    main()
