"""A small declared schema for the driver's case sections: each key once, with its type,
default or `required`, bounds, unit and a one-line doc; unknown keys are errors that name the
key (with a suggestion), and the Markdown reference comes from the same declarations."""
from __future__ import annotations

import dataclasses
import difflib
from typing import Any, Callable


class ConfigError(ValueError):
    """A case file problem; the message names the file, the table, the key and what is allowed."""


REQUIRED = object()


@dataclasses.dataclass
class Key:
    name: str
    kind: str                     # real | integer | boolean | string | vec2 | table | tables
    default: Any = None
    unit: str = ""
    doc: str = ""
    min: float | None = None      # inclusive
    max: float | None = None      # inclusive
    positive: bool = False
    choices: tuple = ()
    schema: "Schema | None" = None  # for table / tables
    unsupported: str = ""         # known (solid_dem's) but not available here: why


class Schema:
    def __init__(self, doc: str = ""):
        self.doc = doc
        self.keys: dict[str, Key] = {}

    def add(self, key: Key) -> "Schema":
        self.keys[key.name] = key
        return self

    def real(self, name, default=REQUIRED, **kw):
        return self.add(Key(name, "real", default, **kw))

    def integer(self, name, default=REQUIRED, **kw):
        return self.add(Key(name, "integer", default, **kw))

    def boolean(self, name, default=REQUIRED, **kw):
        return self.add(Key(name, "boolean", default, **kw))

    def string(self, name, default=REQUIRED, **kw):
        return self.add(Key(name, "string", default, **kw))

    def vec2(self, name, default=REQUIRED, **kw):
        return self.add(Key(name, "vec2", default, **kw))

    def table(self, name, schema: "Schema", **kw):
        return self.add(Key(name, "table", {}, schema=schema, **kw))

    def tables(self, name, schema: "Schema", default=REQUIRED, **kw):
        return self.add(Key(name, "tables", default, schema=schema, **kw))

    def unsupported(self, name, why: str):
        """A key solid_dem knows that this driver cannot honour: giving it is an error saying why."""
        return self.add(Key(name, "unsupported", None, unsupported=why))

    # --- parsing -------------------------------------------------------------------------
    def parse(self, table: dict, where: str) -> dict:
        """Typed values for every key (defaults filled in); raises ConfigError."""
        if not isinstance(table, dict):
            raise ConfigError(f"{where} must be a table")
        for name in table:
            if name not in self.keys:
                guess = difflib.get_close_matches(name, list(self.keys), n=1)
                hint = f" Did you mean '{guess[0]}'?" if guess else ""
                raise ConfigError(f"{where}: unknown key '{name}'.{hint} Valid keys: "
                                  + ", ".join(k for k, v in self.keys.items()
                                              if v.kind != "unsupported") + ".")
        out = {}
        for name, key in self.keys.items():
            if key.kind == "unsupported":
                if name in table:
                    raise ConfigError(f"{where}: '{name}' is not available in this driver: "
                                      f"{key.unsupported}")
                continue
            if name not in table:
                if key.default is REQUIRED:
                    raise ConfigError(f"{where}: missing required key '{name}' ({key.doc})")
                value = key.default
                if key.kind == "table":
                    value = key.schema.parse({}, f"{where}.{name}")
                out[name] = value
                continue
            out[name] = self._value(key, table[name], f"{where}", name)
        return out

    def _value(self, key: Key, v: Any, where: str, name: str) -> Any:
        def fail(what):
            raise ConfigError(f"{where}: '{name}' {what}")
        if key.kind == "real":
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                fail(f"must be a number{f' [{key.unit}]' if key.unit else ''}, got {v!r}")
            v = float(v)
            self._bounds(key, v, fail)
        elif key.kind == "integer":
            if isinstance(v, bool) or not isinstance(v, int):
                fail(f"must be an integer, got {v!r}")
            self._bounds(key, v, fail)
        elif key.kind == "boolean":
            if not isinstance(v, bool):
                fail(f"must be true or false, got {v!r}")
        elif key.kind == "string":
            if not isinstance(v, str):
                fail(f"must be a string, got {v!r}")
            if key.choices and v not in key.choices:
                guess = difflib.get_close_matches(v, list(key.choices), n=1)
                fail(f"= {v!r} is not one of " + ", ".join(repr(c) for c in key.choices) +
                     (f". Did you mean {guess[0]!r}?" if guess else ""))
        elif key.kind == "vec2":
            if (not isinstance(v, list) or len(v) != 2 or
                    any(isinstance(c, bool) or not isinstance(c, (int, float)) for c in v)):
                fail(f"must be two numbers [x, y]{f' [{key.unit}]' if key.unit else ''}, got {v!r}")
            v = [float(c) for c in v]
        elif key.kind == "table":
            v = key.schema.parse(v, f"{where}.{name}")
        elif key.kind == "tables":
            if not isinstance(v, list) or not all(isinstance(t, dict) for t in v):
                fail(f"must be an array of tables ([[{where.split('[')[-1].rstrip(']')}.{name}]])")
            v = [key.schema.parse(t, f"{where}.{name} #{i + 1}") for i, t in enumerate(v)]
            if key.min is not None and len(v) < key.min:
                fail(f"needs at least {int(key.min)} entries, got {len(v)}")
            if key.max is not None and len(v) > key.max:
                fail(f"allows at most {int(key.max)} entries here, got {len(v)}")
        return v

    @staticmethod
    def _bounds(key: Key, v, fail: Callable) -> None:
        if key.positive and not v > 0:
            fail(f"= {v} must be > 0")
        if key.min is not None and v < key.min:
            fail(f"= {v} must be >= {key.min}")
        if key.max is not None and v > key.max:
            fail(f"= {v} must be <= {key.max}")

    # --- reference -----------------------------------------------------------------------
    def markdown(self, section: str) -> str:
        lines = [f"## [{section}]", "", self.doc, "", "| key | type | default | unit | meaning |",
                 "|---|---|---|---|---|"]
        nested = []
        for name, k in self.keys.items():
            if k.kind == "unsupported":
                lines.append(f"| `{name}` | — | not available | | {k.unsupported} |")
                continue
            default = "required" if k.default is REQUIRED else (
                "" if k.kind in ("table", "tables") else repr(k.default))
            extra = f" One of {', '.join(k.choices)}." if k.choices else ""
            lines.append(f"| `{name}` | {k.kind} | {default} | {k.unit} | {k.doc}{extra} |")
            if k.schema is not None:
                nested.append((f"{section}.{name}", k.schema))
        text = "\n".join(lines) + "\n\n"
        for sub, schema in nested:
            text += schema.markdown(sub)
        return text
