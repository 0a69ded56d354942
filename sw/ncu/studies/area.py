"""Yosys area of the cores: `synth_xilinx -flatten -family xc3s` (Spartan-3) or `xc2vp`
(Virtex-II Pro), counted as a Xilinx engineer reads a map report. The design is
flattened, so submodules are counted with their top.

- luts: 4-input function generators: LUT1..LUT4 plus the LUTs that distributed RAM and
  shift registers occupy (RAM16X1D = 2, RAM16X1S = 1, RAM32X1S = 2, RAM64X1S = 4,
  SRL16(E) = 1). Inverters are counted as LUTs too (the mapper absorbs most of them).
- ffs: flip-flops (FD*), mult18: MULT18X18 and MULT18X18S, bram: RAMB16 (18 Kbit).
- lut_levels: logic depth, the most LUTs on any path between registers / RAMs /
  registered multipliers / ports (carry chains and MUXF5..8 count as zero levels, a
  combinational MULT18X18 counts as one level and is reported apart in mult_levels).

Results are cached in build/area/ by a fingerprint of the sources and parameters.
"""

from __future__ import annotations

import hashlib
import json
import re
import shutil
import subprocess
import tempfile
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path

from ncu import manifest
from ncu.paths import build_dir

FAMILIES = {"xc3s": "Spartan-3", "xc2vp": "Virtex-II Pro"}

LUT_WEIGHT = {
    "LUT1": 1,
    "LUT2": 1,
    "LUT3": 1,
    "LUT4": 1,
    "INV": 1,
    "RAM16X1D": 2,
    "RAM16X1S": 1,
    "RAM32X1S": 2,
    "RAM64X1S": 4,
    "RAM32X1D": 4,
    "SRL16": 1,
    "SRL16E": 1,
}
# cells whose outputs depend combinationally on these input pins only (others: all)
COMB_PINS = {
    "RAM16X1D": {"A0", "A1", "A2", "A3", "DPRA0", "DPRA1", "DPRA2", "DPRA3"},
    "RAM16X1S": {"A0", "A1", "A2", "A3"},
    "RAM32X1S": {"A0", "A1", "A2", "A3", "A4"},
    "RAM64X1S": {"A0", "A1", "A2", "A3", "A4", "A5"},
    "SRL16": {"A0", "A1", "A2", "A3"},
    "SRL16E": {"A0", "A1", "A2", "A3"},
}
ZERO_LEVEL = {
    "MUXCY",
    "MUXCY_L",
    "XORCY",
    "MUXF5",
    "MUXF6",
    "MUXF7",
    "MUXF8",
    "MULT_AND",
    "GND",
    "VCC",
    "BUF",
}
COMB_MULT = {"MULT18X18"}


@dataclass
class AreaConfig:
    """One synthesis run: the `synth` target of `core` (its manifest gives the files and
    the toplevel; `unit` names another module of the core as the top) with `parameters`;
    `note` says what the configuration is for."""

    name: str
    core: str
    parameters: dict = field(default_factory=dict)
    note: str = ""
    unit: str | None = None

    @property
    def top(self) -> str:
        return self.unit or manifest.toplevel(self.core, "synth")

    @property
    def sources(self) -> list[Path]:
        """Absolute paths of the files the manifest lists for synthesis."""
        return manifest.files(self.core, "synth")


def _is_sequential(cell_type: str) -> bool:
    return (
        cell_type.startswith("FD")
        or cell_type.startswith("RAMB16")
        or cell_type == "MULT18X18S"
        or cell_type in ("BUFG", "IBUF", "OBUF")
    )


def count_cells(stat: dict[str, int]) -> dict[str, int]:
    luts = sum(n * LUT_WEIGHT.get(t, 0) for t, n in stat.items())
    return {
        "luts": luts,
        "ffs": sum(n for t, n in stat.items() if t.startswith("FD")),
        "mult18": sum(n for t, n in stat.items() if t.startswith("MULT18X18")),
        "bram": sum(n for t, n in stat.items() if t.startswith("RAMB16")),
        "lutram_luts": sum(
            n * LUT_WEIGHT[t]
            for t, n in stat.items()
            if t.startswith(("RAM16", "RAM32", "RAM64", "SRL"))
        ),
    }


