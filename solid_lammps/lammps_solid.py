#!/usr/bin/python3
"""lammps_solid: LAMMPS as the SOLID participant of a coupled run (e.g. the elastic gate).

  /usr/bin/python3 solid_lammps/lammps_solid.py CASE.toml [--out DIR] [--coupled]
                   [--threads N] [--log-level info] [--config-reference]

Reads [case], [output] and [solid] of the case file (solid_dem's key names; see
solid_config.py or --config-reference), builds the gate as a hexagonal lattice of discs with
central harmonic bonds in LAMMPS, and runs the adapter loop of proto/README.md: at each window
start it sends the surface discs (fewer than 6 bonds) as the InterfaceState, applies the fluid's
forces with fix external and subcycles LAMMPS through the window at its stable step. Writes
DIR/solid_lammps.h5 (series: tip displacement per window; frames every [output]
frame_interval) and DIR/lammps.log.
"""
from __future__ import annotations

import argparse
import logging
import math
import os
import sys
import time

_HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, _HERE)
sys.path.insert(0, os.path.join(os.path.dirname(_HERE), "python"))

import numpy as np  # noqa: E402

import lattice as lattice_mod  # noqa: E402
import solid_config  # noqa: E402
from schema import ConfigError  # noqa: E402

log = logging.getLogger("lammps_solid")

# Why this solid cannot take part in an implicit scheme (shown in the coupler's refusal).
NO_WINDOW_ITERATIONS = ("lammps_solid.py cannot redo a coupling window: it has no in-memory "
                        "save and restore of the LAMMPS state (positions, velocities, bond and "
                        "fix state) at a window's start")


class SolidWriter:
    """DIR/solid_lammps.h5: /series (one row per window, flushed) and /frames/NNNNNN, with
    DIR/solid_lammps.xmf beside it (rewritten after every frame) so ParaView opens the frames."""

    COLUMNS = ("time", "tip_dx", "tip_dy", "fluid_fx", "fluid_fy", "kinetic_energy")

    def __init__(self, path: str, lattice, enabled: bool):
        import h5py
        self.enabled = enabled
        self.path = path
        self.times = []
        self.file = h5py.File(path, "w")
        g = self.file.create_group("series")
        for c in self.COLUMNS:
            g.create_dataset(c, shape=(0,), maxshape=(None,), dtype="f8")
        self.file.create_dataset("reference/x", data=lattice.x)
        self.file.create_dataset("reference/y", data=lattice.y)
        self.file.create_dataset("reference/bonds", data=lattice.bonds + 1)
        self.file.create_dataset("reference/clamped", data=lattice.clamped.astype("i1"))
        self.frames = 0
        self.pending = []
        self.file.flush()

    FLUSH_ROWS = 256

    def row(self, values) -> None:
        """One window's row. Rows are written in blocks (with every frame, every FLUSH_ROWS
        windows and at close): resizing six datasets and flushing the file for each row cost
        about 6 ms, more than LAMMPS's steps of a window."""
        self.pending.append(tuple(values))
        if len(self.pending) >= self.FLUSH_ROWS:
            self.flush_rows()

    def flush_rows(self) -> None:
        if not self.pending:
            return
        g = self.file["series"]
        n = g["time"].shape[0]
        block = np.array(self.pending, dtype="f8")
        for k, c in enumerate(self.COLUMNS):
            g[c].resize((n + len(block),))
            g[c][n:] = block[:, k]
        self.pending = []
        self.file.flush()

    def frame(self, t: float, x, y, vx, vy) -> None:
        self.flush_rows()
        if not self.enabled:
            return
        g = self.file.create_group(f"frames/{self.frames:06d}")
        g.attrs["time"] = t
        for name, a in (("x", x), ("y", y), ("vx", vx), ("vy", vy)):
            g.create_dataset(name, data=a)
        g.create_dataset("position", data=np.column_stack([x, y, np.zeros_like(x)]))
        g.create_dataset("velocity", data=np.column_stack([vx, vy, np.zeros_like(vx)]))
        self.frames += 1
        self.times.append(t)
        self.file.flush()
        self._write_xdmf(len(x))

    def _write_xdmf(self, n: int) -> None:
        h5 = os.path.basename(self.path)
        grids = []
        for k, t in enumerate(self.times):
            f = f"{h5}:/frames/{k:06d}"
            grids.append(
                f'<Grid Name="frame{k}" GridType="Uniform"><Time Value="{t!r}"/>'
                f'<Topology TopologyType="Polyvertex" NumberOfElements="{n}"/>'
                f'<Geometry GeometryType="XYZ"><DataItem Dimensions="{n} 3" NumberType="Float" '
                f'Precision="8" Format="HDF">{f}/position</DataItem></Geometry>'
                f'<Attribute Name="velocity" AttributeType="Vector" Center="Node"><DataItem '
                f'Dimensions="{n} 3" NumberType="Float" Precision="8" Format="HDF">{f}/velocity'
                '</DataItem></Attribute></Grid>')
        text = ('<?xml version="1.0"?>\n<Xdmf Version="2.0"><Domain><Grid Name="solid_lammps" '
                'GridType="Collection" CollectionType="Temporal">\n' + "\n".join(grids) +
                "\n</Grid></Domain></Xdmf>\n")
        tmp = self.path[:-3] + ".xmf.tmp"
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, self.path[:-3] + ".xmf")

    def close(self) -> None:
        self.flush_rows()
        self.file.close()


