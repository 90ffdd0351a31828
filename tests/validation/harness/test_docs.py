"""VALIDATION.md and the README's validation table are what validation/results_full.json (the
last full tier's results, committed) gives: a figure typed or edited by hand fails here."""
import os
import subprocess
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))))


class DocsInSyncTest(unittest.TestCase):
    def test_generated_documents_match_the_results(self):
        p = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts", "validate_all.py"),
                            "--check-docs"], capture_output=True, text=True, timeout=60)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)

    def test_an_edited_figure_is_caught(self):
        """The check itself can fail: one digit changed in a copy of the README."""
        import sys
        sys.path.insert(0, os.path.join(ROOT, "scripts"))
        import json
        from validation import report
        results = json.load(open(report.RESULTS_FULL))
        readme = open(report.README).read()
        table = report.readme_table(results)
        self.assertIn(table, readme)
        row = next(ln for ln in table.splitlines() if ln.startswith("| elastic_gate |"))
        edited = readme.replace(row, row.replace("| met |", "| **missed** |"), 1)
        self.assertNotEqual(edited, readme)
        self.assertNotEqual(report.replace_readme_table(edited, table), edited)


if __name__ == "__main__":
    unittest.main()
