#!/usr/bin/python3
"""The tiny coupled gate as ParaView itself shows it: with the default Xdmf3 reader and with the
legacy XDMF reader, every particle is a cell, a Threshold on `kind` keeps the fluid particles,
the bonds are line cells, the legacy reader names the blocks, both sides share one set of time
steps; and scripts/render.py writes PNGs that are not blank.

Needs ParaView (pvbatch) and, without a display, xvfb-run: `scripts/install_deps.sh
--with-paraview`. Without them the whole test is skipped, saying so (the only skip of the suite;
ctest reports it as skipped)."""
import json
import os
import random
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
sys.path.insert(0, os.path.join(ROOT, "tests", "support"))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import h5frames  # noqa: E402
import process_group  # noqa: E402

PVBATCH = shutil.which("pvbatch")
XVFB = shutil.which("xvfb-run")
DISPLAY = os.environ.get("DISPLAY")
MISSING = ("ParaView is not installed (no pvbatch on PATH)" if not PVBATCH else
           "no display and no xvfb-run for ParaView to render into" if not (XVFB or DISPLAY)
           else None)
if MISSING:
    # The ctest entry matches this line and reports the test as skipped.
    print(f"SKIPPED: {MISSING}; install it with scripts/install_deps.sh --with-paraview",
          flush=True)


def pv(*args, timeout=180):
    """pvbatch ARGS, under xvfb-run without a display. Xvfb sometimes loses the race for a
    display number to another one starting at the same moment, or is not yet serving when
    ParaView connects (ParaView then aborts in vtkXOpenGLRenderWindow, with or without "bad X
    server connection"; seen 1 run in 3 under ctest -j2 on a loaded 2-core machine): a random
    first number, and up to two more tries in that case only."""
    for attempt in range(3):
        xvfb = [] if DISPLAY else [XVFB, "-a", "-n", str(random.randrange(100, 30000)), "-s",
                                   "-screen 0 1920x1200x24"]
        r = subprocess.run(xvfb + [PVBATCH, *args], capture_output=True, text=True,
                           timeout=timeout)
        text = r.stdout + r.stderr
        x_failed = "bad X server connection" in text or (
            r.returncode != 0 and "XOpenGLRenderWindow" in text)
        if DISPLAY or not x_failed:
            break
    return r


@unittest.skipIf(MISSING, MISSING or "")
class ParaViewTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="sphdem_paraview_")
        cls.run_dir = os.path.join(cls.dir, "gate")
        r = process_group.run([os.path.join(ROOT, "scripts", "run_coupled.sh"),
                               os.path.join(HERE, "gate_tiny.toml"), "--out", cls.run_dir,
                               "--build", BUILD, "--threads", "1"], timeout=150)
        assert r.returncode == 0, r.stdout + r.stderr
        # What the last frame holds, from the files themselves.
        with h5py.File(os.path.join(cls.run_dir, "fluid.h5"), "r") as f:
            last = f["frames"][h5frames.frame_names(f)[-1]]
            cls.n = {b: len(last[b]["id"]) for b in ("fluid", "walls", "structure")}
            cls.n_kind0 = int(np.sum(h5frames.frame_arrays(last)["kind"] == 0))
            cls.times = [float(f["frames"][k].attrs["time"]) for k in h5frames.frame_names(f)]
        with h5py.File(os.path.join(cls.run_dir, "solid.h5"), "r") as f:
            last = f["frames"][h5frames.frame_names(f)[-1]]
            cls.n_discs, cls.n_bonds = len(last["id"]), len(last["bonds"])
        r = pv(os.path.join(HERE, "paraview_check.py"), cls.run_dir)
        line = [ln for ln in r.stdout.splitlines() if ln.startswith("PARAVIEW_CHECK ")]
        assert r.returncode == 0 and line, r.stdout[-3000:] + r.stderr[-3000:]
        cls.pv = json.loads(line[0][len("PARAVIEW_CHECK "):])

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def test_the_default_reader_is_the_xdmf3_one(self):
        self.assertEqual(self.pv["default_reader"], "Xdmf3ReaderS")

    def test_both_readers_give_every_particle_a_cell_and_threshold_keeps_the_fluid(self):
        n_all = sum(self.n.values())
        self.assertGreater(self.n["fluid"], 1000)
        for reader in ("xdmf3", "legacy"):
            r = self.pv[reader]
            self.assertEqual(r["fluid"]["points"], n_all, reader)
            self.assertEqual(r["fluid"]["cells"], n_all, reader)
            self.assertEqual(r["fluid"]["threshold_kind_0"], self.n_kind0, reader)
            self.assertEqual(r["fluid_fluid"]["cells"], self.n["fluid"], reader)
            self.assertEqual(r["fluid_fluid"]["threshold_kind_0"], self.n["fluid"], reader)
            self.assertEqual(r["fluid_walls"]["cells"], self.n["walls"], reader)
            self.assertEqual(r["fluid_walls"]["threshold_kind_0"], 0, reader)
            # The solid: a vertex cell per disc and a line cell per bond.
            self.assertEqual(r["solid_particles"]["cells"], self.n_discs, reader)
            self.assertEqual(r["solid_bonds"]["cells"], self.n_bonds, reader)
            self.assertEqual(r["solid"]["cells"], self.n_discs + self.n_bonds, reader)
            self.assertIn("state", r["solid_bonds"]["cell_arrays"], reader)
            self.assertIn("mode", r["solid_bonds"]["cell_arrays"], reader)
            for field in ("pressure", "density", "velocity", "kind", "id"):
                self.assertIn(field, r["fluid"]["point_arrays"], reader)

    def test_the_legacy_reader_names_the_blocks(self):
        self.assertEqual(self.pv["legacy"]["fluid"]["blocks"], ["fluid", "walls", "structure"])
        self.assertEqual(self.pv["legacy"]["solid"]["blocks"], ["particles", "bonds"])

    def test_fluid_and_solid_share_one_set_of_time_steps(self):
        for reader in ("xdmf3", "legacy"):
            fluid = self.pv[reader]["fluid"]["times"]
            self.assertEqual(fluid, self.pv[reader]["solid"]["times"], reader)
            np.testing.assert_allclose(fluid, self.times, rtol=0, atol=1e-15)
            self.assertEqual(len(fluid), 5)

    def test_render_py_writes_pngs_that_are_not_blank(self):
        import matplotlib.image
        out = os.path.join(self.dir, "png")
        for reader, field in (("xdmf3", "pressure"), ("legacy", "velocity")):
            r = pv(os.path.join(ROOT, "scripts", "render.py"), self.run_dir, "--field", field,
                   "--times", "0", "0.004", "--out", out, "--size", "800x450", "--bonds",
                   "--reader", reader)
            self.assertEqual(r.returncode, 0, r.stdout[-2000:] + r.stderr[-3000:])
            pngs = [ln for ln in r.stdout.splitlines() if ln.endswith(".png")]
            self.assertEqual(len(pngs), 2, r.stdout)
            for png in pngs:
                img = matplotlib.image.imread(png)[:, :, :3]
                self.assertEqual(img.shape[:2], (450, 800))
                # Not the white background: 0.1 m of water in a 0.6 m channel, the walls, the gate,
                # the colour bars and the label cover about 5 % of the image.
                drawn = np.any(img < 0.95, axis=2)
                self.assertGreater(drawn.mean(), 0.03, png)
                colours = np.unique((img[drawn] * 255).astype(np.uint8), axis=0)
                self.assertGreater(len(colours), 50, f"{png}: a colour map, not one colour")


if __name__ == "__main__":
    unittest.main()
