"""The LAMMPS solid: its [solid] checks, its lattice, and a short coupled run through the real
coupler with the fake fluid (skipped without python3-lammps or SPHDEM_COUPLER). Where the module
lammps is there, the engine must open: one that does not is a failure, not a skip."""
import contextlib
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "tests", "support"))

import lattice  # noqa: E402
import process_group  # noqa: E402
import solid_config  # noqa: E402
from schema import ConfigError  # noqa: E402

SOLID = """
[solid]
density = 1100.0
youngs_modulus = 12.0e6
poisson_ratio = 0.3333333333333333
{extra}
[solid.damping]
model = "viscous"
viscous_rate = 160.0

[[solid.bodies]]
name = "gate"
origin = [0.1, 0.0]
size = [0.005, {height!r}]
radius = 0.000469
row_direction = "y"
{body_extra}
[[solid.boundaries]]
name = "clamp"
kind = "clamp"
min = [0.0, {clamp!r}]
max = [1.0, 1.0]
"""


def case_text(end_time=0.005, extra="", body_extra="", height=0.082, clamp=0.079):
    return (f'[case]\nname = "lammps_test"\nend_time = {end_time!r}\n'
            '[coupling]\nwindow = 1e-3\ntimeout = 10.0\nsolid_program = "lammps"\n'
            '[output]\nframe_interval = 0.002\n'
            + SOLID.format(extra=extra, body_extra=body_extra, height=height, clamp=clamp))


def parse(text):
    import tomllib
    return solid_config.load(tomllib.loads(text), "case.toml")


class ConfigTest(unittest.TestCase):
    def test_a_valid_gate_parses_with_defaults(self):
        c = parse(case_text())
        s = c["solid"]
        self.assertEqual(s["thickness"], 1.0)
        self.assertEqual(s["bodies"][0]["row_direction"], "y")
        self.assertEqual(s["damping"]["model"], "viscous")
        # K_n = E δ / (√3 (1 − ν)) at ν = 1/3 is √3 E δ / 2.
        self.assertAlmostEqual(solid_config.bond_stiffness(s), math.sqrt(3) / 2 * 12e6, delta=1e-3)

    def test_errors_name_the_key(self):
        cases = [
            (dict(extra="densty = 1.0"), r"\[solid\]: unknown key 'densty'. Did you mean 'density'\?"),
            (dict(body_extra='shape = "circle"'), r"'shape' = 'circle' is not one of 'rectangle'"),
            (dict(extra="bond_moment = true"), "bond_moment = true: no bond style"),
            (dict(extra="walls = []"), "'walls' is not available in this driver"),
            (dict(extra="youngs_modulus_ = 1"), "unknown key 'youngs_modulus_'"),
            (dict(extra='thickness = "thick"'), "'thickness' must be a number"),
            (dict(extra="mass_scale = -1.0"), "'mass_scale' = -1.0 must be > 0"),
        ]
        for kw, pattern in cases:
            with self.subTest(pattern=pattern), self.assertRaisesRegex(ConfigError, pattern):
                parse(case_text(**kw))
        with self.assertRaisesRegex(ConfigError, r"'row_direction' = 'z' is not one of 'x', 'y'"):
            parse(case_text().replace('row_direction = "y"', 'row_direction = "z"'))

    def test_poisson_ratio_other_than_one_third_is_refused_with_the_reason(self):
        text = case_text().replace("poisson_ratio = 0.3333333333333333", "poisson_ratio = 0.3")
        with self.assertRaisesRegex(ConfigError, "poisson_ratio = 0.3: the LAMMPS solid's bonds are "
                                                 "central .* has ν = 1/3 exactly"):
            parse(text)

    def test_solid_dem_keys_that_lammps_cannot_honour_say_why(self):
        text = case_text().replace('model = "viscous"\nviscous_rate = 160.0',
                                   'model = "local"')
        with self.assertRaisesRegex(ConfigError, r"'model' = 'local' is not one of 'none', 'viscous'"):
            parse(text)
        text = case_text() + '\n[solid.stop]\nat_equilibrium = true\n'
        with self.assertRaisesRegex(ConfigError, "'stop' is not available in this driver"):
            parse(text)
        text = case_text().replace('kind = "clamp"', 'kind = "clamp"\nforce = [0.0, 1.0]')
        with self.assertRaisesRegex(ConfigError, "'force' is not available in this driver: only "
                                                 "kind = \"clamp\""):
            parse(text)

    def test_the_reference_lists_every_section(self):
        ref = solid_config.reference()
        for heading in ("## [case]", "## [output]", "## [solid]", "## [solid.bodies]",
                        "## [solid.damping]", "## [solid.boundaries]"):
            self.assertIn(heading, ref)


