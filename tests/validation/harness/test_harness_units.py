"""The harness's own rules, without running a case: tolerances, targets, case-file edits,
--set parsing, the regression and determinism messages, and the baseline's agreement with the
case list."""
import json
import math
import os
import tempfile
import tomllib
import unittest

from validation import cases, harness, toml_edit
from validation.figures import Figure, Target, Tolerance, evaluate, exact


class ToleranceTest(unittest.TestCase):
    def test_absolute_and_relative_limits(self):
        t = Tolerance(abs=0.05)
        self.assertTrue(t.allows(6.49, 6.54))
        self.assertFalse(t.allows(6.49, 6.55))
        r = Tolerance(rel=1e-4)  # 0.01 %
        self.assertTrue(r.allows(1.0470e-4, 1.0470e-4 * (1 + 0.9e-4)))
        self.assertFalse(r.allows(1.0470e-4, 1.0470e-4 * (1 + 1.1e-4)))

    def test_exact_counts_and_labels(self):
        t = exact("a count")
        self.assertTrue(t.allows(0, 0))
        self.assertFalse(t.allows(0, 1))
        self.assertFalse(Tolerance(abs=1.0).allows("tension", "shear"))

    def test_bound_ignores_the_baseline_value(self):
        t = Tolerance(bound=1e-10)
        self.assertTrue(t.allows(2e-13, 9e-11))
        self.assertFalse(t.allows(2e-13, 2e-10))
        self.assertFalse(t.allows(2e-13, float("nan")))

    def test_a_nan_is_only_equal_to_a_nan(self):
        t = Tolerance(abs=1.0)
        self.assertFalse(t.allows(1.0, float("nan")))
        self.assertTrue(t.allows(float("nan"), float("nan")))

    def test_round_trip_through_json(self):
        t = Tolerance(abs=0.1, rel=0.02, why="w")
        self.assertEqual(Tolerance.from_json(json.loads(json.dumps(t.as_json()))), t)


class TargetTest(unittest.TestCase):
    def test_within_relative(self):
        t = Target("within", 0.05, ref=2.30, relative=True)
        self.assertTrue(t.met(2.41))
        self.assertFalse(t.met(2.549))  # the dam break's +10.8 % at T = 2
        self.assertFalse(t.met(None))
        self.assertFalse(t.met(float("nan")))

    def test_counts(self):
        self.assertTrue(Target("==", 0).met(0))
        self.assertFalse(Target("==", 0).met(7))


class TomlEditTest(unittest.TestCase):
    TEXT = ('[case]\nname = "x"  # a comment\nend_time = 0.4   # s\n\n[solid]\n'
            'youngs_modulus = 10.0e6\n[[solid.bodies]]\nname = "gate"\n[solid.damping]\n'
            'model = "none"\n')

    def test_sets_a_key_and_keeps_the_rest(self):
        out = toml_edit.set_key(self.TEXT, "case.end_time", 0.1)
        d = tomllib.loads(out)
        self.assertEqual(d["case"]["end_time"], 0.1)
        self.assertEqual(d["case"]["name"], "x")
        self.assertEqual(d["solid"]["bodies"][0]["name"], "gate")
        self.assertIn("# a comment", out)

    def test_adds_a_missing_key_to_its_table(self):
        d = tomllib.loads(toml_edit.set_key(self.TEXT, "solid.damping.alpha", 0.7))
        self.assertEqual(d["solid"]["damping"], {"model": "none", "alpha": 0.7})

    def test_a_missing_table_is_named(self):
        with self.assertRaisesRegex(ValueError, r"gate\.toml: no table \[fluid\]"):
            toml_edit.set_key(self.TEXT, "fluid.kernel", "cubic_spline", "gate.toml")

    def test_values_from_the_command_line(self):
        self.assertEqual(toml_edit.parse_value("71e9"), 71e9)
        self.assertEqual(toml_edit.parse_value("[0.0, -9.81]"), [0.0, -9.81])
        self.assertEqual(toml_edit.parse_value("cubic_spline"), "cubic_spline")

    def test_overrides_parse_with_and_without_a_file(self):
        self.assertEqual(harness.parse_overrides(["solid.youngs_modulus=71e9",
                                                  "elastic_gate:case.end_time=0.05"]),
                         [(None, "solid.youngs_modulus", 71e9),
                          ("elastic_gate", "case.end_time", 0.05)])
        with self.assertRaises(SystemExit):
            harness.parse_overrides(["solid.youngs_modulus"])

    def test_every_case_edit_applies_to_the_real_configs(self):
        with tempfile.TemporaryDirectory() as d:
            for c in cases.all_cases():
                harness.prepare_configs(c, os.path.join(d, c.id), [])
                for config, edits in c.config_edits.items():
                    got = tomllib.load(open(os.path.join(d, c.id, config + ".toml"), "rb"))
                    for key, value in edits.items():
                        table, k = key.rsplit(".", 1)
                        node = got
                        for t in table.split("."):
                            node = node[t]
                        self.assertEqual(node[k], value, f"{c.id} {config} {key}")

    def test_an_override_that_matches_nothing_is_an_error(self):
        with tempfile.TemporaryDirectory() as d, self.assertRaisesRegex(SystemExit, "no_such"):
            harness.prepare_configs(cases.cases("quick")[0], d,
                                    harness.parse_overrides(["solid.no_such=1"]))


