"""Set keys of a case file in place, keeping its comments and layout: the harness's way to
shorten a case (end_time) or perturb a parameter (--set solid.youngs_modulus=71e9).

Only keys of plain tables ([case], [solid.damping], ...) can be set, not those inside arrays of
tables ([[fluid.blocks]]). Every edit is checked by parsing the result: the key must read back
as the value given.
"""
import re
import tomllib


def literal(value) -> str:
    """A TOML literal for a Python value."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(literal(v) for v in value) + "]"
    raise ValueError(f"cannot write {value!r} as a TOML value")


def parse_value(text: str):
    """A TOML value written on a command line: 71e9, "cubic_spline", [0.0, -9.81], true."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text  # a bare word: a string


def has_key(text: str, dotted: str) -> bool:
    *table, key = dotted.split(".")
    node = tomllib.loads(text)
    for t in table:
        if not isinstance(node, dict) or t not in node:
            return False
        node = node[t]
    return isinstance(node, dict) and key in node


def set_key(text: str, dotted: str, value, source: str = "case") -> str:
    """text with `dotted` (table.key) set to value; raises ValueError naming `source` when the
    table is missing, the key sits in an array of tables, or the edit does not read back."""
    *table, key = dotted.split(".")
    if not table:
        raise ValueError(f"{source}: '{dotted}' names no table (write e.g. case.end_time)")
    header = "[" + ".".join(table) + "]"
    lines = text.splitlines(keepends=True)
    start = next((i for i, ln in enumerate(lines) if ln.split("#")[0].strip() == header), None)
    if start is None:
        raise ValueError(f"{source}: no table {header} to set '{key}' in")
    end = next((i for i in range(start + 1, len(lines))
                if re.match(r"\s*\[", lines[i])), len(lines))
    new = f"{key} = {literal(value)}  # set by validate_all\n"
    pat = re.compile(rf"\s*{re.escape(key)}\s*=")
    hit = next((i for i in range(start + 1, end) if pat.match(lines[i])), None)
    if hit is None:
        lines.insert(start + 1, new)
    else:
        lines[hit] = new
    out = "".join(lines)
    node = tomllib.loads(out)
    for t in table:
        node = node[t]
    if node.get(key) != value:
        raise ValueError(f"{source}: setting {dotted} = {literal(value)} did not read back "
                         f"(a value over several lines?)")
    return out