class LatticeTest(unittest.TestCase):
    def test_rows_along_y_fill_the_5_mm_gate_with_6_rows(self):
        lat = lattice.build({"origin": [0.1, 0.0], "size": [0.005, 0.082], "radius": 0.000469,
                             "row_direction": "y"}, [{"min": [0.0, 0.079], "max": [1.0, 1.0]}])
        columns = sorted(set(np.round(lat.x, 9)))
        self.assertEqual(len(columns), 6)
        # Outer envelope 2r + 5√3 r = 4.9996 mm: inside the 5 mm.
        self.assertLess(lat.x.max() + 0.000469 - 0.1, 0.005 + 1e-12)
        counts = lat.bond_counts()
        self.assertEqual(counts.max(), 6)
        self.assertTrue(np.all(counts[lat.surface()] < 6))
        # Every bond joins touching discs (length 2r).
        d = np.hypot(*(np.stack([lat.x, lat.y])[:, lat.bonds[:, 0]] -
                       np.stack([lat.x, lat.y])[:, lat.bonds[:, 1]]))
        np.testing.assert_allclose(d, 2 * 0.000469, rtol=1e-9)
        self.assertTrue(np.all(lat.y[lat.clamped] >= 0.079))
        self.assertTrue(lat.clamped.sum() > 0)

    def test_rows_along_x_match_solid_dems_packing(self):
        # solid_dem's HexPacking: 5 and 4 discs alternately across 5 mm at r = 0.5 mm, rows √3 r
        # apart; 94 rows in 0.082 m.
        x, y, row = lattice.rectangle([0.0, 0.0], [0.005, 0.082], 0.0005, "x")
        self.assertEqual(row.max() + 1, 94)
        self.assertEqual(np.bincount(row)[:2].tolist(), [5, 4])
        self.assertAlmostEqual(y[row == 1][0] - y[row == 0][0], math.sqrt(3) * 0.0005, delta=1e-15)


def lammps_missing() -> str:
    """Why the LAMMPS tests are skipped: the module lammps itself is absent (python3-lammps not
    installed); "" when it is there. Nothing else is a reason to skip: a module that is there
    but fails to import, or an engine that does not open, fails the tests with its error."""
    try:
        import lammps  # noqa: F401
    except ModuleNotFoundError as e:
        if e.name == "lammps":
            return f"needs python3-lammps ({e})"
    except Exception:  # a broken install: the tests import it again, and fail showing why
        pass
    return ""


LAMMPS_MISSING = lammps_missing()


@unittest.skipIf(LAMMPS_MISSING, LAMMPS_MISSING)
class EngineTest(unittest.TestCase):
    """LAMMPS alone: it opens; the force set for a window acts over exactly that window."""

    def test_the_engine_opens(self):
        # The engine as lammps_solid.py opens it (Debian's library lookup included); an error
        # here (liblammps not found, a LAMMPS that refuses its arguments) fails with its text.
        from lammps_engine import open_lammps
        lmp = open_lammps(os.devnull)
        try:
            self.assertGreater(lmp.version(), 0)
        finally:
            lmp.close()

    def engine(self, d):
        from lammps_engine import LammpsSolid
        s = parse(case_text())["solid"]
        s["damping"] = {"model": "none", "viscous_rate": 0.0}
        lat = lattice.build({"origin": [0.0, 0.0], "size": [0.004, 0.004], "radius": 0.000469,
                             "row_direction": "y"}, [])
        return lat, LammpsSolid(lat, s, [0.0, 0.0], d)

    def test_each_windows_force_acts_over_that_window_only(self):
        # A free lattice (no clamp, no gravity, no damping): bond forces are internal, so after
        # window n the total momentum is exactly W Σ_k F_k. The force flips sign every window.
        # With `run N pre no` the first half-kick of each window used the previous window's
        # force (LAMMPS skips the force computation of the setup), an error of F_n dt / 2 that
        # delayed the fluid's force by half a step and drove the gate's 10.7 kHz thickness mode
        # unstable in the coupled elastic gate (README).
        d = tempfile.mkdtemp(prefix="lammps_engine_")
        try:
            lat, eng = self.engine(d)
            window = 4e-5
            n = eng.set_time_step(window)
            self.assertGreater(n, 2)
            face = np.flatnonzero(np.isclose(lat.x, lat.x.min()))
            expected = 0.0
            for w in range(6):
                f = 0.5 if w % 2 == 0 else -0.3
                eng.set_forces(face, np.full(len(face), f), np.zeros(len(face)))
                # Two chunks, as the heartbeat chunking may split a window.
                eng.run(1)
                eng.run(n - 1)
                expected += window * f * len(face)
                _, _, vx, vy = eng.positions()
                px = eng.mass * float(np.sum(vx))
                self.assertAlmostEqual(px, expected, delta=1e-9 * abs(expected) + 1e-15,
                                       msg=f"window {w}: momentum {px!r}, impulse {expected!r}")
                self.assertAlmostEqual(eng.mass * float(np.sum(vy)), 0.0, delta=1e-15)
            eng.close()
        finally:
            shutil.rmtree(d, ignore_errors=True)


