#!/usr/bin/python3
"""Numerical blow-up: each solver stops at the step it happens, names the step, the particle
(id and position) and the quantity, exits non-zero (not by a signal), and writes the blown-up
state as its last frame, every frame readable.

Run by ctest with SPHDEM_BUILD set to the build directory."""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

import h5py

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import h5frames  # noqa: E402
BUILD = os.environ.get("SPHDEM_BUILD", os.path.join(ROOT, "build"))


def variant(config, replacements, path):
    with open(os.path.join(ROOT, "configs", config)) as f:
        text = f.read()
    for old, new in replacements:
        assert old in text, old
        text = text.replace(old, new, 1)
    with open(path, "w") as f:
        f.write(text)
    return path


class BlowUpTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="sphdem_blowup_")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def run_and_check(self, program, case, h5, pattern):
        out = os.path.join(self.dir, "run")
        r = subprocess.run([os.path.join(BUILD, program), case, "--out", out],
                           capture_output=True, text=True, timeout=120)
        self.assertGreater(r.returncode, 0, r.stdout + r.stderr)  # an error exit, not a signal
        text = r.stdout + r.stderr
        m = re.search(pattern, text)
        self.assertIsNotNone(m, text)
        # The last frame is the state the error describes: its time is the error's time.
        with h5py.File(os.path.join(out, h5), "r") as f:
            names = sorted(f["frames"].keys())
            self.assertGreaterEqual(len(names), 1)
            for n in names:  # every frame reads back
                for _, ds in h5frames.datasets(f["frames"][n]):
                    ds[()]
            last = f["frames"][names[-1]]
            self.assertAlmostEqual(float(last.attrs["time"]) / float(m.group("t")), 1.0, places=5)
            self.assertEqual(int(last.attrs["step"]), int(m.group("step")))
        return m

    def test_fluid_density_past_its_bound_from_a_too_large_time_step(self):
        # dt = 1 ms is ~10x the acoustic limit at dp = 5 mm (c_s = 16.6 m/s): the column
        # collapses within a few steps and some particle's density leaves +-50 % (the default bound)
        # or a value turns non-finite.
        case = variant("still_tank.toml", [("end_time = 1.0", "end_time = 0.2"),
                                           ("[fluid]\n", "[fluid]\ntime_step = 1.0e-3\n")],
                       os.path.join(self.dir, "tank.toml"))
        m = self.run_and_check(
            "fluid_sph/fluid_sph", case, "fluid.h5",
            r"fluid particle (?P<id>\d+) at step (?P<step>\d+) \(t = (?P<t>[0-9.e+-]+) s\): "
            r"(density rho = [0-9.e+-]+ kg/m\^3 at x = [0-9.e+-]+, y = [0-9.e+-]+ m"
            r"|non-finite state at x = |left the domain at x = )")
        self.assertLess(int(m.group("step")), 50)

    def test_fluid_density_bound_is_the_case_files(self):
        # A still tank compresses its bottom by rho g H / (rho0 c_s^2) ~ 0.5 %: a bound of 0.1 %
        # must stop it at once, quoting the key.
        case = variant("still_tank.toml", [("end_time = 1.0", "end_time = 0.2"),
                                           ("[fluid]\n", "[fluid]\nmax_density_deviation = 0.001\n")],
                       os.path.join(self.dir, "tank.toml"))
        m = self.run_and_check(
            "fluid_sph/fluid_sph", case, "fluid.h5",
            r"fluid particle \d+ at step (?P<step>\d+) \(t = (?P<t>[0-9.e+-]+) s\): density rho = "
            r"[0-9.e+-]+ kg/m\^3 .* is past \[fluid\] max_density_deviation = 0.001")
        self.assertGreaterEqual(int(m.group("step")), 1)

    def test_solid_particle_flung_away(self):
        # A 1e300 N tip load: the tip disc leaves at once; the run names it (id 200, the
        # bottom-right disc of the 201-disc bottom row) and its position.
        case = variant("cantilever.toml", [("force = [0.0, 5000.0]", "force = [0.0, 1.0e300]")],
                       os.path.join(self.dir, "beam.toml"))
        m = self.run_and_check(
            "solid_dem/solid_dem", case, "solid.h5",
            r"solid: particle (?P<id>\d+) is at \([0-9.e+-]+, [0-9.e+-]+\) m at step (?P<step>\d+) "
            r"\(t = (?P<t>[0-9.e+-]+) s\)")
        self.assertEqual(m.group("id"), "200")


if __name__ == "__main__":
    unittest.main()