def tip_index(lat) -> int:
    """The free disc farthest from the clamp, nearest the gate's centre line."""
    free = np.flatnonzero(~lat.clamped)
    clamp_y = lat.y[lat.clamped].mean() if lat.clamped.any() else lat.y.max()
    far = np.abs(lat.y[free] - clamp_y)
    candidates = free[far >= far.max() - 1e-3 * lat.radius]
    centre = 0.5 * (lat.x.min() + lat.x.max())
    return int(candidates[np.argmin(np.abs(lat.x[candidates] - centre))])


def run(args) -> int:
    from sphdem_coupling import Participant, coupling_settings, load_case, participant_options

    case = load_case(args.case)
    cfg = solid_config.load(case, args.case)
    coupling = coupling_settings(case, args.case)
    if coupling.solid_program != "lammps":
        log.warning("[coupling] solid_program = %r; this is the LAMMPS solid (solid_program = "
                    "\"lammps\" makes scripts/run_coupled.sh start it)", coupling.solid_program)
    run_dir = args.out or cfg["output"]["directory"] or os.path.join("runs", cfg["case"]["name"])
    os.makedirs(run_dir, exist_ok=True)
    solid = cfg["solid"]
    if solid["tensile_strength"] > 0:
        log.info("[solid] tensile_strength is not used: the harmonic bonds never break")

    lat = lattice_mod.build(solid["bodies"][0], solid["boundaries"])
    if not lat.clamped.any():
        log.warning("no disc is clamped: the gate is free ([[solid.boundaries]] kind = \"clamp\")")
    surface = lat.surface(solid["interface_layers"])
    tip = tip_index(lat)
    from lammps_engine import LammpsSolid
    engine = LammpsSolid(lat, solid, cfg["case"]["gravity"], run_dir)
    log.info("gate: %d discs (r = %g m), %d bonds (k = %.4g N/m), %d clamped, %d on the surface; "
             "stable step %.4g s", lat.size, lat.radius, len(lat.bonds), engine.k,
             int(lat.clamped.sum()), len(surface), engine.stable_dt)
    writer = SolidWriter(os.path.join(run_dir, "solid_lammps.h5"), lat,
                         cfg["output"]["enabled"])
    radius = np.full(len(surface), lat.radius)
    x0, y0 = lat.x[tip], lat.y[tip]
    next_frame = 0.0
    wall0 = time.perf_counter()
    options = participant_options(args.case, run_dir)
    try:
        # The implicit schemes redo a window from its start; this driver cannot put LAMMPS back
        # to the saved state there (its neighbour lists, fix and velocity-Verlet state live in
        # the library), so the coupler refuses it for them, naming this reason.
        with Participant(args.name, "solid", program="lammps_solid.py (LAMMPS "
                         f"{engine.lmp.version()})", supports_window_iterations=False,
                         no_window_iterations_reason=NO_WINDOW_ITERATIONS, **options) as p:
            p.initialize()
            substeps = engine.set_time_step(p.window_size)
            log.info("%d windows of %g s, %d LAMMPS steps of %.4g s each", p.windows,
                     p.window_size, substeps, engine.dt)
            while p.is_coupling_ongoing():
                if p.is_window_start():
                    t = p.time()
                    x, y, vx, vy = engine.positions()
                    if t >= next_frame - 1e-12:
                        writer.frame(t, x, y, vx, vy)
                        next_frame += cfg["output"]["frame_interval"]
                    ids = surface + 1
                    p.write_state(ids, x[surface], y[surface], vx[surface], vy[surface], radius)
                    f = p.read_forces()
                    engine.set_forces(f.ids - 1, f.fx, f.fy)
                    ke = 0.5 * engine.mass * float(np.sum(vx * vx + vy * vy))
                    writer.row((t, x[tip] - x0, y[tip] - y0, float(f.fx.sum()),
                                float(f.fy.sum()), ke))
                # The window at the stable step, in chunks short enough (wall time) for advance()
                # to send the heartbeats that tell the coupler a slow solid is not a dead one.
                left = substeps
                while left > 0:
                    chunk = min(left, engine.steps_within(0.5 * p.heartbeat_interval_s))
                    engine.run(chunk)
                    left -= chunk
                    p.advance(p.max_time_step_size() if left == 0 else chunk * engine.dt)
            x, y, vx, vy = engine.positions()
            writer.frame(p.time(), x, y, vx, vy)
            writer.file["series"].attrs["final_tip_dx"] = x[tip] - x0
            writer.file["series"].attrs["final_tip_dy"] = y[tip] - y0
            p.finalize()
    except BaseException:
        writer.close()  # keep the series up to the failure (a blow-up shows in it)
        raise
    wall = time.perf_counter() - wall0
    rate = lat.size * engine.steps / engine.run_seconds if engine.run_seconds > 0 else float("nan")
    writer.file.attrs["particle_steps_per_s"] = rate
    writer.file.attrs["lammps_seconds"] = engine.run_seconds
    writer.close()
    engine.close()
    log.info("done: %d steps, tip displacement (%.6g, %.6g) m; LAMMPS %.3g s (%.3g particle-steps/s), "
             "wall %.3g s", engine.steps, x[tip] - x0, y[tip] - y0, engine.run_seconds, rate, wall)
    return 0


