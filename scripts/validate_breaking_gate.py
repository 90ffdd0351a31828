#!/usr/bin/python3
"""Breaking gate (paper §5, Fig. 20-21): runs the coupled case (unless --no-run), then reports
the first bond break (time, place, mode), the broken bonds over time, and the particles that
crossed a wall (solid: solid_series.json and the frames against [[solid.walls]]; fluid: below
the bed or left of the left wall in the frames), which must be 0. Writes summary.json,
broken_bonds.png and gate_snapshots.png in the run directory.

  /usr/bin/python3 scripts/validate_breaking_gate.py [--case configs/breaking_gate.toml]
                                                     [--out runs/validation/breaking_gate] [--no-run]
"""
import argparse
import json
import os
import subprocess
import sys
import time
import tomllib

import h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
import numpy as np  # noqa: E402
from validation.targets import finish_case  # noqa: E402

import h5frames  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MODES = {0: "none", 1: "tension", 2: "shear"}


def frames(path):
    """[(time, ids, positions, fields)] of an HDF5 frame file, in frame order (fluid.h5's
    blocks together)."""
    out = []
    with h5py.File(path, "r") as f:
        for name in sorted(f["frames"].keys()):
            g = f["frames"][name]
            a = h5frames.frame_arrays(g)
            out.append((float(g.attrs["time"]), a["id"], a["position"][:, :2].copy(),
                        {k: v for k, v in a.items() if k not in ("id", "position")}))
    return out


def first_break(so, run_dir):
    """(time, [x, y], mode, source) of the first broken bond: from the last frame's bond fields
    (earliest bond_break_time; its place the bond's midpoint in the frame just before it broke),
    cross-checked with result.json's first_break."""
    t_last, _, _, f_last = so[-1]
    state, mode, tb = f_last["bond_state"], f_last["bond_mode"], f_last["bond_break_time"]
    res = None
    rp = os.path.join(run_dir, "result.json")
    if os.path.exists(rp):
        res = json.load(open(rp)).get("first_break")
    broken = np.flatnonzero(state == 1)
    if len(broken) == 0:
        return None, None, None, res
    k = broken[np.argmin(tb[broken])]
    t_b = float(tb[k])
    before = [fr for fr in so if fr[0] <= t_b] or so[:1]
    _, _, pos, fb = before[-1]
    a, b = fb["bonds"][k]
    xy = (0.5 * (pos[a] + pos[b])).tolist()
    return t_b, xy, MODES.get(int(mode[k]), str(mode[k])), res


def broken_series(so):
    return np.array([fr[0] for fr in so]), np.array([int(np.sum(fr[3]["bond_state"] == 1))
                                                      for fr in so])


def side(w, p):
    """Signed side of points p (n, 2) to wall segment w (a -> b)."""
    ax, ay = w["a"]
    bx, by = w["b"]
    return (bx - ax) * (p[:, 1] - ay) - (by - ay) * (p[:, 0] - ax)


def within_span(w, p):
    ax, ay = w["a"]
    bx, by = w["b"]
    ex, ey = bx - ax, by - ay
    s = ((p[:, 0] - ax) * ex + (p[:, 1] - ay) * ey) / (ex * ex + ey * ey)
    return (s >= 0) & (s <= 1)


def solid_crossings(so, walls):
    """Per frame: DEM particles on the other side of a wall (within its span) from where they
    started, and the set of particles that ever did. The test is on centres; a disc resting on
    a wall has its centre r from it, so any crossing is a real penetration."""
    _, ids0, p0, _ = so[0]
    start = {tuple(w["a"]) + tuple(w["b"]): side(w, p0) for w in walls}
    per_frame, ever = [], set()
    for _, ids, p, _ in so:
        bad = np.zeros(len(ids), bool)
        for w in walls:
            s0 = start[tuple(w["a"]) + tuple(w["b"])]
            bad |= within_span(w, p) & (side(w, p) * s0 < 0)
        per_frame.append(int(bad.sum()))
        ever |= set(ids[bad].tolist())
    return per_frame, ever


def fluid_crossings(fl, x_left, y_bed, x_right):
    """Per frame: fluid particles below the bed, left of the left wall or right of the right end
    (centres; walls at the tank's faces)."""
    per_frame, ever = [], set()
    for _, ids, p, f in fl:
        fluid = f["kind"] == 0
        bad = fluid & ((p[:, 1] < y_bed) | (p[:, 0] < x_left) | (p[:, 0] > x_right))
        per_frame.append(int(bad.sum()))
        ever |= set(ids[bad].tolist())
    return per_frame, ever


