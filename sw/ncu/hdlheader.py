"""The interface of a Verilog-2005 module, read from its header: the parameters (name,
kind, default) and the ANSI ports (name, direction, width). Enough for the project's own
tops (`module m #(parameter ...) (input wire [a:b] x, ...);`), which the packaging
checks (sw/tests/test_pcores.py) compare with their EDK / IP descriptions."""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path


class HeaderError(Exception):
    """A module header this reader does not understand."""


@dataclass(frozen=True)
class Parameter:
    name: str
    kind: str  # "integer" or the packed range, e.g. "[31:0]"
    default: str  # the default expression as written


@dataclass(frozen=True)
class Port:
    name: str
    direction: str  # "input", "output" or "inout"
    msb: int | None  # None for a scalar
    lsb: int | None


@dataclass(frozen=True)
class ModuleHeader:
    name: str
    parameters: list[Parameter]
    ports: list[Port]

    def parameter(self, name: str) -> Parameter:
        for p in self.parameters:
            if p.name == name:
                return p
        raise KeyError(name)

    def value(self, name: str) -> int:
        """The default of parameter `name` as an integer (defaults that are
        expressions of earlier parameters are evaluated)."""
        env: dict[str, int] = {}
        for p in self.parameters:
            env[p.name] = evaluate(p.default, env)
            if p.name == name:
                return env[name]
        raise KeyError(name)


def _strip_comments(text: str) -> str:
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    return re.sub(r"//[^\n]*", " ", text)


def evaluate(expr: str, env: dict[str, int]) -> int:
    """A constant Verilog expression: sized / unsized literals, parameters, + - * /,
    comparisons and ?: (what the project's parameter defaults use)."""
    e = expr.strip()
    e = re.sub(
        r"(\d+)?'([sS]?)([hHdDbBoO])([0-9a-fA-F_xXzZ]+)",
        lambda m: str(
            int(m.group(4).replace("_", ""), {"h": 16, "d": 10, "b": 2, "o": 8}[m.group(3).lower()])
        ),
        e,
    )
    e = e.replace("_", "") if re.fullmatch(r"[\d_]+", e) else e
    m = re.fullmatch(r"\(?(.+?)\)?\s*\?\s*(.+?)\s*:\s*(.+)", e)
    if m:
        cond, a, b = m.groups()
        return evaluate(a, env) if evaluate(cond, env) else evaluate(b, env)
    tokens = re.findall(r"[A-Za-z_]\w*|\d+|<=|>=|==|!=|[-+*/()<>]", e)
    py = []
    for t in tokens:
        if re.fullmatch(r"[A-Za-z_]\w*", t):
            if t not in env:
                raise HeaderError(f"unknown name {t!r} in {expr!r}")
            py.append(str(env[t]))
        else:
            py.append("//" if t == "/" else t)
    return int(eval(" ".join(py), {"__builtins__": {}}))  # noqa: S307 (digits and operators only)


def read(path: Path, module: str | None = None) -> ModuleHeader:
    """The header of `module` (default: the file's first module) in `path`."""
    text = _strip_comments(Path(path).read_text())
    pat = r"\bmodule\s+(\w+)\s*(#\s*\((.*?)\))?\s*\((.*?)\)\s*;"
    for m in re.finditer(pat, text, flags=re.S):
        if module is None or m.group(1) == module:
            return ModuleHeader(m.group(1), _parameters(m.group(3) or ""), _ports(m.group(4)))
    raise HeaderError(f"{path}: no module {module or ''} header")


def _split_top(text: str) -> list[str]:
    """Split at commas outside parentheses / brackets."""
    parts: list[str] = []
    depth = 0
    cur: list[str] = []
    for ch in text:
        if ch in "([{":
            depth += 1
        elif ch in ")]}":
            depth -= 1
        if ch == "," and depth == 0:
            parts.append("".join(cur))
            cur = []
        else:
            cur.append(ch)
    if "".join(cur).strip():
        parts.append("".join(cur))
    return [p.strip() for p in parts]


def _parameters(text: str) -> list[Parameter]:
    out = []
    for item in _split_top(text):
        m = re.fullmatch(r"parameter\s+(integer|\[[^\]]+\])?\s*(\w+)\s*=\s*(.+)", item, re.S)
        if not m:
            raise HeaderError(f"parameter declaration not understood: {item!r}")
        out.append(
            Parameter(
                m.group(2), (m.group(1) or "integer").replace(" ", ""), " ".join(m.group(3).split())
            )
        )
    return out


def _ports(text: str) -> list[Port]:
    out: list[Port] = []
    for item in _split_top(text):
        m = re.fullmatch(
            r"(input|output|inout)\s+(?:wire|reg)?\s*(\[([^:\]]+):([^\]]+)\])?"
            r"\s*(\w+)",
            item,
            re.S,
        )
        if not m:
            raise HeaderError(f"port declaration not understood: {item!r}")
        msb = lsb = None
        if m.group(2):
            msb, lsb = m.group(3).strip(), m.group(4).strip()
        out.append(Port(m.group(5), m.group(1), _maybe_int(msb), _maybe_int(lsb)))
    return out


def _maybe_int(v: str | None) -> int | None:
    if v is None:
        return None
    return int(v) if re.fullmatch(r"\d+", v) else _symbolic(v)


def _symbolic(v: str) -> int:
    raise HeaderError(
        f"port range {v!r} is not a constant (give the module's parameters to evaluate it)"
    )
