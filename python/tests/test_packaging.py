"""pip installs the participant from python/ (offline, Debian's setuptools) into a fresh virtual
environment, and the installed package works outside the checkout: it imports with no
PYTHONPATH or SPHDEM_PROTO_PYTHON (its coupling_pb2 was generated into it), speaks protocol
package sphdem.coupling.v1, and has the project's version."""
import os
import re
import shutil
import subprocess
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
PYTHON_DIR = os.path.dirname(HERE)
ROOT = os.path.dirname(PYTHON_DIR)


def read(path):
    with open(path) as f:
        return f.read()


class PipInstall(unittest.TestCase):
    def test_pip_installs_a_working_package(self):
        project = re.search(r"project\(\w+ VERSION (\S+) ", read(os.path.join(ROOT, "CMakeLists.txt"))).group(1)
        pyproject = re.search(r'(?m)^version = "([^"]+)"', read(os.path.join(PYTHON_DIR, "pyproject.toml"))).group(1)
        self.assertEqual(pyproject, project, "python/pyproject.toml and CMakeLists.txt disagree")
        with tempfile.TemporaryDirectory() as d:
            # A copy of python/ and proto/ side by side, as in the checkout: the build writes
            # build/ and *.egg-info beside its sources, and the checkout stays clean.
            shutil.copytree(PYTHON_DIR, os.path.join(d, "src", "python"),
                            ignore=shutil.ignore_patterns("build", "*.egg-info", "__pycache__",
                                                          "coupling_pb2.py"))
            shutil.copytree(os.path.join(ROOT, "proto"), os.path.join(d, "src", "proto"))
            venv = os.path.join(d, "venv")
            subprocess.run(["/usr/bin/python3", "-m", "venv", "--system-site-packages", venv],
                           check=True, timeout=120)
            env = {k: v for k, v in os.environ.items()
                   if k not in ("PYTHONPATH", "SPHDEM_PROTO_PYTHON")}
            env["PIP_DISABLE_PIP_VERSION_CHECK"] = "1"
            r = subprocess.run([os.path.join(venv, "bin", "pip"), "install", "--no-build-isolation",
                                "--no-deps", "--no-index", os.path.join(d, "src", "python")],
                               capture_output=True, text=True, timeout=300, env=env, cwd=d)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            probe = ("import sphdem_coupling, sphdem_coupling._proto as p; "
                     "print(sphdem_coupling.__version__, p.pb.DESCRIPTOR.package, p.pb.__file__)")
            r = subprocess.run([os.path.join(venv, "bin", "python"), "-c", probe],
                               capture_output=True, text=True, timeout=60, env=env, cwd=d)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            version, package, generated = r.stdout.split()
            self.assertEqual(version, project)
            self.assertEqual(package, "sphdem.coupling.v1")
            self.assertTrue(generated.startswith(venv), f"coupling_pb2 from {generated}, not the venv")


if __name__ == "__main__":
    unittest.main()
