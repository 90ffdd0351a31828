#!/usr/bin/python3
"""Kinetic energy of a gate (or any solid) over time from its solid frames, for one run or
several side by side (e.g. one per coupling scheme): prints a table, writes gate_energy.png and
summary.json into FIRST_RUN_DIR/gate_energy/ (or --out).

  /usr/bin/python3 scripts/gate_energy.py RUN_DIR[=LABEL] [RUN_DIR[=LABEL] ...]
        [--out DIR] [--from 0.24] [--mid 0.40] [--envelope 0.02]

Each RUN_DIR holds a finished (or failed) coupled run: solid.h5 (solid_dem) or solid_lammps.h5
(the LAMMPS solid), and case.toml (scripts/run_coupled.sh copies it there).

KE(t) = sum over discs of 1/2 m v^2 + 1/2 I w^2 (I = m r^2 / 2), per metre of thickness, at
each frame (the velocities are the solver's leapfrog half-step values). Masses: the frames'
`mass` where solid_dem wrote it, else [solid] density * pi r^2 * thickness * mass_scale from
the run's case.toml, with r the frames' `radius` (LAMMPS frames have none: half the reference
bond length, as scripts/validate_elastic_gate.py takes it); the spin term only where the frames
have `angular_velocity` (solid_dem's); the table says which.

Growth of KE over [--from, end]: the gate vibrates, so KE dips between frames (by 2-10x at the
gate's 5 ms frames) and a ratio of two single frames depends on which frames. The envelope
E(t) = max of KE over [t - envelope, t] (0.02 s: 5 frames); reported are E(end) / E(from),
E(mid) / E(from) (--mid, 0.40 s: the validated end time) and the largest growth
max E(t2) / E(t1) over from <= t1 <= t2 <= end, with t1 and t2. A run that stopped early is
measured up to its last readable frame (and says so).

Measured: the elastic gate to 1.0 s, serial explicit, window 4e-5 s (a copy of
configs/elastic_gate.toml with [case] end_time = 1.0):
  mkdir -p runs/elastic_gate_1s
  sed 's/^end_time = 0.4$/end_time = 1.0/' configs/elastic_gate.toml \
      > runs/elastic_gate_1s/elastic_gate_1s.toml
  scripts/run_coupled.sh runs/elastic_gate_1s/elastic_gate_1s.toml --out runs/elastic_gate_1s
  /usr/bin/python3 scripts/gate_energy.py runs/elastic_gate_1s=serial_explicit
E(0.40 s) / E(0.24 s) = 6.4 (single frames 5.3; issue 14's ~50x is about what the frames give
from the dip at 0.12 s, 55x); it keeps growing, 1.5e3x by 0.685 s (10x from 0.40 to 0.48 s
alone), and the fluid blows up at t = 0.726 s (|rho - rho0|/rho0 > 0.5). The free end over
0-0.36 s is today's: RMS 6.49 / 4.13 mm against the experiment.
"""
import argparse
import json
import math
import os
import sys
import tomllib

import h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def fail(msg):
    sys.exit(f"gate_energy: {msg}")


def solid_file(run_dir):
    for name in ("solid.h5", "solid_lammps.h5"):
        p = os.path.join(run_dir, name)
        if os.path.exists(p):
            return p
    fail(f"{run_dir}: neither solid.h5 nor solid_lammps.h5 found")


def read_case(run_dir):
    p = os.path.join(run_dir, "case.toml")
    if not os.path.exists(p):
        fail(f"{p} not found (scripts/run_coupled.sh copies the case there)")
    with open(p, "rb") as f:
        return tomllib.load(f)


