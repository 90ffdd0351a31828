"""The data that crosses the interface each window, as numpy arrays, and its validation.

The checks and their messages are those of coupler/participant/InterfaceData.cpp, so a bad
array is reported the same way whichever side (C++ or Python) finds it.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from .errors import CouplingError


@dataclasses.dataclass
class InterfaceState:
    """Solid interface particles at the start of a window (t_n). Index k describes ids[k]."""
    ids: np.ndarray      # int64, unique
    x: np.ndarray        # m
    y: np.ndarray        # m
    vx: np.ndarray       # m/s
    vy: np.ndarray       # m/s
    radius: np.ndarray   # m, > 0
    window: int = 0
    time: float = 0.0
    final_window: bool = False

    def __len__(self) -> int:
        return len(self.ids)


@dataclasses.dataclass
class InterfaceForces:
    """Window-averaged fluid force on each interface particle (the state's ids, in its order)."""
    ids: np.ndarray      # int64
    fx: np.ndarray       # N (per unit thickness in 2D)
    fy: np.ndarray       # N
    reaction_x: float = 0.0  # N, sum of the forces the solid particles applied on the fluid
    reaction_y: float = 0.0
    window: int = 0
    time: float = 0.0
    final_window: bool = False

    def __len__(self) -> int:
        return len(self.ids)


def as_ids(values, field: str, message: str, source: str) -> np.ndarray:
    """int64 1-D array; floats are accepted only when they hold whole numbers."""
    a = np.asarray(values)
    if a.ndim != 1:
        raise CouplingError(f"{message} from the {source}: field '{field}' must be a 1-D array, "
                            f"got shape {a.shape}")
    if a.size == 0:
        return a.astype(np.int64)
    if a.dtype.kind in "iu":
        return a.astype(np.int64)
    if a.dtype.kind == "f" and np.all(np.isfinite(a)) and np.all(a == np.round(a)):
        return a.astype(np.int64)
    raise CouplingError(f"{message} from the {source}: field '{field}' must hold integers, got "
                        f"{a.dtype} values")


def as_reals(values, field: str, message: str, source: str) -> np.ndarray:
    """float64 1-D array (a copy, so the caller may reuse its buffer)."""
    try:
        a = np.array(values, dtype=np.float64)
    except (TypeError, ValueError):
        raise CouplingError(f"{message} from the {source}: field '{field}' must be numbers") from None
    if a.ndim != 1:
        raise CouplingError(f"{message} from the {source}: field '{field}' must be a 1-D array, "
                            f"got shape {a.shape}")
    return a


def _check_length(n: int, expected: int, message: str, field: str, source: str) -> None:
    if n != expected:
        raise CouplingError(f"{message} from the {source}: field '{field}' has {n} values but "
                            f"'ids' has {expected}; all arrays must be of equal length")


def _check_finite(v: np.ndarray, ids: np.ndarray, message: str, field: str, source: str) -> None:
    bad = np.flatnonzero(~np.isfinite(v))
    if bad.size:
        k = int(bad[0])
        raise CouplingError(f"{message} from the {source}: field '{field}' of particle id "
                            f"{int(ids[k])} (index {k}) is {v[k]}; values must be finite")


def validate_state(s: InterfaceState, source: str) -> None:
    """Equal lengths, finite values, radii > 0, unique ids; raises CouplingError naming `source`."""
    msg = "InterfaceState"
    n = len(s.ids)
    for field in ("x", "y", "vx", "vy", "radius"):
        _check_length(len(getattr(s, field)), n, msg, field, source)
    for field in ("x", "y", "vx", "vy", "radius"):
        _check_finite(getattr(s, field), s.ids, msg, field, source)
    bad = np.flatnonzero(~(s.radius > 0))
    if bad.size:
        k = int(bad[0])
        raise CouplingError(f"{msg} from the {source}: 'radius' of particle id {int(s.ids[k])} is "
                            f"{s.radius[k]}; radii must be > 0")
    if n > 1:
        ordered = np.sort(s.ids)
        dup = np.flatnonzero(ordered[1:] == ordered[:-1])
        if dup.size:
            raise CouplingError(f"{msg} from the {source}: particle id {int(ordered[dup[0]])} "
                                "appears more than once in 'ids'")


def validate_forces(f: InterfaceForces, expected_ids: np.ndarray, source: str) -> None:
    """As the C++ validate(): the ids must be the state's, in its order; values finite."""
    msg = "InterfaceForces"
    if len(f.ids) != len(expected_ids):
        raise CouplingError(f"{msg} from the {source}: {len(f.ids)} ids, but the InterfaceState "
                            f"of window {f.window} had {len(expected_ids)}")
    wrong = np.flatnonzero(f.ids != expected_ids)
    if wrong.size:
        k = int(wrong[0])
        raise CouplingError(f"{msg} from the {source}: 'ids' index {k} is {int(f.ids[k])} but the "
                            f"state sent id {int(expected_ids[k])} there; forces must use the "
                            "state's ids in the state's order")
    _check_length(len(f.fx), len(f.ids), msg, "fx", source)
    _check_length(len(f.fy), len(f.ids), msg, "fy", source)
    _check_finite(f.fx, f.ids, msg, "fx", source)
    _check_finite(f.fy, f.ids, msg, "fy", source)
    if not (np.isfinite(f.reaction_x) and np.isfinite(f.reaction_y)):
        raise CouplingError(f"{msg} from the {source}: 'reaction_x'/'reaction_y' must be finite")


def make_state(ids, x, y, vx, vy, radius, source: str) -> InterfaceState:
    m = "InterfaceState"
    return InterfaceState(ids=as_ids(ids, "ids", m, source), x=as_reals(x, "x", m, source),
                          y=as_reals(y, "y", m, source), vx=as_reals(vx, "vx", m, source),
                          vy=as_reals(vy, "vy", m, source),
                          radius=as_reals(radius, "radius", m, source))


def make_forces(ids, fx, fy, reaction_x, reaction_y, source: str) -> InterfaceForces:
    m = "InterfaceForces"
    try:
        rx, ry = float(reaction_x), float(reaction_y)
    except (TypeError, ValueError):
        raise CouplingError(f"{m} from the {source}: 'reaction_x'/'reaction_y' must be numbers") \
            from None
    return InterfaceForces(ids=as_ids(ids, "ids", m, source), fx=as_reals(fx, "fx", m, source),
                           fy=as_reals(fy, "fy", m, source), reaction_x=rx, reaction_y=ry)
