"""LAMMPS, driven through its Python interface, as the solid: the lattice written as a data
file, central harmonic bonds, fixes for the clamp, the fluid's forces, damping and gravity,
and a run of n velocity-Verlet steps per coupling window.

Styles used (all in Debian's LAMMPS 20220106 build): atom_style bond (MOLECULE),
bond_style harmonic (MOLECULE; E = K (r − r0)², so K = k/2), fix nve, fix enforce2d,
fix external pf/array (the fluid's forces, set from Python each window), fix viscous,
fix gravity.
"""
from __future__ import annotations

import ctypes
import math
import os
import time

import numpy as np


def open_lammps(log_path: str):
    """A LAMMPS instance. Debian ships liblammps.so (unversioned) only in liblammps-dev, which
    python3-lammps does not depend on; without it the versioned liblammps.so.0 is loaded."""
    import lammps
    import lammps.core

    original = lammps.core.CDLL

    def cdll(path, mode=ctypes.DEFAULT_MODE):
        if os.path.basename(path) == "liblammps.so":
            try:
                return original(path, mode)
            except OSError:
                return original("liblammps.so.0", mode)
        return original(path, mode)

    lammps.core.CDLL = cdll
    try:
        return lammps.lammps(cmdargs=["-screen", "none", "-log", log_path, "-nocite"])
    finally:
        lammps.core.CDLL = original