def energy_series(run_dir):
    """(t, KE, KE_spin, info) of the run's readable solid frames."""
    case = read_case(run_dir)
    solid = case.get("solid", {})
    h5 = solid_file(run_dir)
    t, ke, ke_spin = [], [], []
    info = dict(solid_file=os.path.basename(h5))
    try:
        f = h5py.File(h5, "r")
    except OSError as e:
        fail(f"cannot open {h5} ({e})")
    with f:
        if "frames" not in f or not len(f["frames"]):
            fail(f"{h5} has no frames")
        names = sorted(f["frames"].keys())
        g0 = f["frames"][names[0]]
        if "radius" in g0:
            radius = None
        else:  # LAMMPS frames: r is half the reference bond length
            x0 = g0["position"][:, :2]
            a, b = f["reference/bonds"][0] - 1
            radius = 0.5 * float(np.hypot(*(x0[b] - x0[a])))
        for name in names:
            try:
                g = f["frames"][name]
                v = g["velocity"][:, :2].astype(float)
                r = g["radius"][()].astype(float) if radius is None else np.full(len(v), radius)
                if "mass" in g:
                    m = g["mass"][()].astype(float)
                    info["mass_source"] = "frames' mass (solid_dem)"
                else:
                    m = (float(solid["density"]) * math.pi * r * r
                         * float(solid.get("thickness", 1.0)) * float(solid.get("mass_scale", 1.0)))
                    info["mass_source"] = ("case.toml density * pi r^2 * thickness * mass_scale"
                                           + (" (r from the bond length)" if radius else ""))
                spin = 0.0
                if "angular_velocity" in g:
                    w = g["angular_velocity"][()].astype(float)
                    spin = 0.25 * float(np.sum(m * r * r * w * w))
                    info["spin"] = True
                else:
                    info["spin"] = False
                tr = 0.5 * float(np.sum(m * (v ** 2).sum(1)))
                t.append(float(g.attrs["time"]))
                ke.append(tr + spin)
                ke_spin.append(spin)
                info["mass_kg_per_m"] = float(m.sum())
                info["discs"] = int(len(m))
            except (OSError, KeyError, ValueError) as e:
                print(f"gate_energy: {h5} frame {name} unreadable ({e}); stopping there",
                      file=sys.stderr)
                break
    info["end_time"] = float(case.get("case", {}).get("end_time", float("nan")))
    cp = case.get("coupling", {})
    info["scheme"] = cp.get("scheme", "serial_explicit (default)")
    info["window_s"] = cp.get("window")
    info["solid_program"] = cp.get("solid_program", "solid_dem")
    return np.array(t), np.array(ke), np.array(ke_spin), info


def envelope(t, ke, tau):
    return np.array([ke[(t >= tk - tau - 1e-12) & (t <= tk + 1e-12)].max() for tk in t])


def at(t, v, tq):
    """v at the frame nearest tq, if a frame lies within half a frame interval of it."""
    half = 0.5 * float(np.median(np.diff(t))) if len(t) > 1 else 0.0
    k = int(np.argmin(np.abs(t - tq)))
    return float(v[k]) if abs(t[k] - tq) <= half + 1e-9 else None


