#!/usr/bin/python3
"""Floating body (issue 14): runs the coupled case (unless --no-run), then reports over time the
block's draft against Archimedes for the DEM's actual mass, its heel, its centre of mass, the
discs' kinetic energy (rigid-body and internal parts), and whether and when the run failed;
computes the block's metacentric height. Writes summary.json, floating_history.png,
floating_ke_draft.png and floating_snapshots.png in the run directory. A run that stopped early
(a blow-up: the coupled run fails) is reported up to its last readable frame.

  /usr/bin/python3 scripts/validate_floating_body.py [--case configs/floating_block.toml]
        [--out runs/validation/floating_block] [--no-run] [--threads 1] [--cpu auto|none|K]
        [--build DIR] [--compare RUN_DIR[=LABEL] ...] [--expect-stable]

--compare adds other runs of a floating case (another window, another scheme) to
floating_compare.png and compare.json. --expect-stable exits 1 unless the run reached its end
time upright (|heel| < 45 deg) with no failure.

Definitions (all per metre of thickness, the discs' [solid] thickness; 2D):
  mass M       the sum of the disc masses: the frames' `mass` (solid_dem writes it), else
               density * pi r^2 * thickness * mass_scale from the run's case.toml. A hexagonal
               packing fills pi/(2 sqrt3) = 90.7 % of the area of its cells, so M is 90.7 % of a
               continuum block over the discs' cells (and less over the rectangle they fill,
               whose edges hold part cells): Archimedes must use M, not density * area.
  block        the rectangle of the discs' edges in the first frame (B wide, H high: centre
               span + 2r), carried by the rigid-body fit of each frame's disc centres (the
               least-squares rotation about the centre of mass, mass-weighted, Kabsch).
  free surface y_s: in the fluid frame nearest in time, in 1-dp columns 1 to 3 block widths
               either side of the block's centre (and 5 dp clear of the tank walls), the highest
               fluid particle's centre + dp/2; the median over those columns (the undisturbed
               level near the block, which the block itself raises by A/tank width).
  draft        mean submerged depth: the area of the block rectangle below y = y_s, divided by
               B (upright, the depth of the bottom face below the surface; heeled with the
               waterline across both sides, the depth on the centreline measured along the
               block's axis). Archimedes: A = M / (rho_w thickness), draft_A = A / B.
  lowest       the depth of the lowest disc edge below y_s.
  heel         the rigid-fit rotation from the first frame, degrees, anticlockwise positive,
               unwrapped over time; cross-checked by the angle of the principal axis of the
               disc centres (mass-weighted; mod 180 deg).
  buoyancy     the vertical force of the fluid on the discs over the weight M |g|: from
               coupling.h5 (the force of every window), its mean over the 0.01 s before each
               frame; without coupling.h5, the frame's disc forces summed (bonds cancel in
               pairs) less the weight.
  force noise  the standard deviation of that per-window force over each 0.01 s, over M |g|:
               ~0.2 for a block at rest (SPH's window-to-window noise); its exponential growth
               is the added-mass instability of an explicit scheme, seen before the discs'
               velocities show it. Reported: when it first passes 1 and 10, and the dominant
               frequency of the force over the 0.05 s before it passes 1.
  KE           sum 1/2 m v^2 + 1/2 I w^2 (I = m r^2 / 2, w the frames' `angular_velocity`
               when written; leapfrog half-step values); rigid part 1/2 M V^2 + 1/2 I_G W^2
               with V the centre-of-mass velocity and W = L_G / I_G (I_G including the discs'
               own I); internal = KE - rigid (>= 0), its rms speed sqrt(2 KE_int / M) (the
               discs' translation; the fastest disc's speed relative to the rigid motion too).
  quiet        the frames before the internal rms speed first passes 0.01 m/s: the draft and
               buoyancy are also averaged over them (the equilibrium the fluid gives the block,
               before any instability shakes it).
  GM           KB + BM - KG at draft d = draft_A: KB = d/2, BM = I_wp / V = (B^3/12)/(B d),
               KG = height of the centre of mass above the bottom face (first frame).
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys
import time
import tomllib

import h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import h5frames  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CAPSIZE_DEG = 45.0  # |heel| past this: the block has gone over (a 2:1 block lies flat at 90)
QUIET_V = 0.01  # m/s: internal rms speed below which the block counts as quiet (the release
#                 from 0.22 mm above equilibrium gives ~3e-4 m/s)


def fail(msg):
    sys.exit(f"validate_floating_body: {msg}")


def read_frames(path, fields, label):
    """[(time, {field: array})] of the readable frames of an HDF5 frame file, in frame order.
    Stops at the first frame that cannot be read (a run killed while writing it)."""
    out = []
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        fail(f"cannot open {path} ({e})")
    with f:
        if "frames" not in f:
            fail(f"{path} has no /frames group: not a frame file, or the run wrote none")
        for name in sorted(f["frames"].keys()):
            try:
                g = f["frames"][name]
                rec = {"time": float(g.attrs["time"])}
                blocks = h5frames.blocks(g)  # fluid.h5: fluid/, walls/, structure/
                for k in fields:
                    if blocks:  # the blocks joined in declared order, as h5frames does
                        parts = [g[b][k][()] for b in blocks if k in g[b]]
                        if parts:
                            rec[k] = np.concatenate(parts)
                    elif k in g:
                        rec[k] = g[k][()]
                out.append(rec)
            except (OSError, KeyError, ValueError) as e:
                print(f"validate_floating_body: {label} frame {name} unreadable ({e}); "
                      f"stopping at the {len(out)} frames before it", file=sys.stderr)
                break
    return out


def load_case(run_dir, case_arg):
    p = os.path.join(run_dir, "case.toml")
    if not os.path.exists(p):
        p = case_arg
    if not p or not os.path.exists(p):
        fail(f"no case.toml in {run_dir} and no --case file")
    with open(p, "rb") as f:
        return tomllib.load(f), p


def disc_masses(fr, solid_cfg):
    """Disc masses and where they came from."""
    if "mass" in fr:
        return fr["mass"].astype(float), "solid.h5 frames' mass (solid_dem)"
    rho = float(solid_cfg["density"])
    th = float(solid_cfg.get("thickness", 1.0))
    ms = float(solid_cfg.get("mass_scale", 1.0))
    r = fr["radius"].astype(float)
    return rho * math.pi * r * r * th * ms, \
        "case.toml: density * pi r^2 * thickness * mass_scale (frames have no mass)"


def polygon_area_below(poly, ys):
    """Area of the convex polygon (n, 2) below the line y = ys (Sutherland-Hodgman clip)."""
    out = []
    n = len(poly)
    for k in range(n):
        p, q = poly[k], poly[(k + 1) % n]
        pin, qin = p[1] <= ys, q[1] <= ys
        if pin:
            out.append(p)
        if pin != qin:
            s = (ys - p[1]) / (q[1] - p[1])
            out.append(p + s * (q - p))
    if len(out) < 3:
        return 0.0
    a = np.array(out)
    x, y = a[:, 0], a[:, 1]
    return 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def free_surface(ff, xc, B, dp, x_lo, x_hi):
    """Median over 1-dp columns between 1 and 3 block widths from xc of the highest fluid
    particle centre + dp/2 (see the docstring); nan if no column holds fluid."""
    pos = ff["position"]
    fluid = ff["kind"] == 0
    x, y = pos[fluid, 0], pos[fluid, 1]
    tops = []
    for side in (-1, 1):
        edges = np.arange(B, 3 * B + 0.5 * dp, dp)
        for e0 in edges[:-1]:
            a, b = sorted((xc + side * e0, xc + side * (e0 + dp)))
            if a < x_lo + 5 * dp or b > x_hi - 5 * dp:
                continue
            m = (x >= a) & (x < b)
            if np.any(m):
                tops.append(float(y[m].max()))
    return float(np.median(tops)) + 0.5 * dp if tops else float("nan")


def find_failure(run_dir):
    """(side, message) of the first error line in the run's logs, or (None, None)."""
    pat = re.compile(r"\[(error|critical)\]|NumericalError|blow-?up|FAILED", re.I)
    found = []
    for side in ("fluid", "solid", "coupler"):
        p = os.path.join(run_dir, f"{side}.out")
        if not os.path.exists(p):
            continue
        with open(p, errors="replace") as f:
            for line in f:
                if pat.search(line):
                    found.append((side, line.strip()))
                    break
    # The side that blew up names the quantity; the others name the dead peer.
    for side, line in found:
        if not re.search(r"peer|Stop|stopped|silent|dead", line, re.I):
            return side, line
    return found[0] if found else (None, None)


