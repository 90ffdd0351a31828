"""How a case script (scripts/validate_<case>.py) ends: its summary judged against the targets
that scripts/validation/cases.py declares for the published (full-tier) case, so a target is
written in one place for validate_all and for the script run alone."""
from typing import List

from .cases import all_cases
from .exit_codes import finish
from .figures import Target, fmt


def missed_targets(case_name: str, summary: dict) -> List[str]:
    """One line per target of the full-tier case `case_name` that `summary` misses. A figure
    the summary does not hold (e.g. the cantilever's failure load in a --no-failure run, the
    dam break's variants without --all) is not judged."""
    case = next(c for c in all_cases() if c.tier == "full" and c.name == case_name)
    missed = []
    for f in case.figures:
        if f.target is None:
            continue
        try:
            value = f.get(summary)
        except (KeyError, IndexError, TypeError):
            continue
        if not Target.met(f.target, value):
            unit = f" {f.unit}" if f.unit else ""
            missed.append(f"{f.label}: {fmt(value)}{unit}, target {f.target.describe()}")
    return missed


def finish_case(script: str, case_name: str, summary: dict, judged: bool = True) -> None:
    """Exit 0 when every target is met (or the run is not one the targets are about: `judged`
    False), else CHECK_FAILED naming each missed target."""
    if not judged:
        finish(script, [])
    finish(script, missed_targets(case_name, summary))
