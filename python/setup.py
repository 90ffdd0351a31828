"""Builds the package with its protocol code: protoc --python_out on ../proto/coupling.proto,
written into the built package as sphdem_coupling/coupling_pb2.py (metadata: pyproject.toml)."""
import os
import shutil
import subprocess

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = os.path.dirname(os.path.abspath(__file__))
PROTO_DIR = os.path.normpath(os.path.join(HERE, "..", "proto"))


class BuildWithProtocol(build_py):
    def run(self):
        super().run()
        proto = os.path.join(PROTO_DIR, "coupling.proto")
        if not os.path.isfile(proto):
            raise SystemExit(f"sphdem-coupling: {proto} not found; build from a checkout of the "
                             "project (pip install <checkout>/python)")
        protoc = shutil.which("protoc")
        if not protoc:
            raise SystemExit("sphdem-coupling: protoc not found on PATH (Debian: "
                             "apt-get install protobuf-compiler)")
        out = os.path.join(self.build_lib, "sphdem_coupling")
        os.makedirs(out, exist_ok=True)
        subprocess.check_call([protoc, f"--python_out={out}", "-I", PROTO_DIR, proto])


setup(cmdclass={"build_py": BuildWithProtocol})