def error_time(message):
    m = re.search(r"t = ([0-9.eE+-]+) s", message or "")
    return float(m.group(1)) if m else None


def window_forces(run_dir):
    """(time, force_y) of every window in coupling.h5, or None."""
    p = os.path.join(run_dir, "coupling.h5")
    if not os.path.exists(p):
        return None
    try:
        with h5py.File(p, "r") as f:
            w = f["windows"]
            t, fy = w["time"][()].astype(float), w["force_y"][()].astype(float)
    except (OSError, KeyError) as e:
        print(f"validate_floating_body: {p} unreadable ({e}); forces from the frames",
              file=sys.stderr)
        return None
    n = min(len(t), len(fy))
    return t[:n], fy[:n]


def force_noise(wf, weight, bin_s=0.01):
    """Per 0.01 s bin: (bin start, mean force / weight, std / weight), and the noise figures."""
    t, fy = wf
    if len(t) < 2:
        return None
    edges = np.arange(0.0, t[-1] + bin_s, bin_s)
    starts, means, stds = [], [], []
    for a in edges:
        m = (t >= a - 1e-12) & (t < a + bin_s - 1e-12)
        if np.count_nonzero(m) >= 2:
            starts.append(float(a))
            means.append(float(fy[m].mean() / weight))
            stds.append(float(fy[m].std() / weight))
    starts, means, stds = np.array(starts), np.array(means), np.array(stds)
    past = {}
    for lim in (1.0, 10.0):
        k = np.flatnonzero(stds > lim)
        past[lim] = float(starts[k[0]]) if len(k) else None
    freq = None
    if past[1.0] is not None:
        m = (t >= past[1.0] - 0.05) & (t < past[1.0] + 0.01)
        if np.count_nonzero(m) > 16:
            y = fy[m] - np.polyval(np.polyfit(t[m], fy[m], 1), t[m])
            spec = np.abs(np.fft.rfft(y * np.hanning(len(y))))
            fr = np.fft.rfftfreq(len(y), d=float(np.median(np.diff(t[m]))))
            freq = float(fr[1 + int(np.argmax(spec[1:]))])
    return dict(bin_start=starts, mean=means, std=stds, past_1=past[1.0], past_10=past[10.0],
                frequency_hz=freq, first_bins_std=float(np.median(stds[:5])))


