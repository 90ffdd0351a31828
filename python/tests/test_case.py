"""Case helpers: the case hash (FNV-1a 64, as CaseFile.cpp), [coupling] and the endpoint."""
import os
import unittest

from sphdem_coupling import (CaseError, case_hash, coupling_settings, hash_text, load_case,
                             participant_options, resolve_endpoint)

from .helpers import TempDir


class CaseHashTest(unittest.TestCase):
    def test_same_values_as_the_cpp_hashText(self):
        # FNV-1a 64 of the empty string is the published offset basis cbf29ce484222325; the
        # real coupler accepting our hash is checked in test_coupler_integration.
        self.assertEqual(hash_text(b""), "cbf29ce484222325")
        self.assertEqual(hash_text(b"[case]\nend_time = 1.0\n"), "3d1239d6e2e5ba96")

    def test_hash_is_over_the_files_bytes(self):
        with TempDir() as d:
            path = os.path.join(d, "c.toml")
            text = "[case]\nend_time = 1.0 # é\r\n"
            with open(path, "wb") as f:
                f.write(text.encode("utf-8"))
            self.assertEqual(case_hash(path), hash_text(text.encode("utf-8")))
            self.assertEqual(len(case_hash(path)), 16)


class CouplingSectionTest(unittest.TestCase):
    def write(self, d, text):
        path = os.path.join(d, "case.toml")
        with open(path, "w") as f:
            f.write(text)
        return path

    def test_defaults_and_values(self):
        with TempDir() as d:
            path = self.write(d, '[case]\nend_time = 1.0\n[coupling]\nwindow = 2e-4\ntimeout = 3\n')
            c = coupling_settings(load_case(path), path)
            self.assertEqual(c.window, 2e-4)
            self.assertEqual(c.timeout, 3.0)
            self.assertEqual(c.endpoint, "ipc")
            o = participant_options(path, os.path.join(d, "run"))
            self.assertEqual(o["endpoint"], "ipc://" + os.path.join(d, "run", "coupler.ipc"))
            self.assertEqual(o["case_hash"], case_hash(path))
            self.assertEqual(o["timeout_s"], 3.0)

    def test_unknown_key_is_named_with_a_suggestion(self):
        with TempDir() as d:
            path = self.write(d, "[coupling]\nwindw = 1e-4\n")
            with self.assertRaisesRegex(CaseError, r"\[coupling\]: unknown key 'windw'.*"
                                                   r"Did you mean 'window'\?"):
                coupling_settings(load_case(path), path)

    def test_wrong_type_and_range_and_choice(self):
        with TempDir() as d:
            for text, pattern in [('window = "fast"', "'window' must be a number"),
                                  ("timeout = -1", "'timeout' = -1.0 must be > 0"),
                                  ('scheme = "implicit"', "'scheme' = 'implicit' is not one of"),
                                  ("record_messages = 1", "'record_messages' must be true or false")]:
                path = self.write(d, "[coupling]\n" + text + "\n")
                with self.assertRaisesRegex(CaseError, pattern):
                    coupling_settings(load_case(path), path)

    def test_unknown_section_and_syntax_error(self):
        with TempDir() as d:
            path = self.write(d, "[solids]\nx = 1\n")
            with self.assertRaisesRegex(CaseError, r"unknown top-level section \[solids\]"):
                load_case(path)
            path = self.write(d, "[case\n")
            with self.assertRaisesRegex(CaseError, "TOML syntax error"):
                load_case(path)
            with self.assertRaisesRegex(CaseError, "cannot open the case file"):
                load_case(os.path.join(d, "missing.toml"))

    def test_endpoint(self):
        self.assertEqual(resolve_endpoint("tcp://host:5555", "/x"), "tcp://host:5555")
        self.assertEqual(resolve_endpoint("ipc", "/tmp/run"), "ipc:///tmp/run/coupler.ipc")
        self.assertTrue(resolve_endpoint("ipc", "rel").startswith("ipc:///"))


if __name__ == "__main__":
    unittest.main()
