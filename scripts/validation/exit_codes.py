"""The exit codes of the README's table (common/ExitCodes.hpp), for the scripts, and how a
validation script ends: 0 when every target it checks is met, CHECK_FAILED naming each one
missed (after its summary.json and PNGs are written, so nothing is lost)."""
import sys
from typing import Sequence

SUCCESS, RUN_FAILURE, INPUT_ERROR, PEER_FAILURE, CHECK_FAILED = 0, 1, 2, 3, 4


def finish(script: str, missed: Sequence[str]) -> None:
    """Exit: SUCCESS, or CHECK_FAILED with one line per missed target on stderr."""
    if not missed:
        print(f"{script}: every target met")
        sys.exit(SUCCESS)
    for m in missed:
        print(f"{script}: target MISSED: {m}", file=sys.stderr)
    print(f"{script}: {len(missed)} target(s) missed (exit {CHECK_FAILED})", file=sys.stderr)
    sys.exit(CHECK_FAILED)
