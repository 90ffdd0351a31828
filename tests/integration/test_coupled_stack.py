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


if __name__ == "__main__":
    unittest.main()