# The exit codes of the README's table (common/ExitCodes.hpp).
RUN_FAILURE, INPUT_ERROR, PEER_FAILURE = 1, 2, 3


def project_version() -> str:
    """The project's one version, from the checkout's CMakeLists.txt (this driver lives there)."""
    import re
    try:
        with open(os.path.join(os.path.dirname(_HERE), "CMakeLists.txt")) as f:
            m = re.search(r"project\(\w+ VERSION (\S+) ", f.read())
        return m.group(1) if m else "unknown"
    except OSError:
        return "unknown"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description="LAMMPS as the solid participant (elastic gate)")
    ap.add_argument("--version", action="version", version=f"lammps_solid {project_version()}")
    ap.add_argument("case", nargs="?", help="case file (TOML) with [case] [coupling] [solid] [output]")
    ap.add_argument("--out", default="", help="run directory (overrides [output] directory)")
    ap.add_argument("--coupled", action="store_true",
                    help="accepted for scripts/run_coupled.sh; this driver always runs coupled")
    ap.add_argument("--threads", type=int, default=1, help="accepted; LAMMPS runs serial here")
    ap.add_argument("--name", default="lammps_solid", help="participant name in the coupler's log")
    ap.add_argument("--log-level", default="info", choices=("debug", "info", "warning", "error"))
    ap.add_argument("--config-reference", action="store_true",
                    help="print the Markdown reference of the keys and exit")
    args = ap.parse_args(argv)
    if args.config_reference:
        print(solid_config.reference())
        return 0
    logging.basicConfig(level=args.log_level.upper(), stream=sys.stderr,
                        format="[%(asctime)s] [lammps_solid] [%(levelname)s] %(message)s")
    if not args.case:
        log.error("a case file is required (lammps_solid.py CASE.toml)")
        return INPUT_ERROR
    try:
        return run(args)
    except (ConfigError, ValueError) as e:  # CaseError is a ValueError
        log.error("%s", e)
        return INPUT_ERROR
    except Exception as e:  # CouplingError, PeerError, LAMMPS setup: named, non-zero
        log.error("%s: %s", type(e).__name__, e)
        # sphdem_coupling is imported only once the run starts (its protocol code is generated
        # at build time), so its errors are known here by name.
        peer = any(c.__name__ == "CouplingError" for c in type(e).__mro__)
        return PEER_FAILURE if peer else RUN_FAILURE


if __name__ == "__main__":
    sys.exit(main())
