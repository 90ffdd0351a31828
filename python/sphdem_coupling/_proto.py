"""Loads coupling_pb2, the Python code protoc generates from proto/coupling.proto at build time
(CMake target sphdem_proto_python, written to <build>/python/generated/coupling_pb2.py).

Where it is looked for, in order:
  1. the directory in the environment variable SPHDEM_PROTO_PYTHON;
  2. the copy inside this package, sphdem_coupling/coupling_pb2.py, which `pip install python/`
     generates (setup.py);
  3. `import coupling_pb2` from sys.path (e.g. PYTHONPATH=<build>/python/generated);
  4. <checkout>/build*/python/generated, the most recently generated one.
A copy older than proto/coupling.proto is refused, so a stale build cannot speak an old protocol.
"""
from __future__ import annotations

import glob
import importlib
import importlib.util
import os
import sys

_HERE = os.path.dirname(os.path.abspath(__file__))
_CHECKOUT = os.path.dirname(os.path.dirname(_HERE))
_PROTO = os.path.join(_CHECKOUT, "proto", "coupling.proto")
_HOW = ("build it with `ninja -C BUILD sphdem_proto_python` (or the whole project) and set "
        "SPHDEM_PROTO_PYTHON=BUILD/python/generated")


def _load_from(directory: str):
    path = os.path.join(directory, "coupling_pb2.py")
    if not os.path.isfile(path):
        raise ImportError(f"SPHDEM_PROTO_PYTHON={directory} holds no coupling_pb2.py; {_HOW}")
    spec = importlib.util.spec_from_file_location("coupling_pb2", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules["coupling_pb2"] = module
    spec.loader.exec_module(module)
    return module


def _check_fresh(module) -> None:
    generated = getattr(module, "__file__", None)
    if generated and os.path.isfile(_PROTO) and os.path.getmtime(generated) < os.path.getmtime(_PROTO):
        raise ImportError(f"{generated} is older than {_PROTO}: the generated code is stale; "
                          + _HOW)


def load():
    directory = os.environ.get("SPHDEM_PROTO_PYTHON")
    if directory:
        module = _load_from(directory)
    elif os.path.isfile(os.path.join(_HERE, "coupling_pb2.py")):  # installed by pip
        module = _load_from(_HERE)
    else:
        try:
            module = importlib.import_module("coupling_pb2")
        except ImportError:
            found = glob.glob(os.path.join(_CHECKOUT, "build*", "python", "generated",
                                           "coupling_pb2.py"))
            if not found:
                raise ImportError("coupling_pb2 (generated from proto/coupling.proto) not found; "
                                  + _HOW) from None
            module = _load_from(os.path.dirname(max(found, key=os.path.getmtime)))
    _check_fresh(module)
    if module.DESCRIPTOR.package != "sphdem.coupling.v1":
        raise ImportError(f"{module.__file__} is package {module.DESCRIPTOR.package!r}, "
                          "not sphdem.coupling.v1")
    return module


pb = load()
