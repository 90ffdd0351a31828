#!/usr/bin/python3
"""A fake fluid for testing a solid through the real coupler: a pressure p on the upstream
(−x) face of the gate, pushing in +x, ramped up linearly over --ramp seconds and then held.

  /usr/bin/python3 solid_lammps/fake_fluid.py CASE.toml --out DIR --pressure 20 [--ramp 0.02]
                   [--below 0.079] [--profile uniform|hydrostatic --depth H --density RHO]

The face is chosen in window 0: the interface particles within 1.01 r of the smallest x (rows
along x: the first disc of every row; rows along y: the whole first row) whose centre lies
below --below (the clamp line). Each gets p × (its spacing along y) × 1 m: a load q = p [N/m per
unit thickness] on the free length. The reaction is the exact opposite sum (a real fluid reports
the force the solid applied on it).
"""
import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                "python"))
from sphdem_coupling import Participant, participant_options  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case")
    ap.add_argument("--out", required=True, help="run directory shared with the coupler")
    ap.add_argument("--pressure", type=float, default=0.0, help="Pa (uniform profile)")
    ap.add_argument("--ramp", type=float, default=0.02, help="s to reach the full load")
    ap.add_argument("--below", type=float, default=math.inf, help="load only discs below this y")
    ap.add_argument("--profile", choices=("uniform", "hydrostatic"), default="uniform")
    ap.add_argument("--depth", type=float, default=0.14, help="free surface y (hydrostatic)")
    ap.add_argument("--density", type=float, default=1000.0, help="kg/m^3 (hydrostatic)")
    ap.add_argument("--gravity", type=float, default=9.81, help="m/s^2 (hydrostatic)")
    a = ap.parse_args()
    face = None
    with Participant("fake_fluid", "fluid", **participant_options(a.case, a.out)) as p:
        p.initialize()
        while p.is_coupling_ongoing():
            if p.is_window_start():
                s = p.read_state()
                if face is None:
                    r = float(s.radius[0])
                    on_face = (s.x <= s.x.min() + 1.01 * r) & (s.y < a.below)
                    face = set(s.ids[on_face].tolist())
                    # Tributary height of each face disc: the spacing of the face discs along y
                    # (√3 r with rows along x, 2r with rows along y).
                    spacing = float(np.median(np.diff(np.sort(s.y[on_face]))))
                    print(f"fake_fluid: {len(face)} discs on the upstream face, spacing "
                          f"{spacing:g} m", flush=True)
                t_mid = p.time() + 0.5 * p.window_size
            p.advance(p.max_time_step_size())
            if p.is_window_complete():
                ramp = min(1.0, t_mid / a.ramp) if a.ramp > 0 else 1.0
                loaded = np.array([i in face for i in s.ids.tolist()])
                if a.profile == "uniform":
                    pressure = np.full(len(s), a.pressure)
                else:
                    pressure = a.density * a.gravity * np.maximum(a.depth - s.y, 0.0)
                fx = np.where(loaded, ramp * pressure * spacing, 0.0)
                fy = np.zeros(len(s))
                p.write_forces(s.ids, fx, fy, reaction_x=-fx.sum(), reaction_y=0.0)
        p.finalize()
    return 0


if __name__ == "__main__":
    sys.exit(main())