def growth(t, env, t_from, t_mid):
    """E(end)/E(from), E(t_mid)/E(from) and the largest E(t2)/E(t1), t_from <= t1 <= t2, with
    (t1, t2). Frame times are those of the windows that end nearest each frame time (0.23995 s
    for 0.24 s): `from` is the frame nearest t_from."""
    half = 0.5 * float(np.median(np.diff(t))) if len(t) > 1 else 0.0
    m = np.flatnonzero(t >= t_from - half - 1e-9)
    if len(m) < 2:
        return None
    e = env[m]
    e_mid = at(t, env, t_mid)
    best, k1, k2, kmin = 1.0, m[0], m[0], 0
    for j in range(len(e)):
        if e[j] < e[kmin]:
            kmin = j
        if e[kmin] > 0 and e[j] / e[kmin] > best:
            best, k1, k2 = e[j] / e[kmin], m[kmin], m[j]
    return dict(from_s=float(t[m[0]]), to_s=float(t[m[-1]]),
                end_over_from=float(e[-1] / e[0]) if e[0] > 0 else float("inf"),
                mid_s=t_mid, mid_over_from=None if e_mid is None or e[0] <= 0 else e_mid / e[0],
                largest=float(best), largest_t1_s=float(t[k1]), largest_t2_s=float(t[k2]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+", metavar="RUN_DIR[=LABEL]")
    ap.add_argument("--out", help="where summary.json and gate_energy.png go (default: "
                    "FIRST_RUN_DIR/gate_energy, beside the run's own summary.json)")
    ap.add_argument("--from", dest="t_from", type=float, default=0.24,
                    help="start of the growth interval [s] (default 0.24)")
    ap.add_argument("--mid", dest="t_mid", type=float, default=0.40,
                    help="also report E(mid)/E(from) [s] (default 0.40, the gate's validated "
                    "end time)")
    ap.add_argument("--envelope", type=float, default=0.02,
                    help="running-maximum window of the KE envelope [s] (default 0.02)")
    a = ap.parse_args()
    runs = []
    for spec in a.runs:
        d, _, lab = spec.partition("=")
        if not os.path.isdir(d):
            fail(f"run directory {d} not found")
        t, ke, spin, info = energy_series(d)
        env = envelope(t, ke, a.envelope)
        lab = lab or f"{os.path.basename(os.path.normpath(d))} ({info['scheme']}, " \
            f"{info['window_s']} s)"
        g = growth(t, env, a.t_from, a.t_mid)
        info.update(label=lab, run_dir=d, t_last_frame=float(t[-1]),
                    completed=bool(t[-1] >= info["end_time"] - 1e-6), growth=g)
        runs.append((lab, t, ke, env, spin, info))
    out = a.out or os.path.join(runs[0][5]["run_dir"], "gate_energy")
    os.makedirs(out, exist_ok=True)

    print(f"\nKinetic energy of the solid [J/m]; envelope = running max over {a.envelope} s")
    for lab, t, ke, env, spin, info in runs:
        print(f"\n{lab}: {info['discs']} discs, {info['mass_kg_per_m']:.5g} kg/m "
              f"({info['mass_source']}; spin {'included' if info['spin'] else 'not in frames'})"
              f"; last frame t = {t[-1]:.3f} s of {info['end_time']} s"
              + ("" if info["completed"] else "  STOPPED EARLY"))
        print(f"{'t [s]':>8} {'KE':>11} {'envelope':>11}")
        for tq in np.arange(0.0, t[-1] + 1e-9, 0.04):
            k = int(np.argmin(np.abs(t - tq)))
            print(f"{t[k]:8.3f} {ke[k]:11.4e} {env[k]:11.4e}")
        g = info["growth"]
        if g:
            mid = ("" if g["mid_over_from"] is None else
                   f"E({g['mid_s']:.2f} s)/E(from) = {g['mid_over_from']:.3g}; ")
            print(f"growth over {g['from_s']:.3f}-{g['to_s']:.3f} s: {mid}E(end)/E(from) = "
                  f"{g['end_over_from']:.3g}; largest E(t2)/E(t1) = {g['largest']:.3g} "
                  f"(t1 = {g['largest_t1_s']:.3f}, t2 = {g['largest_t2_s']:.3f} s)")
        else:
            print(f"growth: the run has fewer than two frames after {a.t_from} s")

    summary = dict(envelope_s=a.envelope, from_s=a.t_from, mid_s=a.t_mid,
                   definitions=__doc__.split("KE(t) =")[1].strip(),
                   runs=[dict(info, t=t.tolist(), ke_J_per_m=ke.tolist(),
                              envelope_J_per_m=env.tolist(), ke_spin_J_per_m=spin.tolist())
                         for _, t, ke, env, spin, info in runs])
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)

    fig, ax = plt.subplots(figsize=(9, 5))
    top = max(float(r[2].max()) for r in runs)
    pos = np.concatenate([r[2][r[2] > 0] for r in runs])
    lo = max(float(pos.min()) / 3, 1e-6 * top) if len(pos) else 1e-16  # KE(0) = 0: at rest
    for lab, t, ke, env, _, info in runs:
        (line,) = ax.semilogy(t, np.maximum(ke, lo), lw=0.8,
                              label=lab + ("" if info["completed"] else
                                           f" (stopped at {t[-1]:.3f} s)"))
        ax.semilogy(t, np.maximum(env, lo), lw=1.8, alpha=0.5, c=line.get_color())
    ax.set_ylim(bottom=lo)
    ax.axvline(a.t_from, c="0.5", ls=":", lw=0.8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("kinetic energy of the discs [J/m] (thin: frames, thick: envelope)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "gate_energy.png"), dpi=120)
    plt.close(fig)
    print(f"\nsummary and gate_energy.png in {out}")


if __name__ == "__main__":
    main()