def analyse(run_dir, case_arg=None):
    case, case_path = load_case(run_dir, case_arg)
    solid_cfg, fluid_cfg = case["solid"], case["fluid"]
    dp = float(fluid_cfg["particle_spacing"])
    rho_w = float(fluid_cfg.get("reference_density", 1000.0))
    g = abs(float(case["case"].get("gravity", [0.0, -9.81])[1]))
    thick = float(solid_cfg.get("thickness", 1.0))
    end_time = float(case["case"]["end_time"])
    for name in ("solid.h5", "fluid.h5"):
        if not os.path.exists(os.path.join(run_dir, name)):
            fail(f"{os.path.join(run_dir, name)} not found: run the case first (or drop "
                 f"--no-run)")
    so = read_frames(os.path.join(run_dir, "solid.h5"),
                     ("id", "position", "velocity", "radius", "mass", "angular_velocity",
                      "force"), "solid")
    fl = read_frames(os.path.join(run_dir, "fluid.h5"), ("position", "velocity", "kind"),
                     "fluid")
    if not so or not fl:
        fail(f"no readable frames in {run_dir}/solid.h5 or fluid.h5")
    segs = fluid_cfg.get("segments", [])
    xs = [p[0] for s in segs for p in (s["a"], s["b"])]
    blocks = fluid_cfg["blocks"]
    x_lo = max(min(xs), min(b["min"][0] for b in blocks)) if xs else min(
        b["min"][0] for b in blocks)
    x_hi = min(max(xs), max(b["max"][0] for b in blocks)) if xs else max(
        b["max"][0] for b in blocks)

    f0 = so[0]
    order0 = np.argsort(f0["id"])
    ids0 = f0["id"][order0]
    X0 = f0["position"][order0, :2].astype(float)
    r0 = f0["radius"][order0].astype(float)
    m, mass_source = disc_masses({k: v[order0] if hasattr(v, "__len__") and len(v) == len(order0)
                                  else v for k, v in f0.items()}, solid_cfg)
    M = float(m.sum())
    Id = 0.5 * m * r0 ** 2
    c0 = (m[:, None] * X0).sum(0) / M
    P0 = X0 - c0
    rmax = float(r0.max())
    xmin0, xmax0 = float((X0[:, 0] - r0).min()), float((X0[:, 0] + r0).max())
    ymin0, ymax0 = float((X0[:, 1] - r0).min()), float((X0[:, 1] + r0).max())
    B, H = xmax0 - xmin0, ymax0 - ymin0
    rect0 = np.array([[xmin0, ymin0], [xmax0, ymin0], [xmax0, ymax0], [xmin0, ymax0]]) - c0
    KG = c0[1] - ymin0
    A_arch = M / (rho_w * thick)
    d_arch = A_arch / B
    KB = 0.5 * d_arch
    BM = (B ** 3 / 12.0) / (B * d_arch)
    GM = KB + BM - KG
    rho_s = float(solid_cfg["density"]) * float(solid_cfg.get("mass_scale", 1.0))
    cont_cells = rho_s * len(m) * 2 * math.sqrt(3) * rmax ** 2 * thick  # 2 sqrt3 r^2 per disc
    cont_env = rho_s * B * H * thick

    wf = window_forces(run_dir)
    rows = []
    have_w = "angular_velocity" in f0
    fl_t = np.array([f["time"] for f in fl])
    theta_prev = 0.0
    for fr in so:
        o = np.argsort(fr["id"])
        if len(o) != len(ids0) or np.any(fr["id"][o] != ids0):
            print(f"validate_floating_body: the discs changed at t = {fr['time']:.4f} s; "
                  "stopping there", file=sys.stderr)
            break
        X = fr["position"][o, :2].astype(float)
        V = fr["velocity"][o, :2].astype(float)
        w = fr["angular_velocity"][o].astype(float) if have_w else np.zeros(len(o))
        if not (np.all(np.isfinite(X)) and np.all(np.isfinite(V)) and np.all(np.isfinite(w))):
            print(f"validate_floating_body: non-finite disc state at t = {fr['time']:.4f} s; "
                  "stopping there", file=sys.stderr)
            break
        c = (m[:, None] * X).sum(0) / M
        P = X - c
        # Kabsch in 2D: the rotation that best maps P0 on P (mass-weighted).
        s_cross = float(np.sum(m * (P0[:, 0] * P[:, 1] - P0[:, 1] * P[:, 0])))
        s_dot = float(np.sum(m * (P0[:, 0] * P[:, 0] + P0[:, 1] * P[:, 1])))
        th = math.atan2(s_cross, s_dot)
        th += 2 * math.pi * round((theta_prev - th) / (2 * math.pi))  # unwrap
        theta_prev = th
        # Principal axis of the centres (major axis; the block is wider than high).
        cov = (m[:, None, None] * P[:, :, None] * P[:, None, :]).sum(0) / M
        ev, evec = np.linalg.eigh(cov)
        ax = evec[:, 1]
        pa = math.degrees(math.atan2(ax[1], ax[0]))
        pa = (pa + 90.0) % 180.0 - 90.0
        # Energies.
        Vc = (m[:, None] * V).sum(0) / M
        U = V - Vc
        L = float(np.sum(m * (P[:, 0] * U[:, 1] - P[:, 1] * U[:, 0])) + np.sum(Id * w))
        IG = float(np.sum(m * (P ** 2).sum(1)) + np.sum(Id))
        W = L / IG
        ke_tr = 0.5 * float(np.sum(m * (V ** 2).sum(1)))
        ke_rot = 0.5 * float(np.sum(Id * w * w))
        ke_rigid = 0.5 * M * float(Vc @ Vc) + 0.5 * IG * W * W
        ke = ke_tr + ke_rot
        Ur = U - W * np.stack([-P[:, 1], P[:, 0]], 1)  # velocity less the rigid motion
        v_int = math.sqrt(float(np.sum(m * (Ur ** 2).sum(1))) / M)
        v_int_max = math.sqrt(float((Ur ** 2).sum(1).max()))
        # Block rectangle placed by the fit, the free surface, the draft.
        R = np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
        rect = rect0 @ R.T + c
        kf = int(np.argmin(np.abs(fl_t - fr["time"])))
        ys = free_surface(fl[kf], c[0], B, dp, x_lo, x_hi) \
            if abs(fl_t[kf] - fr["time"]) < 1e-6 + 0.5 * np.min(np.diff(fl_t), initial=1e9) \
            else float("nan")
        a_sub = polygon_area_below(rect, ys) if np.isfinite(ys) else float("nan")
        lowest = ys - float((X[:, 1] - r0).min())
        if wf is not None:
            mw = (wf[0] > fr["time"] - 0.01 - 1e-12) & (wf[0] <= fr["time"] + 1e-12)
            buoy = float(wf[1][mw].mean()) / (M * g) if np.any(mw) else float("nan")
        elif "force" in fr:
            buoy = (float(fr["force"][o, 1].sum()) + M * g) / (M * g)
        else:
            buoy = float("nan")
        rows.append(dict(t=fr["time"], com_x=float(c[0]), com_y=float(c[1]),
                         heel_deg=math.degrees(th), heel_pa_deg=pa, surface_y=ys,
                         submerged_area=a_sub, draft=a_sub / B, lowest=lowest,
                         buoyancy_ratio=buoy, ke=ke, ke_trans=ke_tr, ke_rot=ke_rot,
                         ke_rigid=ke_rigid, ke_internal=max(0.0, ke - ke_rigid),
                         v_internal_rms=v_int, v_internal_max=v_int_max,
                         v_com=float(math.hypot(*Vc)), omega=W))
    if not rows:
        fail("no usable solid frame")
    geometry = dict(discs=int(len(m)), radius_m=rmax, mass_kg_per_m=M, mass_source=mass_source,
                    thickness_m=thick, width_B_m=B, height_H_m=H,
                    continuum_mass_over_cells_kg_per_m=cont_cells,
                    dem_over_continuum_cells=M / cont_cells,
                    continuum_mass_over_envelope_kg_per_m=cont_env,
                    dem_over_continuum_envelope=M / cont_env,
                    archimedes_area_m2=A_arch, archimedes_draft_m=d_arch,
                    continuum_envelope_draft_m=cont_env / (rho_w * thick * B),
                    KG_m=KG, KB_m=KB, BM_m=BM, GM_m=GM,
                    start_draft_m=float(rows[0]["draft"]))
    noise = force_noise(wf, M * g) if wf is not None else None
    return case, case_path, rows, geometry, fl, so, end_time, have_w, noise