def logic_levels(module: dict) -> tuple[int, int]:
    """(LUT levels, multiplier levels) of the worst register-to-register path."""
    cells = module["cells"]
    drivers: dict[int, str] = {}
    for name, cell in cells.items():
        for port, direction in cell["port_directions"].items():
            if direction == "output":
                for bit in cell["connections"][port]:
                    if isinstance(bit, int):
                        drivers[bit] = name
    fanin: dict[str, set[str]] = defaultdict(set)
    for name, cell in cells.items():
        if _is_sequential(cell["type"]):
            continue
        pins = COMB_PINS.get(cell["type"])
        for port, direction in cell["port_directions"].items():
            if direction != "input" or (pins is not None and port not in pins):
                continue
            for bit in cell["connections"][port]:
                src = drivers.get(bit) if isinstance(bit, int) else None
                if src is not None and not _is_sequential(cells[src]["type"]):
                    fanin[name].add(src)

    def weight(t: str) -> tuple[int, int]:
        if t in COMB_MULT:
            return (1, 1)
        if t in ZERO_LEVEL:
            return (0, 0)
        return (1, 0)

    memo: dict[str, tuple[int, int]] = {}
    order: list[str] = []
    state: dict[str, int] = {}
    for root in cells:  # iterative DFS (netlists are large)
        if root in state or _is_sequential(cells[root]["type"]):
            continue
        stack = [(root, iter(fanin.get(root, ())))]
        state[root] = 1
        while stack:
            node, it = stack[-1]
            nxt = next(it, None)
            if nxt is None:
                stack.pop()
                state[node] = 2
                order.append(node)
            elif state.get(nxt) is None:
                state[nxt] = 1
                stack.append((nxt, iter(fanin.get(nxt, ()))))
            # state 1 (a combinational loop) or 2 (done): nothing to do
    for node in order:
        w = weight(cells[node]["type"])
        best = (0, 0)
        for src in fanin.get(node, ()):
            if src in memo and memo[src] > best:
                best = memo[src]
        memo[node] = (best[0] + w[0], best[1] + w[1])
    return max(memo.values(), default=(0, 0))


SYNTH = "synth_xilinx -flatten -family {family} -top {top}"


def _fingerprint(cfg: AreaConfig, family: str) -> str:
    h = hashlib.sha256(f"{cfg.top}|{sorted(cfg.parameters.items())}|{family}|{SYNTH}".encode())
    for src in cfg.sources:
        h.update(src.read_bytes())
    return h.hexdigest()[:16]


def synthesize(cfg: AreaConfig, family: str = "xc3s", *, use_cache: bool = True) -> dict:
    """Synthesise one configuration; returns the counts (cached)."""
    if shutil.which("yosys") is None:
        raise RuntimeError("yosys not found: run `make setup` (Debian package yosys)")
    fp = _fingerprint(cfg, family)
    cache = build_dir() / "area" / f"{re.sub(r'[^A-Za-z0-9_.-]+', '_', cfg.name)}-{family}.json"
    if use_cache and cache.exists():
        cached = json.loads(cache.read_text())
        if cached.get("fingerprint") == fp:
            return cached
    with tempfile.TemporaryDirectory() as tmp:
        netlist = Path(tmp) / "netlist.json"
        stat_file = Path(tmp) / "stat.json"
        srcs = " ".join(str(s) for s in cfg.sources)
        # one chparam for all parameters: set one at a time, an in-between combination
        # would be elaborated and could fail the core's parameter checks
        sets = " ".join(f"-set {k} {v}" for k, v in cfg.parameters.items())
        chparam = f"chparam {sets} {cfg.top}; " if sets else ""
        script = (
            f"read_verilog -defer {srcs}; {chparam}"
            f"{SYNTH.format(family=family, top=cfg.top)}; "
            f"tee -q -o {stat_file} stat -json; write_json {netlist}"
        )
        proc = subprocess.run(["yosys", "-q", "-p", script], capture_output=True, text=True)
        if proc.returncode != 0:
            raise RuntimeError(
                f"yosys failed for {cfg.name}:\n{proc.stdout[-3000:]}{proc.stderr[-3000:]}"
            )
        stat = json.loads(stat_file.read_text())
        module = json.loads(netlist.read_text())["modules"][cfg.top]
    cell_counts = stat["modules"][f"\\{cfg.top}"]["num_cells_by_type"]
    levels, mult_levels = logic_levels(module)
    result = {
        "name": cfg.name,
        "top": cfg.top,
        "parameters": cfg.parameters,
        "family": family,
        "fingerprint": fp,
        "cells": cell_counts,
        **count_cells(cell_counts),
        "lut_levels": levels,
        "mult_levels": mult_levels,
        "note": cfg.note,
    }
    cache.parent.mkdir(parents=True, exist_ok=True)
    cache.write_text(json.dumps(result, indent=1, sort_keys=True))
    return result


def all_configs() -> list[AreaConfig]:
    from ncu.studies import cores

    return [cfg for mod in cores.modules() for cfg in getattr(mod, "AREA", [])]
