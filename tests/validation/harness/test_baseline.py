"""validation/baseline.json covers every case and figure that scripts/validation/cases.py
declares, with the same tolerance: a case or figure added without a baseline would never be
checked, and a tolerance changed in the code but not in the baseline would not apply."""
import unittest

from validation import cases, harness


class BaselineTest(unittest.TestCase):
    def test_every_case_and_figure_has_a_baseline_with_its_tolerance(self):
        base = harness.load_baseline()
        self.assertTrue(base, f"{harness.BASELINE} is missing")
        for c in cases.all_cases():
            entry = base.get(c.tier, {}).get(c.name)
            self.assertIsNotNone(entry, f"{c.id} has no baseline")
            self.assertEqual(sorted(entry["figures"]), sorted(f.key for f in c.figures), c.id)
            for f in c.figures:
                self.assertEqual(entry["figures"][f.key]["tolerance"]["rule"],
                                 f.tol.describe(), f"{c.id} {f.key}: cases.py and the "
                                 "baseline disagree on the tolerance")


if __name__ == "__main__":
    unittest.main()