@unittest.skipUnless(os.environ.get("SPHDEM_COUPLER"), "needs SPHDEM_COUPLER")
@unittest.skipIf(LAMMPS_MISSING, LAMMPS_MISSING)
class CoupledRunTest(unittest.TestCase):
    def test_the_gate_deflects_downstream_through_the_coupler(self):
        d = tempfile.mkdtemp(prefix="lammps_solid_")
        try:
            case = os.path.join(d, "case.toml")
            with open(case, "w") as f:
                f.write(case_text(end_time=0.01))
            run = os.path.join(d, "run")
            os.makedirs(run)
            cmds = [[os.environ["SPHDEM_COUPLER"], case, "--out", run],
                    [sys.executable, os.path.join(HERE, "fake_fluid.py"), case, "--out", run,
                     "--pressure", "200", "--ramp", "0", "--below", "0.079"],
                    [sys.executable, os.path.join(HERE, "lammps_solid.py"), case, "--out", run]]
            # However the block is left, none of the three is left running.
            with contextlib.ExitStack() as started:
                procs = [started.enter_context(process_group.started(
                    cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)) for cmd in cmds]
                outs = []
                for p in procs:
                    try:
                        outs.append(p.communicate(timeout=30)[0].decode())
                    except subprocess.TimeoutExpired:
                        process_group.kill_group(p)
                        outs.append(p.communicate()[0].decode())
            for p, out in zip(procs, outs):
                self.assertEqual(p.returncode, 0, "\n".join(outs))
            import h5py
            with h5py.File(os.path.join(run, "coupling.h5"), "r") as h5:
                self.assertEqual(h5["windows/window"][:].tolist(), list(range(10)))
                self.assertLess(float(np.max(h5["windows/residual"][:])), 1e-10)
                # 200 Pa on the free length: q L = 200 N/m × 0.079 m (the face discs' tributary
                # heights 2r sum to within one disc of L).
                np.testing.assert_allclose(h5["windows/force_x"][:], 200 * 0.079, rtol=0.02)
            with h5py.File(os.path.join(run, "solid_lammps.h5"), "r") as h5:
                dx = h5["series/tip_dx"][:]
                self.assertTrue(np.all(np.isfinite(dx)))
                # Pushed in +x from rest: the tip moves downstream (10 ms is ~1/8 of the first
                # period, so it is still on its way) and the record holds every window.
                self.assertGreater(float(h5["series"].attrs["final_tip_dx"]), 0.0)
                self.assertEqual(len(dx), 10)
                self.assertGreater(h5.attrs["particle_steps_per_s"], 0)
        finally:
            shutil.rmtree(d, ignore_errors=True)


def build_dir():
    """The build directory of SPHDEM_COUPLER (BUILD/coupler/coupler), if it holds fluid_sph."""
    coupler = os.environ.get("SPHDEM_COUPLER", "")
    build = os.path.dirname(os.path.dirname(coupler)) if coupler else ""
    return build if build and os.access(os.path.join(build, "fluid_sph", "fluid_sph"),
                                        os.X_OK) else ""


@unittest.skipUnless(build_dir(), "needs SPHDEM_COUPLER beside a built fluid_sph")
@unittest.skipIf(LAMMPS_MISSING, LAMMPS_MISSING)
class RealFluidGateTest(unittest.TestCase):
    """The first 2 ms (100 windows) of configs/elastic_gate_lammps.toml: fluid_sph, the coupler
    and LAMMPS through scripts/run_coupled.sh. The blow-up this case had needs ~0.1 s to show
    (scripts/validate_elastic_gate.py checks the whole run); EngineTest checks its cause."""

    def test_the_lammps_gate_case_starts_under_its_hydrostatic_load(self):
        root = os.path.dirname(HERE)
        with open(os.path.join(root, "configs", "elastic_gate_lammps.toml")) as f:
            text = f.read()
        text = text.replace("end_time = 0.4\n", "end_time = 0.002\n", 1)
        text = text.replace("frame_interval = 0.005\n", "frame_interval = 0.001\n", 1)
        self.assertIn("end_time = 0.002", text)
        d = tempfile.mkdtemp(prefix="lammps_gate_")
        try:
            case = os.path.join(d, "case.toml")
            with open(case, "w") as f:
                f.write(text)
            run = os.path.join(d, "run")
            r = process_group.run([os.path.join(root, "scripts", "run_coupled.sh"), case,
                                   "--out", run, "--build", build_dir()], timeout=60)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            import h5py
            with h5py.File(os.path.join(run, "coupling.h5"), "r") as h5:
                w = h5["windows"]
                self.assertEqual(w["window"][:].tolist(), list(range(100)))
                fx = w["force_x"][:]
                self.assertLess(float(np.max(w["residual"][:])), 1e-9 * float(np.abs(fx).max()))
                # rho g (H L - L^2/2) = 77.1 N per unit width at rest (as the solid_dem stack
                # test: the two-layer moving boundary carries ~118 % of it at dp = 2 mm).
                self.assertGreater(fx[0], 0.5 * 77.1)
                self.assertLess(fx[0], 1.3 * 77.1)
            with h5py.File(os.path.join(run, "solid_lammps.h5"), "r") as h5:
                s = h5["series"]
                self.assertEqual(len(s["time"]), 100)
                self.assertGreater(float(s.attrs["final_tip_dx"]), 0.0)
                self.assertTrue(np.all(np.isfinite(s["kinetic_energy"][:])))
        finally:
            shutil.rmtree(d, ignore_errors=True)


if __name__ == "__main__":
    unittest.main()
