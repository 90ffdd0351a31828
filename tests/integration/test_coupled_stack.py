#!/usr/bin/python3
"""The three real processes (coupler, fluid_sph, solid_dem) on a small gate case, through the
launch script: every window is recorded, the third-law residual is round-off, both sides'
frames are readable, and the water pushes the gate downstream. Also: a side that fails makes
the launch script exit non-zero and name it.

Run by ctest with SPHDEM_BUILD set to the build directory."""
import os
import shutil
import sys
import tempfile
import unittest

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
BUILD = os.environ.get("SPHDEM_BUILD", os.path.join(ROOT, "build"))
CASE = os.path.join(HERE, "gate_tiny.toml")
sys.path.insert(0, os.path.join(ROOT, "tests", "support"))
import process_group  # noqa: E402


def launch(case, out, timeout=240):
    """The launch script, killed with its three processes if it outlasts `timeout`."""
    return process_group.run([os.path.join(ROOT, "scripts", "run_coupled.sh"), case, "--out", out,
                              "--build", BUILD], timeout=timeout)


class CoupledStackTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="sphdem_stack_")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def test_gate_runs_through_the_three_processes(self):
        out = os.path.join(self.dir, "run")
        r = launch(CASE, out)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        with h5py.File(os.path.join(out, "coupling.h5"), "r") as f:
            w = f["windows"]
            # 4 ms in windows of 40 us: 100 windows, each recorded once, in order.
            self.assertEqual(len(w["window"]), 100)
            np.testing.assert_array_equal(w["window"][:], np.arange(100))
            self.assertTrue(np.all(w["interface_particles"][:] > 0))
            # Newton's third law across the interface: the fluid's reaction sum is computed
            # separately from the per-particle forces, so they agree to round-off (forces of a
            # few N summed over ~100 pairs: 1e-9 N is 1e-9 relative).
            fx = np.abs(w["force_x"][:]).max()
            self.assertGreater(fx, 0.1)
            self.assertLess(w["residual"][:].max(), 1e-9 * max(1.0, fx))
            # At rest the water presses on the gate's upstream face with its hydrostatic load,
            # rho g (H L - L^2/2) = 77 N per unit width for H = 0.14 m, L = 0.079 m. How much of
            # it the moving boundary carries is the boundary model's accuracy (two layers of
            # discs at dp = 2 mm: ~118 %), so a wide band: 50-130 %. Afterwards the light gate
            # runs ahead of the water, so the force drops, but it stays downstream on average.
            self.assertGreater(w["force_x"][0], 0.5 * 77.1)
            self.assertLess(w["force_x"][0], 1.3 * 77.1)
            self.assertGreater(float(np.mean(w["force_x"][:])), 0.0)
        with h5py.File(os.path.join(out, "solid.h5"), "r") as s:
            names = sorted(s["frames"].keys())
            self.assertGreaterEqual(len(names), 4)
            last = s["frames"][names[-1]]
            self.assertGreater(float(np.mean(last["displacement"][:, 0])), 0.0)
        with h5py.File(os.path.join(out, "fluid.h5"), "r") as f:
            self.assertGreaterEqual(len(f["frames"].keys()), 4)
        # Gauges (gate_tiny samples them at every window end): the force on the gate is the
        # sum of the forces the fluid sent, coupling.h5's force_x/force_y, to round-off (the
        # same doubles summed in the same order: equal, or within 1e-12 relative).
        with h5py.File(os.path.join(out, "gauges.h5"), "r") as f, \
                h5py.File(os.path.join(out, "coupling.h5"), "r") as c:
            g, w = f["gauges"], c["windows"]
            for name in g:
                self.assertIn("units", g[name].attrs, name)
                self.assertIn("description", g[name].attrs, name)
            self.assertEqual(len(g["time"]), len(w["force_x"]))
            np.testing.assert_allclose(g["time"][:], w["time"][:] + 4.0e-5, rtol=0, atol=1e-12)
            scale = np.abs(w["force_x"][:]).max()
            np.testing.assert_allclose(g["force_x_gate"][:], w["force_x"][:], rtol=0,
                                       atol=1e-12 * scale)
            np.testing.assert_allclose(g["force_y_gate"][:], w["force_y"][:], rtol=0,
                                       atol=1e-12 * scale)
            # The water pushes the gate downstream (+x) below the clamp (y < c_y):
            # M_z = -(y - c_y) f_x > 0, counter-clockwise.
            self.assertGreater(float(np.mean(g["moment_z_gate"][:])), 0.0)
            level = g["water_level_behind_gate"][:]
            self.assertTrue(np.all(np.abs(level - 0.14) < 0.002), level)
            self.assertTrue(np.all(np.isfinite(g["pressure_bed"][:])))
        for csv in ("force.csv", "water_level.csv", "pressure.csv"):
            with open(os.path.join(out, csv)) as f:
                self.assertIn("[s]", f.readline(), csv)
        for log in ("coupler.out", "fluid.out", "solid.out"):
            self.assertTrue(os.path.exists(os.path.join(out, log)), log)

    def test_a_failing_side_is_named_and_the_others_stop(self):
        # The fluid refuses its case (an unknown key); the coupler and the solid must not wait
        # for it forever: the launch script stops them and names the fluid.
        bad = os.path.join(self.dir, "bad.toml")
        with open(CASE) as f:
            text = f.read().replace("[fluid]\n", "[fluid]\nparticle_spacingg = 1\n", 1)
        with open(bad, "w") as f:
            f.write(text)
        r = launch(bad, os.path.join(self.dir, "bad_run"), timeout=120)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("fluid FAILED", r.stderr)
        self.assertIn("unknown key 'particle_spacingg'", r.stderr)

    def with_coupling(self, name, lines):
        """gate_tiny.toml for 20 windows (0.8 ms), with `lines` added to [coupling]."""
        path = os.path.join(self.dir, name)
        with open(CASE) as f:
            text = f.read()
        text = text.replace("end_time = 0.004", "end_time = 0.0008", 1)
        text = text.replace("[coupling]\n", "[coupling]\n" + lines, 1)
        with open(path, "w") as f:
            f.write(text)
        return path

    def test_a_third_party_solid_is_launched_from_its_command_line(self):
        # [coupling] solid_program as any command line: here solid_dem behind a shell that says
        # who it is, started with the case's own deadlines; {case}, {out}, {threads} replaced.
        solid_dem = os.path.join(BUILD, "solid_dem", "solid_dem")
        command = ("sh -c 'echo third-party solid: $*; exec \"$0\" \"$@\"' "
                   f"{solid_dem} {{case}} --coupled --out {{out}} --threads {{threads}}")
        case = self.with_coupling("third_party.toml", f"solid_program = '''{command}'''\n")
        out = os.path.join(self.dir, "third_party")
        r = launch(case, out)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        with open(os.path.join(out, "solid.out")) as f:
            self.assertIn(f"third-party solid: {case} --coupled --out {out} --threads 1", f.read())
        with h5py.File(os.path.join(out, "coupling.h5"), "r") as f:
            self.assertEqual(len(f["windows"]["window"]), 20)

    def test_an_empty_program_is_refused_before_anything_starts(self):
        case = self.with_coupling("empty_program.toml", 'fluid_program = "  "\n')
        out = os.path.join(self.dir, "empty_program")
        r = launch(case, out, timeout=60)
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)  # an input error
        self.assertIn("[coupling] fluid_program = '  ': give a program name or a command line",
                      r.stderr)
        self.assertFalse(os.path.exists(os.path.join(out, "coupler.out")))
    def test_check_validates_the_whole_case_and_starts_nothing(self):
        out = os.path.join(self.dir, "checked")
        r = process_group.run([os.path.join(ROOT, "scripts", "run_coupled.sh"), CASE, "--out", out,
                               "--build", BUILD, "--check"], timeout=60)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        for who in ("coupler:", "fluid_sph:", "solid_dem:"):
            self.assertIn(f"{who} {CASE} is valid", r.stdout)
        self.assertIn("100 windows of 4e-05 s", r.stdout)
        self.assertRegex(r.stdout, r"the case is valid; estimate \d+ MB, \d+ s of compute")
        self.assertFalse(os.path.exists(out), "--check created the run directory")

    def test_check_names_a_mistake_on_one_side_at_once(self):
        # Without --check this is found only when the fluid starts, after the others wait.
        bad = os.path.join(self.dir, "bad_check.toml")
        with open(CASE) as f:
            text = f.read().replace("[fluid]\n", "[fluid]\nparticle_spacingg = 1\n", 1)
        with open(bad, "w") as f:
            f.write(text)
        r = process_group.run([os.path.join(ROOT, "scripts", "run_coupled.sh"), bad, "--out",
                               os.path.join(self.dir, "bad_check"), "--build", BUILD, "--check"],
                              timeout=60)
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)  # an input error
        self.assertIn("the fluid check failed (exit 2)", r.stderr)
        self.assertIn("unknown key 'particle_spacingg'", r.stderr)
        self.assertIn(f"solid_dem: {bad} is valid", r.stdout)  # the other sides still checked

if __name__ == "__main__":
    unittest.main()
