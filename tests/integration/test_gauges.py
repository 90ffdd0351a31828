#!/usr/bin/python3
"""Gauges of a standalone run, as a user reads them: a still tank (configs/still_tank.toml's
geometry, run 0.2 s) with a pressure probe at mid-depth and a water level, written to
gauges.h5 (a `units` and a `description` attribute on every dataset) and to pressure.csv /
water_level.csv (a header with units, the same numbers); the probe gives rho0 g (H - y) and the
level H; scripts/plot_gauges.py plots them and answers a missing run with exit code 2.
(Gauges of a coupled run: test_coupled_stack.py.)

Tolerances: the still tank's validated pressure target is |p - rho0 g (H - y)| <= 2 % of
rho0 g H, as a mean over ten acoustic periods (2H/c_s ~ 0.017 s here); the probe is averaged
over the last 0.1 s (6 periods) and held to the same 2 %; its own interpolation error on a
lattice is < 0.02 rho0 g dp (tests/unit/fluid/GaugesTest.cpp), 0.1 % of rho0 g H. At t = 0 (the
hydrostatic start, no noise) to 0.2 % of rho0 g H. The level: the top row's particles stay
within dp/2 of where they start (H - dp/2), so the level is within dp/2 of H."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
BUILD = os.environ.get("SPHDEM_BUILD", os.path.join(ROOT, "build"))
FLUID = os.path.join(BUILD, "fluid_sph", "fluid_sph")
H, DP, RHO0, G, Y = 0.14, 0.005, 1000.0, 9.81, 0.07

GAUGES = f"""
[gauges]
interval = 0.002
[[gauges.pressure]]
name = "mid"
point = [0.05, {Y}]
[[gauges.water_level]]
name = "centre"
x = 0.05
"""


def as_str(attr):
    return attr.decode() if isinstance(attr, bytes) else str(attr)


class StillTankGauges(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="sphdem_gauges_")
        with open(os.path.join(ROOT, "configs", "still_tank.toml")) as f:
            text = f.read().replace("end_time = 1.0", "end_time = 0.2")
        cls.case = os.path.join(cls.dir, "tank.toml")
        with open(cls.case, "w") as f:
            f.write(text + GAUGES)
        cls.out = os.path.join(cls.dir, "run")
        r = subprocess.run([FLUID, cls.case, "--out", cls.out, "--threads", "1"],
                           capture_output=True, text=True, timeout=120)
        assert r.returncode == 0, r.stdout + r.stderr

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def columns(self):
        with h5py.File(os.path.join(self.out, "gauges.h5"), "r") as f:
            g = f["gauges"]
            return {k: (g[k][:], as_str(g[k].attrs["units"]), as_str(g[k].attrs["description"]))
                    for k in g}

    def test_every_dataset_has_units_and_a_description(self):
        c = self.columns()
        self.assertEqual(sorted(c), ["pressure_mid", "time", "water_level_centre"])
        self.assertEqual(c["time"][1], "s")
        self.assertEqual(c["pressure_mid"][1], "Pa")
        self.assertEqual(c["water_level_centre"][1], "m")
        for name, (_, _, desc) in c.items():
            self.assertGreater(len(desc), 10, name)
        self.assertIn("Shepard", c["pressure_mid"][2])
        t = c["time"][0]
        self.assertAlmostEqual(t[0], 0.0)
        self.assertEqual(len(t), 101)  # 0, 0.002, ..., 0.2
        self.assertTrue(np.all(np.diff(t) > 0))

    def test_csv_holds_the_same_numbers_with_units(self):
        c = self.columns()
        for fname, col, unit in (("pressure.csv", "pressure_mid", "Pa"),
                                 ("water_level.csv", "water_level_centre", "m")):
            with open(os.path.join(self.out, fname)) as f:
                header = f.readline().strip()
            self.assertEqual(header, f"time [s],{col} [{unit}]")
            data = np.loadtxt(os.path.join(self.out, fname), delimiter=",", skiprows=1)
            np.testing.assert_allclose(data[:, 0], c["time"][0], rtol=1e-11, atol=1e-15)
            np.testing.assert_allclose(data[:, 1], c[col][0], rtol=1e-11)

    def test_probe_gives_hydrostatic_pressure(self):
        c = self.columns()
        t, p = c["time"][0], c["pressure_mid"][0]
        exact, scale = RHO0 * G * (H - Y), RHO0 * G * H
        self.assertLess(abs(p[0] - exact), 0.002 * scale, p[0])
        late = p[t >= 0.1 - 1e-9]
        err = abs(float(np.mean(late)) - exact)
        print(f"\nprobe at y = {Y}: t = 0 {p[0]:.2f} Pa, mean over 0.1-0.2 s {np.mean(late):.2f} Pa,"
              f" exact {exact:.2f} Pa: error {100 * err / scale:.3f} % of rho g H "
              f"(t = 0: {100 * abs(p[0] - exact) / scale:.4f} %)")
        self.assertLess(err, 0.02 * scale)

    def test_level_is_the_depth(self):
        c = self.columns()
        level = c["water_level_centre"][0]
        print(f"\nlevel: {level.min():.5f}..{level.max():.5f} m, H = {H} m, "
              f"largest |level - H| = {np.abs(level - H).max() * 1e3:.3f} mm (dp/2 = 2.5 mm)")
        self.assertAlmostEqual(level[0], H, delta=1e-9)
        self.assertLessEqual(np.abs(level - H).max(), 0.5 * DP)

    def test_plot_gauges(self):
        out = os.path.join(self.dir, "png")
        r = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts", "plot_gauges.py"),
                            self.out, "--out", out], capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        for png in ("pressure.png", "water_level.png"):
            self.assertGreater(os.path.getsize(os.path.join(out, png)), 1000)
        r = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts", "plot_gauges.py"),
                            os.path.join(self.dir, "nothing")], capture_output=True, text=True)
        self.assertEqual(r.returncode, 2)
        self.assertIn("gauges.h5", r.stderr)


if __name__ == "__main__":
    unittest.main()