class LammpsSolid:
    """The lattice in LAMMPS. Atom ids are lattice index + 1; type 1 free, type 2 clamped."""

    FLUID_FIX = "fluid"

    def __init__(self, lattice, solid: dict, gravity, run_dir: str):
        self.lattice = lattice
        r = lattice.radius
        delta = solid["thickness"]
        self.thickness = delta
        self.mass = solid["density"] * math.pi * r * r * delta * solid["mass_scale"]
        from solid_config import bond_stiffness
        self.k = bond_stiffness(solid)
        # Δt = safety √(m/Σk) over a full disc's six bonds (solid_dem's rule; leapfrog and
        # velocity Verlet are stable below √2 √(m/Σk) by Gershgorin's bound).
        self.stable_dt = solid["time_step_safety"] * math.sqrt(self.mass / (6.0 * self.k))
        self.dt = None
        self.steps = 0
        self.run_seconds = 0.0
        self.lmp = open_lammps(os.path.join(run_dir, "lammps.log"))
        data = os.path.join(run_dir, "lammps_gate.data")
        self._write_data(data)
        cmds = [
            "units si", "dimension 2", "boundary s s p", "atom_style bond",
            # Keep the local order fixed and a tag -> index map, for the exchanges.
            "atom_modify map array sort 0 0.0",
            "bond_style harmonic",
            f"read_data {data}",
            f"bond_coeff 1 {self.k / 2.0:.17g} {2.0 * r:.17g}",
            # No pair style: bonded neighbours only (the gate does not break).
            f"comm_modify cutoff {4.0 * r:.17g}",
            "group free type 1", "group clamp type 2",
            "velocity all set 0.0 0.0 0.0",
            "fix integrate free nve",
            f"fix {self.FLUID_FIX} free external pf/array 1",
        ]
        d = solid["damping"]
        if d["model"] == "viscous":
            # F = −γ v with γ = c m: mass-proportional damping at rate c.
            cmds.append(f"fix damping free viscous {d['viscous_rate'] * self.mass:.17g}")
        g = math.hypot(gravity[0], gravity[1])
        if g > 0:
            # Gravity on the true mass: the acceleration is g / mass_scale.
            cmds.append(f"fix gravity free gravity {g / solid['mass_scale']:.17g} vector "
                        f"{gravity[0] / g:.17g} {gravity[1] / g:.17g} 0.0")
        cmds += ["fix flat all enforce2d",  # last: zeroes z after the other fixes
                 "thermo 0"]
        for c in cmds:
            self.lmp.command(c)
        self.natoms = int(self.lmp.get_natoms())
        if self.natoms != lattice.size:
            raise RuntimeError(f"LAMMPS read {self.natoms} atoms, the lattice has {lattice.size}")
        self._started = False
        self._forces_changed = False

    def _write_data(self, path: str) -> None:
        L = self.lattice
        r = L.radius
        pad = 10 * r
        with open(path, "w") as f:
            f.write("elastic gate: hexagonal lattice of bonded discs (solid_lammps)\n\n")
            f.write(f"{L.size} atoms\n{len(L.bonds)} bonds\n2 atom types\n1 bond types\n\n")
            f.write(f"{L.x.min() - pad:.17g} {L.x.max() + pad:.17g} xlo xhi\n")
            f.write(f"{L.y.min() - pad:.17g} {L.y.max() + pad:.17g} ylo yhi\n")
            f.write(f"{-r:.17g} {r:.17g} zlo zhi\n\n")
            f.write(f"Masses\n\n1 {self.mass:.17g}\n2 {self.mass:.17g}\n\n")
            f.write("Atoms # bond\n\n")
            for k in range(L.size):
                f.write(f"{k + 1} 1 {2 if L.clamped[k] else 1} {L.x[k]:.17g} {L.y[k]:.17g} 0.0\n")
            f.write("\nBonds\n\n")
            for b, (i, j) in enumerate(L.bonds):
                f.write(f"{b + 1} 1 {i + 1} {j + 1}\n")

    def set_time_step(self, window: float) -> int:
        """Substeps per window (the window split evenly at or below the stable step)."""
        n = max(1, math.ceil(window / self.stable_dt * (1 - 1e-12)))
        self.dt = window / n
        self.lmp.command(f"timestep {self.dt:.17g}")
        self.lmp.command("run 0")
        self._started = True
        return n

    def _order(self) -> np.ndarray:
        """Local index of each lattice index."""
        tags = np.array(self.lmp.numpy.extract_atom("id")[: self.natoms], dtype=np.int64)
        order = np.empty(self.natoms, dtype=np.int64)
        order[tags - 1] = np.arange(self.natoms)
        return order

    def state(self, indices: np.ndarray):
        """(ids, x, y, vx, vy) of lattice `indices`: positions and velocities now."""
        local = self._order()[indices]
        x = self.lmp.numpy.extract_atom("x")
        v = self.lmp.numpy.extract_atom("v")
        return (indices + 1, x[local, 0].copy(), x[local, 1].copy(), v[local, 0].copy(),
                v[local, 1].copy())

    def positions(self):
        order = self._order()
        x = self.lmp.numpy.extract_atom("x")
        v = self.lmp.numpy.extract_atom("v")
        return x[order, 0].copy(), x[order, 1].copy(), v[order, 0].copy(), v[order, 1].copy()

    def set_forces(self, indices: np.ndarray, fx: np.ndarray, fy: np.ndarray) -> None:
        """The fluid's force (per unit thickness) on lattice `indices`, times the thickness δ;
        held over the window by fix external."""
        f = self.lmp.numpy.fix_external_get_force(self.FLUID_FIX)
        f[:, :] = 0.0
        local = self._order()[indices]
        f[local, 0] = fx * self.thickness
        f[local, 1] = fy * self.thickness
        self._forces_changed = True

    def steps_within(self, seconds: float) -> int:
        """Steps that take about `seconds` of wall time at the speed measured so far (all of
        them when `seconds` is 0, i.e. no heartbeats are asked for)."""
        if not seconds > 0:
            return 1 << 30
        if self.steps == 0 or self.run_seconds <= 0:
            return 50
        return max(1, int(seconds * self.steps / self.run_seconds))

    def run(self, n: int) -> None:
        """n velocity-Verlet steps. The first run after set_forces() does LAMMPS's setup
        (pre yes), which recomputes the forces with the new external ones before the first
        half-kick; `run ... pre no` skips the setup and would start the window with the force
        array of the previous window's last step, i.e. apply the fluid's force of window n − 1
        for the first half step of window n (README: the coupled instability this caused)."""
        t0 = time.perf_counter()
        pre = "yes" if self._forces_changed else "no"
        self._forces_changed = False
        self.lmp.command(f"run {n} pre {pre} post no")
        self.run_seconds += time.perf_counter() - t0
        self.steps += n

    def close(self) -> None:
        self.lmp.close()
