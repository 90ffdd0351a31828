#!/usr/bin/python3
"""Replay: the small gate case is run as three processes with every message recorded; then
solid_dem is rerun alone against `coupler --replay ... --for solid` (through scripts/replay.sh).
Same build, same thread count: the replay's verdict is "identical" (bitwise), and the solid's
final frame is bitwise the original's. Also: the fluid alone against `--for fluid`, and a
changed solid (a perturbed case) is reported with the window, field and id.

Run by ctest with SPHDEM_BUILD set to the build directory."""
import os
import re
import shutil
import sys
import tempfile
import unittest

import h5py

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
BUILD = os.environ.get("SPHDEM_BUILD", os.path.join(ROOT, "build"))
CASE = os.path.join(HERE, "gate_tiny.toml")
sys.path.insert(0, os.path.join(ROOT, "tests", "support"))
import process_group  # noqa: E402
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import h5frames  # noqa: E402


def final_frame(path):
    with h5py.File(path, "r") as f:
        names = sorted(f["frames"].keys())
        last = f["frames"][names[-1]]
        return names[-1], {k: d[()] for k, d in h5frames.datasets(last)}


class ReplayTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="sphdem_replay_")
        cls.case = os.path.join(cls.dir, "gate_tiny_record.toml")
        with open(CASE) as f:
            text = f.read().replace("[coupling]\n", "[coupling]\nrecord_messages = true\n", 1)
        with open(cls.case, "w") as f:
            f.write(text)
        cls.run_dir = os.path.join(cls.dir, "run")
        r = process_group.run([os.path.join(ROOT, "scripts", "run_coupled.sh"), cls.case, "--out",
                               cls.run_dir, "--build", BUILD, "--threads", "1"], timeout=120)
        assert r.returncode == 0, r.stdout + r.stderr
        cls.record = os.path.join(cls.run_dir, "coupling.h5")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def replay(self, side, out, case=None, extra=()):
        return process_group.run([os.path.join(ROOT, "scripts", "replay.sh"), self.record,
                                  "--for", side, case or self.case, "--out", out, "--build", BUILD,
                                  "--threads", "1", *extra], timeout=120)

    def test_record_holds_the_schedule_for_replay(self):
        with h5py.File(self.record, "r") as f:
            a = f["windows"].attrs
            self.assertEqual(a["windows"], 100)
            self.assertEqual(a["record_messages"], 1)
            self.assertAlmostEqual(a["end_time"], 0.004)
            self.assertIn("w000099", f["messages"])

    def test_solid_alone_is_bitwise_the_coupled_run(self):
        out = os.path.join(self.dir, "replay_solid")
        r = self.replay("solid", out)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("replay: 100 windows, state identical to the record", r.stdout)
        name0, orig = final_frame(os.path.join(self.run_dir, "solid.h5"))
        name1, again = final_frame(os.path.join(out, "solid.h5"))
        self.assertEqual(name0, name1)
        for key in ("position", "velocity", "displacement", "force", "id"):
            self.assertEqual(orig[key].tobytes(), again[key].tobytes(), key)

    def test_fluid_alone_gives_the_recorded_forces(self):
        r = self.replay("fluid", os.path.join(self.dir, "replay_fluid"))
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("replay: 100 windows, forces identical to the record", r.stdout)

    def test_a_changed_solid_is_reported_at_its_first_difference(self):
        # A slightly stiffer gate: the first state (window 0) is the same, the solid's answer
        # to the recorded forces is not. The replay names the window, field and id, exits 1.
        changed = os.path.join(self.dir, "changed.toml")
        with open(self.case) as f:
            text, n = re.subn(r"(?m)^youngs_modulus = (\S+)",
                              lambda m: f"youngs_modulus = {float(m.group(1)) * 1.001!r}",
                              f.read(), count=1)
        self.assertEqual(n, 1, "gate_tiny.toml has no youngs_modulus line")
        with open(changed, "w") as f:
            f.write(text)
        r = self.replay("solid", os.path.join(self.dir, "replay_changed"), case=changed)
        self.assertEqual(r.returncode, 4, r.stdout + r.stderr)  # kCheckFailed (README, exit codes)
        m = re.search(r"first difference at window (\d+), field (\w+), id (\d+): (\S+) vs (\S+)",
                      r.stdout)
        self.assertIsNotNone(m, r.stdout + r.stderr)
        self.assertGreaterEqual(int(m.group(1)), 1)
        self.assertIn(m.group(2), ("x", "y", "vx", "vy"))
        self.assertNotEqual(m.group(4), m.group(5))
        # --warn-only: reported, exit 0.
        r = self.replay("solid", os.path.join(self.dir, "replay_changed2"), case=changed,
                        extra=("--warn-only",))
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("first difference at window", r.stdout)


if __name__ == "__main__":
    unittest.main()
