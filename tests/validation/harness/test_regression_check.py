"""The regression check against validation/baseline.json sees a perturbed physical parameter:
the quick elastic gate (coupled, to 0.1 s) passes as it is and fails, naming case, figure,
baseline and now, when the rubber's Young's modulus is raised by 2 % (10 -> 10.2 MPa: the free
end then moves ~1 % less, ~0.2 mm at 0.1 s, against a tolerance of 0.05 mm)."""
import os
import re
import subprocess
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))))
BUILD = os.environ.get("SPHDEM_BUILD", os.path.join(ROOT, "build"))


def validate(out, *extra):
    cmd = ["/usr/bin/python3", os.path.join(ROOT, "scripts", "validate_all.py"), "--tier",
           "quick", "--case", "elastic_gate", "--no-determinism", "--jobs", "1", "--build",
           BUILD, "--out", out, *extra]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=240,
                       start_new_session=True)
    return p.returncode, p.stdout + p.stderr


class RegressionCheckTest(unittest.TestCase):
    def test_unperturbed_passes_and_perturbed_fails(self):
        with tempfile.TemporaryDirectory() as d:
            rc, out = validate(os.path.join(d, "as_is"))
            self.assertEqual(rc, 0, out)
            self.assertIn("0 regression(s)", out)

            rc, out = validate(os.path.join(d, "stiffer"), "--set",
                               "elastic_gate:solid.youngs_modulus=10.2e6")
            self.assertEqual(rc, 4, out)  # CHECK_FAILED (README, exit codes)
            m = re.search(r"REGRESSION quick/elastic_gate: x_end_mm \(.*\) baseline (\S+) now "
                          r"(\S+) mm — allowed ±0.05", out)
            self.assertIsNotNone(m, out)
            base, now = float(m.group(1)), float(m.group(2))
            # A stiffer gate bends less: the free end's x at 0.1 s is smaller.
            self.assertLess(now, base - 0.05)
            # Nothing was written where a baseline run would write it.
            self.assertIn("overrides", open(os.path.join(d, "stiffer", "results.json")).read())


if __name__ == "__main__":
    unittest.main()
