"""The gate as a lattice: discs in hexagonal packing filling a rectangle (the same rule as
solid_dem/geometry/HexPacking: rows of touching discs 2r apart, rows √3 r apart, odd rows
shifted by r, a row or column kept when it overshoots by less than 1 % of r), a bond between
every pair of touching discs, the clamped discs, and the surface (fewer than 6 bonds).

Rows run along x (solid_dem's packing) or along y. For a slender body the rows should run
along its length: then its long edges are straight rows whose bonds carry the bending strain.
With rows across a 5 mm gate at r = 0.5 mm (alternately 5 and 4 discs, zigzag edges), a static
solve of the lattice bends 66 % more than Euler–Bernoulli with the lattice's own area
thickness; with rows along it, 4 % (solid_lammps/README.md)."""
from __future__ import annotations

import dataclasses
import math

import numpy as np

SQRT3 = math.sqrt(3.0)


def _count(spare: float) -> int:
    return 0 if spare < -0.01 else 1 + int(math.floor(spare + 0.01))


@dataclasses.dataclass
class Lattice:
    x: np.ndarray          # (n,) reference centres [m]
    y: np.ndarray
    radius: float          # [m]
    bonds: np.ndarray      # (nb, 2) 0-based index pairs, i < j
    clamped: np.ndarray    # (n,) bool
    row: np.ndarray        # (n,) row index from the bottom

    @property
    def size(self) -> int:
        return len(self.x)

    def bond_counts(self) -> np.ndarray:
        return np.bincount(self.bonds.ravel(), minlength=self.size)

    def surface(self, layers: int = 1) -> np.ndarray:
        """Indices of discs with fewer than the 6 bonds of a disc inside the lattice, and, for
        each further layer, their bonded neighbours (as solid_dem's interface_layers)."""
        depth = np.where(self.bond_counts() < 6, 1, 0)
        for d in range(1, layers):
            i, j = self.bonds[:, 0], self.bonds[:, 1]
            grow_j = (depth[i] == d) & (depth[j] == 0)
            grow_i = (depth[j] == d) & (depth[i] == 0)
            depth[j[grow_j]] = d + 1
            depth[i[grow_i]] = d + 1
        return np.flatnonzero(depth > 0)


def rectangle(origin, size, r: float, row_direction: str = "x"):
    """(x, y, row) of the disc centres; rows along `row_direction` ("x" or "y")."""
    along, across = (0, 1) if row_direction == "x" else (1, 0)
    rows = _count((size[across] - 2 * r) / (SQRT3 * r))
    a, c, rs = [], [], []
    for j in range(rows):
        shift = r if j % 2 else 0.0
        n = _count((size[along] - 2 * r - shift) / (2 * r))
        for i in range(n):
            a.append(origin[along] + r + shift + 2 * r * i)
            c.append(origin[across] + r + j * SQRT3 * r)
            rs.append(j)
    a, c = np.array(a), np.array(c)
    x, y = (a, c) if row_direction == "x" else (c, a)
    return x, y, np.array(rs, dtype=int)


def touching_pairs(x: np.ndarray, y: np.ndarray, r: float) -> np.ndarray:
    """Pairs whose centres are 2r apart (within 1 %): the lattice's nearest neighbours."""
    n = len(x)
    cell = 2.2 * r
    keys = {}
    cx = np.floor(x / cell).astype(int)
    cy = np.floor(y / cell).astype(int)
    for k in range(n):
        keys.setdefault((cx[k], cy[k]), []).append(k)
    pairs = []
    for k in range(n):
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for m in keys.get((cx[k] + dx, cy[k] + dy), ()):
                    if m > k and abs(math.hypot(x[m] - x[k], y[m] - y[k]) - 2 * r) < 0.01 * r:
                        pairs.append((k, m))
    return np.array(sorted(pairs), dtype=int).reshape(-1, 2)


def build(body: dict, boundaries: list[dict]) -> Lattice:
    x, y, row = rectangle(body["origin"], body["size"], body["radius"],
                          body.get("row_direction", "x"))
    clamped = np.zeros(len(x), dtype=bool)
    for b in boundaries:
        clamped |= ((x >= b["min"][0]) & (x <= b["max"][0]) & (y >= b["min"][1]) &
                    (y <= b["max"][1]))
    return Lattice(x=x, y=y, radius=body["radius"], bonds=touching_pairs(x, y, body["radius"]),
                   clamped=clamped, row=row)