def snapshots(fl, so, times, path, vmax_stress):
    """Fig. 21-like: water coloured by speed, gate discs by sigma_22, discs that lost a bond
    outlined in black."""
    fig, axes = plt.subplots(3, 3, figsize=(15, 7.5), sharex=True, sharey=True,
                             constrained_layout=True)
    nb0 = so[0][3]["intact_bonds"]
    id0 = {i: k for k, i in enumerate(so[0][1])}
    for ax, t in zip(axes.flat, times):
        kf = int(np.argmin([abs(f[0] - t) for f in fl]))
        ks = int(np.argmin([abs(f[0] - t) for f in so]))
        tf, _, pf, ff = fl[kf]
        speed = np.hypot(ff["velocity"][:, 0], ff["velocity"][:, 1])
        fluid = ff["kind"] == 0
        ax.scatter(pf[~fluid, 0], pf[~fluid, 1], s=0.3, c="0.6")
        sc = ax.scatter(pf[fluid, 0], pf[fluid, 1], s=0.6, c=speed[fluid], cmap="viridis",
                        vmin=0, vmax=2.0)
        ts, ids, ps, fs = so[ks]
        lost = fs["intact_bonds"] < nb0[[id0[i] for i in ids]]
        ax.scatter(ps[lost, 0], ps[lost, 1], s=9.0, c="k", zorder=3)
        o = np.argsort(fs["sigma22"])  # tension (positive) drawn on top: the breaking face
        ss = ax.scatter(ps[o, 0], ps[o, 1], s=2.5, c=fs["sigma22"][o], cmap="coolwarm",
                        vmin=-vmax_stress, vmax=vmax_stress, zorder=4)
        ax.set_title(f"t = {ts:.3f} s, broken bonds {int(np.sum(fs['bond_state'] == 1))}",
                     fontsize=9)
        ax.set_aspect("equal")
        ax.set_xlim(-0.01, 0.45)
        ax.set_ylim(-0.01, 0.15)
    fig.colorbar(sc, ax=axes, label="water speed [m/s]", shrink=0.6, location="left")
    fig.colorbar(ss, ax=axes, label="gate $\\sigma_{22}$ [Pa] tension > 0 (black: discs that lost a bond)",
                 shrink=0.6)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--case", default=os.path.join(ROOT, "configs", "breaking_gate.toml"))
    ap.add_argument("--out", default=os.path.join(ROOT, "runs", "validation", "breaking_gate"))
    ap.add_argument("--no-run", action="store_true", help="only post-process an existing run")
    ap.add_argument("--threads", default="1")
    ap.add_argument("--cpu", help="passed to run_coupled.sh (auto|none|K; default auto)")
    ap.add_argument("--build", help="passed to run_coupled.sh (default build/)")
    a = ap.parse_args()
    wall = float("nan")
    if not a.no_run:
        t0 = time.time()
        rc = subprocess.call([os.path.join(ROOT, "scripts", "run_coupled.sh"), a.case,
                              "--out", a.out, "--threads", a.threads]
                             + (["--cpu", a.cpu] if a.cpu else [])
                             + (["--build", a.build] if a.build else []))
        wall = time.time() - t0
        if rc != 0:
            sys.exit(f"validate_breaking_gate: the coupled run failed (exit {rc})")
        open(os.path.join(a.out, "wall_s.txt"), "w").write(f"{wall}\n")
    elif os.path.exists(os.path.join(a.out, "wall_s.txt")):
        wall = float(open(os.path.join(a.out, "wall_s.txt")).read())

    case_path = os.path.join(a.out, "case.toml")
    case = tomllib.load(open(case_path if os.path.exists(case_path) else a.case, "rb"))
    walls = case["solid"].get("walls", [])
    so = frames(os.path.join(a.out, "solid.h5"))
    fl = frames(os.path.join(a.out, "fluid.h5"))
    series = json.load(open(os.path.join(a.out, "solid_series.json")))

    t_b, xy_b, mode_b, res = first_break(so, a.out)
    tf, nb = broken_series(so)
    total_bonds = len(so[-1][3]["bond_state"])
    s_frame, s_ever = solid_crossings(so, walls)
    x_left = min(min(w["a"][0], w["b"][0]) for w in walls) if walls else 0.0
    x_right = max(max(w["a"][0], w["b"][0]) for w in walls) if walls else 1e9
    y_bed = min(min(w["a"][1], w["b"][1]) for w in walls) if walls else 0.0
    # The tank of the fluid: bed y = 0, left wall x = 0, right end x = 0.6 (the segments).
    x_left = max(x_left, 0.0)
    y_bed = max(y_bed, 0.0)
    f_frame, f_ever = fluid_crossings(fl, x_left, y_bed, x_right)
    s_series = [int(v) for v in series.get("particles_outside_walls", [])]
    series_max = max(s_series) if s_series else 0
    wall_crossings = int(max(series_max, len(s_ever)) + len(f_ever))

    print(f"\nBreaking gate: {len(so[0][1])} DEM particles, {total_bonds} bonds, "
          f"{int(np.sum(fl[0][3]['kind'] == 0))} fluid particles, {len(so)} frames to "
          f"t = {so[-1][0]:.3f} s")
    if t_b is None:
        print("first break: none (no bond broke)")
    else:
        print(f"first break: t = {t_b:.5f} s at (x, y) = ({xy_b[0]:.5f}, {xy_b[1]:.5f}) m, "
              f"mode {mode_b}")
    if res:
        print(f"  result.json first_break: t = {res['time']:.5f} s at "
              f"({res['position'][0]:.5f}, {res['position'][1]:.5f}) m, mode {res['mode']}, "
              f"sigma_n = {res['sigma_n']:.4g} Pa, sigma_s = {res['sigma_s']:.4g} Pa")
    with h5py.File(os.path.join(a.out, "solid.h5"), "r") as f:
        meta = {k: f["metadata"].attrs[k] for k in f["metadata"].attrs} if "metadata" in f else {}
    sn_c = float(meta.get("bond_sigma_n_crit", np.nan))
    ss_c = float(meta.get("bond_sigma_s_crit", np.nan))
    print(f"bond strengths: sigma_n_crit = {sn_c:.4g} Pa, sigma_s_crit = {ss_c:.4g} Pa "
          f"([solid] tensile_strength = {case['solid']['tensile_strength']:.4g} Pa)")
    print(f"\n{'t [s]':>7} {'broken':>7} {'max sigma_n/crit':>17} {'DEM out':>8} {'fluid out':>9}")
    for k in range(len(so)):
        if k % 4 and k != len(so) - 1:
            continue
        sn = so[k][3]["bond_sigma_n"]
        print(f"{tf[k]:7.3f} {nb[k]:7d} {np.max(sn) / sn_c:17.3f} {s_frame[k]:8d} "
              f"{f_frame[k]:9d}")
    st_, sb_ = series.get("t", []), series.get("broken_bonds", [])
    changes = [(st_[k], int(sb_[k])) for k in range(len(sb_)) if k == 0 or sb_[k] != sb_[k - 1]]
    print("broken bonds when they change (solid_series.json, every frame_interval/5): " +
          ", ".join(f"{t_:.4f} s: {n_}" for t_, n_ in changes))
    first_fluid = next((fl[k][0] for k in range(len(fl)) if f_frame[k] > 0), None)
    if first_fluid is not None:
        print(f"first fluid particle below the bed / outside the side walls at t = "
              f"{first_fluid:.3f} s")
    print(f"\nbroken bonds at the end: {nb[-1]} of {total_bonds}")
    print(f"wall crossings: solid_series.json particles_outside_walls max {series_max}; frames: "
          f"{len(s_ever)} DEM particles ever across a wall, {len(f_ever)} fluid particles ever "
          f"below the bed / outside the side walls -> total {wall_crossings}")
    print(f"wall {wall:.1f} s")

    summary = dict(first_break_t=t_b, first_break_xy=xy_b, first_break_mode=mode_b,
                   first_break_result_json=res, broken_bonds_final=int(nb[-1]),
                   bonds_total=total_bonds, t=tf.tolist(), broken_bonds=nb.tolist(),
                   series_t=series.get("t", []), series_broken_bonds=series.get("broken_bonds", []),
                   wall_crossings=wall_crossings, solid_outside_walls_series_max=series_max,
                   solid_crossed_frames=len(s_ever), fluid_crossed_frames=len(f_ever),
                   bond_sigma_n_crit=sn_c, bond_sigma_s_crit=ss_c,
                   first_fluid_crossing_t=first_fluid, broken_bond_changes=changes,
                   tensile_strength=case["solid"]["tensile_strength"], wall_s=wall,
                   end_time=so[-1][0])
    with open(os.path.join(a.out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)

    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(series.get("t", tf), series.get("broken_bonds", nb), "-", label="solid_series.json")
    ax.plot(tf, nb, "o", ms=3, label="frames")
    if t_b is not None:
        ax.axvline(t_b, c="0.5", ls="--", label=f"first break {t_b:.3f} s ({mode_b})")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("broken bonds")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "broken_bonds.png"), dpi=120)
    plt.close(fig)
    t_end = so[-1][0]
    times = np.linspace(0.0, t_end, 9) if t_b is None else \
        sorted(set([0.02, 0.5 * t_b, t_b] + list(np.linspace(t_b, t_end, 7)[1:])))[:9]
    vmax = max(1.0, float(np.percentile(np.abs(so[min(len(so) - 1, 2)][3]["sigma22"]), 99)))
    if t_b is not None:
        kb = max(0, int(np.searchsorted(tf, t_b)) - 1)
        vmax = max(vmax, float(np.percentile(np.abs(so[kb][3]["sigma22"]), 99)))
    snapshots(fl, so, times, os.path.join(a.out, "gate_snapshots.png"), vmax)
    print(f"summary.json, broken_bonds.png and gate_snapshots.png in {a.out}")
    finish_case("validate_breaking_gate", "breaking_gate", summary)


if __name__ == "__main__":
    main()