class LockTest(unittest.TestCase):
    def test_a_second_run_into_the_same_directory_is_refused(self):
        import validate_all
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, ".validate_all.lock")
            first = validate_all.hold_lock(path, "into d")
            with self.assertRaises(SystemExit) as e:
                validate_all.hold_lock(path, "into d")
            self.assertEqual(e.exception.code, 2)
            first.close()  # the first run ended: the next one may start
            validate_all.hold_lock(path, "into d").close()


class RegressionMessageTest(unittest.TestCase):
    def setUp(self):
        self.case = cases.Case(
            "toy", "quick", "Toy", "nothing", lambda c: [],
            [Figure("first_break_t_s", "first break", "s", lambda s: s["t"],
                    Tolerance(abs=1e-5, why="one coupling window")),
             Figure("crossings", "wall crossings", "", lambda s: s["n"], exact("a count"))])
        self.base = {"quick": {"toy": harness.baseline_entry(
            self.case, evaluate(self.case.figures, {"t": 0.0896, "n": 2}),
            {"commit": "c", "date": "d", "threads": 1})}}

    def test_within_tolerance_passes(self):
        fails, notes = harness.regressions(
            self.case, evaluate(self.case.figures, {"t": 0.089605, "n": 2}), self.base)
        self.assertEqual(fails, [])
        self.assertEqual(notes, [])

    def test_a_move_is_named_with_case_figure_baseline_and_now(self):
        fails, _ = harness.regressions(
            self.case, evaluate(self.case.figures, {"t": 0.0818, "n": 7}), self.base)
        self.assertEqual(len(fails), 2)
        self.assertIn("quick/toy: first_break_t_s", fails[0])
        self.assertIn("baseline 0.0896 now 0.0818 s", fails[0])
        self.assertIn("one coupling window", fails[0])
        self.assertIn("crossings (wall crossings) baseline 2 now 7", fails[1])

    def test_a_case_without_baseline_is_a_note_not_a_failure(self):
        fails, notes = harness.regressions(
            self.case, evaluate(self.case.figures, {"t": 0.1, "n": 0}), {})
        self.assertEqual(fails, [])
        self.assertIn("no baseline", notes[0])

    def test_determinism_compares_bits(self):
        a = evaluate(self.case.figures, {"t": 0.1, "n": 0})
        b = evaluate(self.case.figures, {"t": math.nextafter(0.1, 1.0), "n": 0})  # one ulp
        self.assertEqual(harness.determinism(a, a, {"f.h5": "x"}, {"f.h5": "x"}), [])
        diffs = harness.determinism(a, b, {"f.h5": "x"}, {"f.h5": "y"})
        self.assertEqual(len(diffs), 2)
        self.assertIn("first_break_t_s", diffs[0])
        self.assertIn("f.h5: frames differ", diffs[1])


if __name__ == "__main__":
    unittest.main()