def window_stats(t, v, t0, t1):
    m = (t >= t0 - 1e-9) & (t <= t1 + 1e-9)
    return (float(np.mean(v[m])), float(np.min(v[m])), float(np.max(v[m]))) if np.any(m) \
        else (float("nan"),) * 3


def first_time(t, cond):
    k = np.flatnonzero(cond)
    return float(t[k[0]]) if len(k) else None


def figures_of(rows, geometry, end_time, failure, noise=None):
    t = np.array([r["t"] for r in rows])
    col = {k: np.array([r[k] for r in rows]) for k in rows[0]}
    t_last = float(t[-1])
    completed = failure["side"] is None and t_last >= end_time - 1e-6
    d_a = geometry["archimedes_draft_m"]
    # The draft's mean while the block is quiet: the frames before the internal rms speed first
    # passes QUIET_V (all of them in a stable run).
    k_loud = np.flatnonzero(col["v_internal_rms"] > QUIET_V)
    t_quiet = float(t[k_loud[0]]) if len(k_loud) else t_last
    dq, _, _ = window_stats(t, col["draft"], 0.0, t_quiet)
    bq, _, _ = window_stats(t, col["buoyancy_ratio"], 0.0, t_quiet)
    # The draft's mean over the last 0.5 s reached (or over the run, if shorter).
    t0 = max(0.0, t_last - 0.5)
    d_mean, d_min, d_max = window_stats(t, col["draft"], t0, t_last)
    b_mean, _, _ = window_stats(t, col["buoyancy_ratio"], t0, t_last)
    heel_abs = np.abs(col["heel_deg"])
    vint = col["v_internal_rms"]
    k1 = min(1, len(t) - 1)
    out = dict(
        t_last_frame=t_last, completed=completed,
        blew_up=failure["side"] is not None,
        failure=failure,
        quiet_until_s=t_quiet, draft_mean_quiet_m=dq, draft_over_archimedes_quiet=dq / d_a,
        buoyancy_over_weight_quiet=bq,
        draft_mean_last_0p5s_m=d_mean, draft_min_last_0p5s_m=d_min,
        draft_max_last_0p5s_m=d_max,
        draft_over_archimedes_last_0p5s=d_mean / d_a,
        buoyancy_over_weight_last_0p5s=b_mean,
        heel_max_abs_deg=float(heel_abs.max()),
        heel_final_deg=float(col["heel_deg"][-1]),
        capsized_at_s=first_time(t, heel_abs > CAPSIZE_DEG),
        heel_past_10deg_at_s=first_time(t, heel_abs > 10.0),
        com_x_range_m=[float(col["com_x"].min()), float(col["com_x"].max())],
        com_y_range_m=[float(col["com_y"].min()), float(col["com_y"].max())],
        ke_first_frame_J_per_m=float(col["ke"][0]),
        ke_second_frame_J_per_m=float(col["ke"][k1]),
        ke_max_J_per_m=float(col["ke"].max()),
        ke_max_at_s=float(t[int(np.argmax(col["ke"]))]),
        ke_internal_max_J_per_m=float(col["ke_internal"].max()),
        v_internal_rms_second_frame=float(vint[k1]),
        v_internal_rms_max=float(vint.max()),
        v_internal_rms_max_at_s=float(t[int(np.argmax(vint))]),
        v_internal_rms_last=float(vint[-1]),
        v_internal_disc_max=float(col["v_internal_max"].max()),
        v_internal_past_0p1_at_s=first_time(t, vint > 0.1),
        v_internal_past_1_at_s=first_time(t, vint > 1.0),
    )
    if noise is not None:
        out.update(force_noise_first_bins=noise["first_bins_std"],
                   force_noise_max=float(noise["std"].max()),
                   force_noise_past_1_at_s=noise["past_1"],
                   force_noise_past_10_at_s=noise["past_10"],
                   force_noise_frequency_hz=noise["frequency_hz"])
    return out, t, col


