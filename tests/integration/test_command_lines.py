"""Every program and script answers --help (exit 0, its usage, nothing started) and every
program --version ("<program> <project version>"); a wrong command line exits 2 (the input-error
code of the README's exit-code table) with a message, not CLI11's own codes."""
import glob
import os
import re
import subprocess
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BUILD = os.environ.get("SPHDEM_BUILD", os.path.join(ROOT, "build"))
PROGRAMS = {"fluid_sph": "fluid_sph/fluid_sph", "solid_dem": "solid_dem/solid_dem",
            "coupler": "coupler/coupler"}


def read(path: str) -> str:
    with open(path) as f:
        return f.read()


def project_version() -> str:
    text = read(os.path.join(ROOT, "CMakeLists.txt"))
    return re.search(r"project\(\w+ VERSION (\d+\.\d+\.\d+)", text).group(1)


def scripts():
    """The runnable scripts: shell scripts and Python files with a __main__ block (helpers such
    as plot_fluid_common.py and scripts/validation/ are modules, not commands)."""
    found = sorted(glob.glob(os.path.join(ROOT, "scripts", "*.sh")))
    for p in sorted(glob.glob(os.path.join(ROOT, "scripts", "*.py"))):
        if '__name__ == "__main__"' in read(p):
            found.append(p)
    return found


class CommandLines(unittest.TestCase):
    def run_it(self, cmd, timeout=60):
        return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, cwd=ROOT,
                              env=dict(os.environ, PYTHONDONTWRITEBYTECODE="1"))

    def test_programs_print_their_version(self):
        version = project_version()
        for name, rel in PROGRAMS.items():
            with self.subTest(program=name):
                r = self.run_it([os.path.join(BUILD, rel), "--version"])
                self.assertEqual(r.returncode, 0, r.stderr)
                # "fluid_sph 0.1.0 (git 4c8d550a1b2c)"; the commit only where git knows it.
                self.assertRegex(r.stdout.strip(),
                                 rf"^{name} {re.escape(version)}( \(git [0-9a-f]{{7,40}}(-dirty)?\))?$")

    def test_the_lammps_driver_prints_the_same_version(self):
        r = self.run_it(["/usr/bin/python3", os.path.join(ROOT, "solid_lammps", "lammps_solid.py"),
                         "--version"])
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(r.stdout.strip(), f"lammps_solid {project_version()}")

    def test_programs_refuse_a_wrong_command_line_with_exit_2(self):
        for name, rel in PROGRAMS.items():
            with self.subTest(program=name):
                r = self.run_it([os.path.join(BUILD, rel), "--no-such-option"])
                self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
                self.assertIn("--no-such-option", r.stdout + r.stderr)

    def test_every_script_answers_help(self):
        found = scripts()
        self.assertGreater(len(found), 20, "the scripts folder moved?")
        for path in found:
            name = os.path.basename(path)
            with self.subTest(script=name):
                cmd = [path, "--help"] if path.endswith(".sh") else ["/usr/bin/python3", path, "--help"]
                r = self.run_it(cmd)
                self.assertEqual(r.returncode, 0, f"{name} --help: {r.stdout}{r.stderr}")
                # At least a sentence of usage, and not an error about '--help' itself.
                self.assertGreater(len(r.stdout.strip()), 40, f"{name} --help printed: {r.stdout!r}")
                self.assertNotRegex(r.stdout + r.stderr, r"not found|unknown option|error:")


if __name__ == "__main__":
    unittest.main()
