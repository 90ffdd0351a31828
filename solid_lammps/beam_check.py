#!/usr/bin/python3
"""The LAMMPS gate as a cantilever under a uniform load, through the real coupler with the fake
fluid: tip deflection at equilibrium vs Euler–Bernoulli δ = q L⁴ / (8 E I).

  /usr/bin/python3 solid_lammps/beam_check.py --coupler build/coupler/coupler [--pressure 20]
                   [--rows y --radius 0.000469] [--end-time 0.3] [--out DIR]

Two thicknesses are compared: the outer envelope of the discs (the paper's h for its
cantilever; 5 mm for the gate) and the lattice's area per unit length (each disc stands for
2√3 r² of area). L is the free length 0.079 m (from the tip's edge to the clamp line).
"""
import argparse
import math
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))

CASE = """[case]
name = "gate_beam"
description = "LAMMPS gate as a cantilever under a uniform fake-fluid load"
end_time = {end_time!r}
gravity = [0.0, 0.0]     # beam theory: the load alone

[coupling]
window = {window!r}
timeout = 30.0
solid_program = "lammps"

[output]
frame_interval = 0.05

[solid]
density = 1100.0
youngs_modulus = {E!r}
poisson_ratio = 0.3333333333333333
thickness = 1.0

[solid.damping]
# c = 2 ω₁, ω₁ = 3.516 √(EI/(m' L⁴)) ≈ 80 rad/s: the first mode critically damped.
model = "viscous"
viscous_rate = {c!r}

[[solid.bodies]]
name = "gate"
origin = [0.1, 0.0]
size = {size!r}
radius = {radius!r}
row_direction = "{rows}"

[[solid.boundaries]]
name = "clamp"
kind = "clamp"
min = [0.0, 0.079]
max = [1.0, 1.0]
"""


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--coupler", required=True)
    ap.add_argument("--pressure", type=float, default=20.0, help="Pa: q = p × 1 m")
    ap.add_argument("--end-time", type=float, default=0.3)
    ap.add_argument("--window", type=float, default=1e-3)
    ap.add_argument("--youngs-modulus", type=float, default=12e6)
    ap.add_argument("--rows", choices=("x", "y"), default="y", help="row direction")
    ap.add_argument("--radius", type=float, default=0.000469,
                    help="m; 0.000469 puts 6 rows along y in the 5 mm (envelope 4.9996 mm)")
    ap.add_argument("--out", default="")
    a = ap.parse_args()
    sys.path.insert(0, HERE)
    import lattice
    E, L, r = a.youngs_modulus, 0.079, a.radius
    size = [0.005, L + 3 * (2 * r if a.rows == "y" else math.sqrt(3) * r) + 1e-6]
    lat = lattice.build({"origin": [0.1, 0.0], "size": size, "radius": r, "row_direction": a.rows},
                        [{"min": [0.0, L], "max": [1.0, 1.0]}])
    h_eff = (~lat.clamped).sum() * 2 * math.sqrt(3) * r * r / L
    h_nominal = lat.x.max() - lat.x.min() + 2 * r
    rho_eff = 1100.0 * math.pi / (2 * math.sqrt(3))  # disc mass ρπr²δ per lattice area 2√3 r²
    omega1 = 3.516 * math.sqrt(E * h_eff ** 3 / 12 / (rho_eff * h_eff * L ** 4))
    out = a.out or tempfile.mkdtemp(prefix="gate_beam_")
    os.makedirs(out, exist_ok=True)
    case = os.path.join(out, "case.toml")
    with open(case, "w") as f:
        f.write(CASE.format(end_time=a.end_time, window=a.window, E=E, c=round(2 * omega1, 1),
                            size=size, radius=r, rows=a.rows))
    env = dict(os.environ)
    logs = {n: open(os.path.join(out, f"{n}.out"), "w") for n in ("coupler", "fluid", "solid")}
    procs = {
        "coupler": subprocess.Popen([a.coupler, case, "--out", out], stdout=logs["coupler"],
                                    stderr=subprocess.STDOUT),
        "fluid": subprocess.Popen([sys.executable, os.path.join(HERE, "fake_fluid.py"), case,
                                   "--out", out, "--pressure", str(a.pressure), "--ramp", "0.02",
                                   "--below", "0.079"], stdout=logs["fluid"],
                                  stderr=subprocess.STDOUT, env=env),
        "solid": subprocess.Popen([sys.executable, os.path.join(HERE, "lammps_solid.py"), case,
                                   "--out", out], stdout=logs["solid"], stderr=subprocess.STDOUT,
                                  env=env),
    }
    rc = {}
    for name, p in procs.items():
        try:
            rc[name] = p.wait(300)
        except subprocess.TimeoutExpired:
            p.kill()
            rc[name] = "timeout"
    for f in logs.values():
        f.close()
    if any(v != 0 for v in rc.values()):
        print(f"beam_check: a process failed: {rc}; logs in {out}")
        for n in rc:
            print(f"--- {n}\n" + open(os.path.join(out, f"{n}.out")).read()[-1500:])
        return 1
    with h5py.File(os.path.join(out, "solid_lammps.h5"), "r") as h5:
        t = h5["series/time"][:]
        dx = h5["series/tip_dx"][:]
        ke = h5["series/kinetic_energy"][:]
        final = float(h5["series"].attrs["final_tip_dx"])
        rate = float(h5.attrs["particle_steps_per_s"])
    with h5py.File(os.path.join(out, "coupling.h5"), "r") as h5:
        rows = h5["windows/window"].shape[0]
        residual = float(np.max(h5["windows/residual"][:]))
        total = float(h5["windows/force_x"][-1])
    q = a.pressure * 1.0
    print(f"lattice: {lat.size} discs, r = {r * 1e3:g} mm, rows along {a.rows}; tip = the bottom disc "
          "nearest the centre line")
    for label, h in ((f"h = {h_nominal * 1e3:.3f} mm (outer envelope)", h_nominal),
                     (f"h = {h_eff * 1e3:.3f} mm (lattice area per length)", h_eff)):
        theory = q * L ** 4 / (8 * E * h ** 3 / 12)
        print(f"beam theory, {label}: {theory * 1e3:.4f} mm; LAMMPS {final * 1e3:.4f} mm "
              f"({100 * (final - theory) / theory:+.2f} %)")
    late = t > 0.75 * t[-1]
    print(f"total load {total:.4f} N (q L = {q * L:.4f} N); last quarter: tip dx from "
          f"{dx[late].min() * 1e3:.4f} to {dx[late].max() * 1e3:.4f} mm, kinetic energy "
          f"{ke[-1]:.3g} J; {rows} windows recorded, largest residual {residual:.2g} N; "
          f"{rate:.3g} particle-steps/s; run in {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
