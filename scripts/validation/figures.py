"""Figures of a validation case and the tolerances that say how far each may move.

A Figure is one number (or label) a case reports: ours, beside the paper's and the reference's,
with the target it must meet. A Tolerance is the regression rule: how far a later run may move it
from the baseline before the harness fails naming case, figure, baseline and now.
"""
from dataclasses import dataclass, field
import math
from typing import Any, Callable, Optional


@dataclass(frozen=True)
class Tolerance:
    """How far a figure may move from its baseline: |now - base| <= abs + rel |base|; `exact`
    for counts and labels; `bound` for a figure that must only stay on the right side of a limit
    (a third-law residual at round-off), whatever the baseline's value."""
    abs: float = 0.0
    rel: float = 0.0
    exact: bool = False
    bound: Optional[float] = None
    why: str = ""

    def allows(self, base: Any, now: Any) -> bool:
        if self.bound is not None:
            return now is not None and _finite(now) and abs(now) <= self.bound
        if self.exact or not _number(base) or not _number(now):
            return base == now
        if not (_finite(base) and _finite(now)):
            return base == now or (_nan(base) and _nan(now))
        return abs(now - base) <= self.abs + self.rel * abs(base)

    def describe(self) -> str:
        if self.bound is not None:
            return f"<= {self.bound:g}"
        if self.exact:
            return "exact"
        parts = []
        if self.abs:
            parts.append(f"±{self.abs:g}")
        if self.rel:
            parts.append(f"±{100 * self.rel:g} %")
        return " + ".join(parts) if parts else "exact"

    def as_json(self) -> dict:
        d = {"rule": self.describe(), "why": self.why}
        for k in ("abs", "rel"):
            if getattr(self, k):
                d[k] = getattr(self, k)
        if self.exact:
            d["exact"] = True
        if self.bound is not None:
            d["bound"] = self.bound
        return d

    @staticmethod
    def from_json(d: dict) -> "Tolerance":
        return Tolerance(abs=d.get("abs", 0.0), rel=d.get("rel", 0.0),
                         exact=d.get("exact", False), bound=d.get("bound"), why=d.get("why", ""))


def exact(why: str) -> Tolerance:
    return Tolerance(exact=True, why=why)


@dataclass(frozen=True)
class Target:
    """What the figure must reach: `op` is one of <, <=, >=, ==, within (|value - ref| <= limit,
    limit given as a fraction of ref when `relative`)."""
    op: str
    limit: Any
    ref: Optional[float] = None
    relative: bool = False

    def met(self, value: Any) -> Optional[bool]:
        if value is None or (_number(value) and not _finite(value)):
            return False
        if self.op == "<":
            return value < self.limit
        if self.op == "<=":
            return value <= self.limit
        if self.op == ">=":
            return value >= self.limit
        if self.op == "==":
            return value == self.limit
        if self.op == "within":
            lim = self.limit * abs(self.ref) if self.relative else self.limit
            return abs(value - self.ref) <= lim
        raise ValueError(f"unknown target op {self.op}")

    def describe(self) -> str:
        if self.op == "within":
            if self.relative:
                return f"within {100 * self.limit:g} % of {self.ref:g}"
            if self.ref == 0:
                return f"|·| <= {self.limit:g}"
            return f"within {self.limit:g} of {self.ref:g}"
        return f"{self.op} {self.limit}"


@dataclass(frozen=True)
class Figure:
    """One reported quantity: `key` names it in summaries and the baseline; `get` reads it from
    the case's summary.json (a dict); `paper` and `reference` are the published numbers beside
    it (None where there is none), `target` what it must meet (None: reported only)."""
    key: str
    label: str
    unit: str
    get: Callable[[dict], Any]
    tol: Tolerance
    paper: Any = None
    paper_note: str = ""
    reference: Any = None
    reference_note: str = ""
    target: Optional[Target] = None
    digits: int = 4
    headline: bool = False  # also in the README's table


@dataclass
class Value:
    """A figure's value in one run, with its verdict against the target."""
    figure: Figure
    value: Any
    met: Optional[bool] = field(default=None)

    def as_json(self) -> dict:
        f = self.figure
        return {"label": f.label, "unit": f.unit, "value": self.value, "paper": f.paper,
                "paper_note": f.paper_note, "reference": f.reference, "reference_note": f.reference_note,
                "target": f.target.describe() if f.target else None, "met": self.met,
                "tolerance": f.tol.as_json(), "digits": f.digits, "headline": f.headline}


def evaluate(figures, summary: dict) -> dict:
    """{key: Value} of the figures in a case's summary."""
    out = {}
    for f in figures:
        v = _plain(f.get(summary))
        out[f.key] = Value(f, v, f.target.met(v) if f.target else None)
    return out


def fmt(v: Any, digits: int = 4) -> str:
    if v is None:
        return "—"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            return str(v)
        if v == 0:
            return "0"
        if abs(v) >= 1e5 or abs(v) < 1e-3:
            return f"{v:.{digits - 1}e}"
        return f"{v:.{digits}g}"
    if isinstance(v, (list, tuple)):
        return "(" + ", ".join(fmt(x, digits) for x in v) + ")"
    return str(v)


def _plain(v):
    """JSON-friendly: numpy scalars to Python numbers, tuples to lists."""
    if hasattr(v, "item") and not isinstance(v, (list, tuple, dict)):
        return v.item()
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    return v


def _number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _finite(v) -> bool:
    return _number(v) and math.isfinite(v)


def _nan(v) -> bool:
    return isinstance(v, float) and math.isnan(v)