def ft(x):
    """A time for the report: 3 decimals, or 'never'."""
    return "never" if x is None else f"{x:.3f} s"


def run_wall(out_dir):
    p = os.path.join(out_dir, "wall_s.txt")
    return float(open(p).read()) if os.path.exists(p) else float("nan")


def failure_of(run_dir, rc):
    side, msg = find_failure(run_dir)
    if rc not in (None, 0) and side is None:
        side, msg = "unknown", f"run_coupled.sh exit {rc}"
    return dict(side=side, message=msg, time_s=error_time(msg), run_rc=rc)


def legend(ax, **kw):
    if ax.get_legend_handles_labels()[0]:
        ax.legend(**kw)


def ke_floor(*series):
    """A lower limit for a log plot of energies: the first frame's KE is 0 (start at rest)."""
    pos = np.concatenate([x[x > 0] for x in series])
    return max(float(pos.min()) / 3, 1e-8 * float(pos.max())) if len(pos) else 1e-16


def plot_history(t, col, geometry, label, path):
    d_a = geometry["archimedes_draft_m"]
    fig, axs = plt.subplots(2, 2, figsize=(12, 7.5), sharex=True)
    ax = axs[0, 0]
    ax.plot(t, 1e3 * col["draft"], label="draft (submerged area / B)")
    ax.plot(t, 1e3 * col["lowest"], lw=0.8, label="lowest disc edge below surface")
    ax.axhline(1e3 * d_a, c="k", ls="--", label=f"Archimedes, DEM mass ({1e3*d_a:.2f} mm)")
    ax.axhline(1e3 * geometry["continuum_envelope_draft_m"], c="0.5", ls=":",
               label="Archimedes, continuum of the envelope")
    ax.set_ylabel("depth below free surface [mm]")
    legend(ax, fontsize=7)
    ax = axs[0, 1]
    ax.plot(t, col["heel_deg"], label="heel (rigid fit)")
    ax.plot(t, col["heel_pa_deg"], lw=0.8, ls="--", label="principal axis (mod 180)")
    ax.set_ylabel("heel [deg]")
    legend(ax, fontsize=7)
    ax = axs[1, 0]
    ax.plot(t, 1e3 * (col["com_x"] - col["com_x"][0]), label="x - x0")
    ax.plot(t, 1e3 * (col["com_y"] - col["com_y"][0]), label="y - y0")
    ax.set_ylabel("centre of mass [mm]")
    ax.set_xlabel("t [s]")
    legend(ax, fontsize=7)
    ax = axs[1, 1]
    lo = ke_floor(col["ke"], col["ke_internal"])
    for k, lab in (("ke", "total"), ("ke_rigid", "rigid body"), ("ke_internal", "internal")):
        ax.semilogy(t, np.maximum(col[k], lo), label=lab)
    ax.set_ylim(bottom=lo)
    ax.set_ylabel("kinetic energy [J/m]")
    ax.set_xlabel("t [s]")
    ax2 = ax.twinx()
    vlo = ke_floor(col["v_internal_rms"])
    ax2.semilogy(t, np.maximum(col["v_internal_rms"], vlo), c="k", lw=0.7, ls=":",
                 label="internal rms speed")
    ax2.set_ylim(bottom=vlo)
    ax2.set_ylabel("internal rms speed [m/s] (dotted)")
    legend(ax, fontsize=7, loc="upper left")
    for a in axs.flat:
        a.grid(alpha=0.3)
    fig.suptitle(label)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_ke_draft(t, col, geometry, label, failure, noise, path):
    d_a = geometry["archimedes_draft_m"]
    fig, axs = plt.subplots(4, 1, figsize=(9, 11), sharex=True)
    lo = ke_floor(col["ke"], col["ke_internal"])
    axs[0].semilogy(t, np.maximum(col["ke"], lo), label="KE total")
    axs[0].semilogy(t, np.maximum(col["ke_internal"], lo), label="KE internal (KE - rigid)")
    axs[0].set_ylim(bottom=lo)
    axs[0].set_ylabel("kinetic energy [J/m]")
    axs[1].plot(t, 1e3 * col["draft"], label="draft (mean submerged depth)")
    axs[1].axhline(1e3 * d_a, c="k", ls="--", label=f"Archimedes (DEM mass) {1e3*d_a:.2f} mm")
    axs[1].set_ylabel("draft [mm]")
    if noise is not None:
        axs[2].semilogy(noise["bin_start"] + 0.005, np.maximum(noise["std"], 1e-3),
                        label="std of the per-window fluid force over 0.01 s / weight")
        axs[2].semilogy(noise["bin_start"] + 0.005, np.maximum(np.abs(noise["mean"]), 1e-3),
                        label="|mean fluid force over 0.01 s| / weight")
        axs[2].axhline(1.0, c="k", lw=0.6)
    else:
        axs[2].plot(t, col["buoyancy_ratio"], label="fluid force / weight (frames)")
    axs[2].set_ylabel("fluid force / weight")
    axs[2].set_xlabel("t [s]")
    if failure["side"]:
        tf = failure["time_s"] if failure["time_s"] is not None else t[-1]
        for a in axs:
            a.axvline(tf, c="r", lw=0.8)
        axs[0].text(tf, axs[0].get_ylim()[1], f" {failure['side']} failed, t = {tf:.3f} s",
                    color="r", va="top", fontsize=8)
    for a in axs:
        a.grid(alpha=0.3)
        legend(a, fontsize=8)
    fig.suptitle(label)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_snapshots(fl, so, rows, path, n=6):
    t_last = rows[-1]["t"]
    times = np.linspace(0.0, t_last, n)
    so_t = np.array([f["time"] for f in so])
    fl_t = np.array([f["time"] for f in fl])
    cx, cy = rows[0]["com_x"], rows[0]["com_y"]
    fig, axes = plt.subplots(2, (n + 1) // 2, figsize=(15, 6.5), constrained_layout=True)
    sc = None
    for ax, tq in zip(axes.flat, times):
        ks = int(np.argmin(np.abs(so_t - tq)))
        kf = int(np.argmin(np.abs(fl_t - so_t[ks])))
        ff, fs = fl[kf], so[ks]
        pf = ff["position"]
        fluid = ff["kind"] == 0
        near = (np.abs(pf[:, 0] - cx) < 0.05) & (np.abs(pf[:, 1] - cy) < 0.03)
        speed = np.hypot(ff["velocity"][:, 0], ff["velocity"][:, 1])
        ax.scatter(pf[near & ~fluid, 0], pf[near & ~fluid, 1], s=1, c="0.6")
        sc = ax.scatter(pf[near & fluid, 0], pf[near & fluid, 1], s=3, c=speed[near & fluid],
                        cmap="viridis", vmin=0, vmax=0.1)
        ps = fs["position"]
        ax.scatter(ps[:, 0], ps[:, 1], s=2, c="tab:red")
        ys = rows[min(ks, len(rows) - 1)]["surface_y"]
        if np.isfinite(ys):
            ax.axhline(ys, c="tab:blue", lw=0.6, ls="--")
        ax.set_title(f"t = {fs['time']:.2f} s", fontsize=9)
        ax.set_aspect("equal")
        ax.set_xlim(cx - 0.05, cx + 0.05)
        ax.set_ylim(cy - 0.03, cy + 0.03)
    if sc is not None:
        fig.colorbar(sc, ax=axes, label="water speed [m/s] (block discs red)", shrink=0.7)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--case", default=os.path.join(ROOT, "configs", "floating_block.toml"))
    ap.add_argument("--out", default=os.path.join(ROOT, "runs", "validation", "floating_block"))
    ap.add_argument("--no-run", action="store_true", help="only post-process an existing run")
    ap.add_argument("--threads", default="1")
    ap.add_argument("--cpu", help="passed to run_coupled.sh (auto|none|K; default auto)")
    ap.add_argument("--build", help="passed to run_coupled.sh (default build/)")
    ap.add_argument("--compare", action="append", default=[], metavar="RUN_DIR[=LABEL]",
                    help="another run of a floating case to plot beside this one")
    ap.add_argument("--expect-stable", action="store_true",
                    help="exit 1 unless the run reached its end time upright without failing")
    a = ap.parse_args()
    rc = None
    if not a.no_run:
        if not os.path.exists(a.case):
            fail(f"case file {a.case} not found")
        t0 = time.time()
        rc = subprocess.call([os.path.join(ROOT, "scripts", "run_coupled.sh"), a.case,
                              "--out", a.out, "--threads", a.threads]
                             + (["--cpu", a.cpu] if a.cpu else [])
                             + (["--build", a.build] if a.build else []))
        wall = time.time() - t0
        os.makedirs(a.out, exist_ok=True)
        with open(os.path.join(a.out, "wall_s.txt"), "w") as f:
            f.write(f"{wall}\n")
        with open(os.path.join(a.out, "run_rc.txt"), "w") as f:
            f.write(f"{rc}\n")
        if rc != 0:
            print(f"validate_floating_body: the coupled run failed (exit {rc}); reporting up to "
                  "where it got", file=sys.stderr)
    else:
        if not os.path.isdir(a.out):
            fail(f"run directory {a.out} not found")
        p = os.path.join(a.out, "run_rc.txt")
        if os.path.exists(p):
            rc = int(open(p).read())
    wall = run_wall(a.out)

    case, case_path, rows, geo, fl, so, end_time, have_w, noise = analyse(a.out, a.case)
    failure = failure_of(a.out, rc)
    figs, t, col = figures_of(rows, geo, end_time, failure, noise)
    coupling = case.get("coupling", {})
    scheme = coupling.get("scheme", "serial_explicit (default)")
    window = coupling.get("window")
    label = f"{case['case'].get('name', '?')}: {scheme}, window {window} s"

    mm = 1e3
    print(f"\nFloating body ({label}), run {a.out}")
    print(f"block: {geo['discs']} discs r = {mm*geo['radius_m']:.2f} mm, envelope "
          f"{mm*geo['width_B_m']:.2f} x {mm*geo['height_H_m']:.3f} mm; mass "
          f"{geo['mass_kg_per_m']:.5f} kg/m ({geo['mass_source']})")
    print(f"  = {100*geo['dem_over_continuum_cells']:.1f} % of a continuum over the discs' "
          f"hexagonal cells, {100*geo['dem_over_continuum_envelope']:.1f} % of one filling the "
          f"envelope")
    print(f"Archimedes (DEM mass): submerged area {geo['archimedes_area_m2']:.4e} m^2, draft "
          f"{mm*geo['archimedes_draft_m']:.3f} mm (continuum envelope: "
          f"{mm*geo['continuum_envelope_draft_m']:.3f} mm); start draft "
          f"{mm*geo['start_draft_m']:.3f} mm")
    print(f"metacentric height GM = KB + BM - KG = {mm*geo['KB_m']:.2f} + {mm*geo['BM_m']:.2f} "
          f"- {mm*geo['KG_m']:.2f} = {mm*geo['GM_m']:+.2f} mm")
    print(f"\n{'t [s]':>7} {'draft':>7} {'lowest':>7} {'heel':>7} {'x_G-x0':>7} {'y_G-y0':>7} "
          f"{'buoy/W':>7} {'KE':>10} {'KE_int':>10} {'v_int':>9}")
    print(f"{'':7} {'[mm]':>7} {'[mm]':>7} {'[deg]':>7} {'[mm]':>7} {'[mm]':>7} {'':>7} "
          f"{'[J/m]':>10} {'[J/m]':>10} {'[m/s]':>9}")
    step = max(1, len(rows) // 30)
    pick = list(range(0, len(rows), step))
    if pick[-1] != len(rows) - 1:
        pick.append(len(rows) - 1)
    for k in pick:
        r = rows[k]
        print(f"{r['t']:7.3f} {mm*r['draft']:7.3f} {mm*r['lowest']:7.3f} {r['heel_deg']:7.2f} "
              f"{mm*(r['com_x']-rows[0]['com_x']):7.3f} {mm*(r['com_y']-rows[0]['com_y']):7.3f} "
              f"{r['buoyancy_ratio']:7.3f} {r['ke']:10.3e} {r['ke_internal']:10.3e} "
              f"{r['v_internal_rms']:9.2e}")
    print(f"\ndraft while quiet (internal rms speed < {QUIET_V} m/s, 0-{figs['quiet_until_s']:.3f}"
          f" s): mean {mm*figs['draft_mean_quiet_m']:.3f} mm = "
          f"{figs['draft_over_archimedes_quiet']:.3f} x Archimedes; fluid force / weight "
          f"{figs['buoyancy_over_weight_quiet']:.3f}")
    print(f"draft over the last 0.5 s reached: {mm*figs['draft_mean_last_0p5s_m']:.3f} mm "
          f"(range {mm*figs['draft_min_last_0p5s_m']:.3f}-{mm*figs['draft_max_last_0p5s_m']:.3f})"
          f" = {figs['draft_over_archimedes_last_0p5s']:.3f} x Archimedes; fluid force / weight "
          f"{figs['buoyancy_over_weight_last_0p5s']:.3f}")
    print(f"heel: max |heel| {figs['heel_max_abs_deg']:.2f} deg, final "
          f"{figs['heel_final_deg']:.2f} deg; past 10 deg: {ft(figs['heel_past_10deg_at_s'])}, "
          f"capsized (|heel| > {CAPSIZE_DEG:.0f} deg): {ft(figs['capsized_at_s'])}")
    print(f"centre of mass: x {mm*figs['com_x_range_m'][0]:.2f}-{mm*figs['com_x_range_m'][1]:.2f}"
          f" mm, y {mm*figs['com_y_range_m'][0]:.2f}-{mm*figs['com_y_range_m'][1]:.2f} mm")
    print(f"internal rms speed: {figs['v_internal_rms_second_frame']:.3g} m/s at the second "
          f"frame, max {figs['v_internal_rms_max']:.3g} m/s at t = "
          f"{figs['v_internal_rms_max_at_s']:.3f} s; past 0.1 m/s: "
          f"{ft(figs['v_internal_past_0p1_at_s'])}, past 1 m/s: "
          f"{ft(figs['v_internal_past_1_at_s'])}; fastest disc relative to the rigid motion "
          f"{figs['v_internal_disc_max']:.3g} m/s"
          + ("" if have_w else " (frames without angular_velocity: translational only)"))
    print(f"KE: {figs['ke_second_frame_J_per_m']:.3g} J/m at the second frame, max "
          f"{figs['ke_max_J_per_m']:.3g} J/m at t = {figs['ke_max_at_s']:.3f} s (internal max "
          f"{figs['ke_internal_max_J_per_m']:.3g})")
    if noise is not None:
        print(f"fluid force noise (std of the per-window force over 0.01 s / weight): "
              f"{figs['force_noise_first_bins']:.3g} over the first 0.05 s, max "
              f"{figs['force_noise_max']:.3g}; past 1: {ft(figs['force_noise_past_1_at_s'])}, "
              f"past 10: {ft(figs['force_noise_past_10_at_s'])}"
              + (f"; dominant frequency before it passed 1: "
                 f"{figs['force_noise_frequency_hz']:.0f} Hz"
                 if figs["force_noise_frequency_hz"] else ""))
    if failure["side"]:
        print(f"FAILED: the {failure['side']} at t = {failure['time_s']} s: {failure['message']}")
    print(f"last frame t = {figs['t_last_frame']:.3f} s of end_time {end_time} s: "
          f"{'completed' if figs['completed'] else 'stopped early'}; wall {wall:.1f} s")

    summary = dict(case=case_path, run_dir=a.out, scheme=scheme, window_s=window,
                   end_time_s=end_time, wall_s=wall, rotational_ke_included=have_w,
                   definitions=__doc__.split("Definitions")[1].strip(),
                   geometry=geo, figures=figs, capsize_threshold_deg=CAPSIZE_DEG,
                   series={k: [float(v) for v in col[k]] for k in col},
                   force_bins=None if noise is None else dict(
                       bin_s=0.01, start_s=noise["bin_start"].tolist(),
                       mean_over_weight=noise["mean"].tolist(),
                       std_over_weight=noise["std"].tolist()))
    with open(os.path.join(a.out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
    plot_history(t, col, geo, label, os.path.join(a.out, "floating_history.png"))
    plot_ke_draft(t, col, geo, label, failure, noise,
                  os.path.join(a.out, "floating_ke_draft.png"))
    plot_snapshots(fl, so, rows, os.path.join(a.out, "floating_snapshots.png"))
    if a.compare:
        compare(a, label, t, col, geo, noise)
    print(f"summary.json and PNGs in {a.out}")
    if a.expect_stable and not (figs["completed"] and figs["capsized_at_s"] is None):
        sys.exit(1)


def compare(a, label, t, col, geo, noise):
    runs = [(label, t, col, noise)]
    rows_out = []
    for spec in a.compare:
        d, _, lab = spec.partition("=")
        if not os.path.isdir(d):
            fail(f"--compare run directory {d} not found")
        case, _, rows, g2, _, _, end_time, _, noise2 = analyse(d)
        p = os.path.join(d, "run_rc.txt")
        fl = failure_of(d, int(open(p).read()) if os.path.exists(p) else None)
        f2, t2, c2 = figures_of(rows, g2, end_time, fl, noise2)
        cp = case.get("coupling", {})
        lab = lab or f"{os.path.basename(os.path.normpath(d))}: " \
            f"{cp.get('scheme', 'serial_explicit')}, {cp.get('window')} s"
        runs.append((lab, t2, c2, noise2))
        rows_out.append(dict(label=lab, run_dir=d, **{k: f2[k] for k in (
            "t_last_frame", "completed", "blew_up", "capsized_at_s", "heel_max_abs_deg",
            "draft_over_archimedes_last_0p5s", "v_internal_rms_max", "v_internal_past_1_at_s")},
            failure_time_s=fl["time_s"]))
    with open(os.path.join(a.out, "compare.json"), "w") as f:
        json.dump(rows_out, f, indent=1)
    fig, axs = plt.subplots(4, 1, figsize=(9, 11), sharex=True)
    lo = ke_floor(*[cc["ke_internal"] for _, _, cc, _ in runs])
    axs[0].set_ylim(bottom=lo)
    for lab, tt, cc, nz in runs:
        axs[0].semilogy(tt, np.maximum(cc["ke_internal"], lo), label=lab)
        axs[1].plot(tt, 1e3 * cc["draft"], label=lab)
        axs[2].plot(tt, cc["heel_deg"], label=lab)
        if nz is not None:
            axs[3].semilogy(nz["bin_start"] + 0.005, np.maximum(nz["std"], 1e-3), label=lab)
    axs[3].set_ylabel("fluid force noise / weight")
    axs[1].axhline(1e3 * geo["archimedes_draft_m"], c="k", ls="--", label="Archimedes")
    axs[0].set_ylabel("internal KE [J/m]")
    axs[1].set_ylabel("draft [mm]")
    axs[2].set_ylabel("heel [deg]")
    axs[3].set_xlabel("t [s]")
    for ax in axs:
        ax.grid(alpha=0.3)
        legend(ax, fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "floating_compare.png"), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()
