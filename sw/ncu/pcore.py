"""EDK pcores of the FSL / OPB tops (pcores/<core>_v1_00_a/): the hand-written
peripheral description (data/<core>_v2_1_0.mpd) and what is derived from the core's
FuseSoC manifest: the source list (data/<core>_v2_1_0.pao) and hdl/verilog/, one
symbolic link per source file into hdl/ (EDK looks for a pcore's Verilog there).

`python -m ncu.pcore` rewrites the derived files after a manifest changed;
sw/tests/test_pcores.py checks them, and every PORT and PARAMETER line of the .mpd
against the Verilog top's header, so neither can drift.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from pathlib import Path

from ncu import manifest
from ncu.paths import repo_root

#: the cores packaged as pcores (their `default` target's toplevel is the pcore)
CORES = ("matinv6x6", "dwt_db5_pipeline", "opb_uart_buffered")
VERSION = "v1_00_a"
MPD_VERSION = "v2_1_0"


def library(core: str) -> str:
    return f"{core}_{VERSION}"


def pcore_dir(core: str) -> Path:
    return repo_root() / "pcores" / library(core)


def mpd_path(core: str) -> Path:
    return pcore_dir(core) / "data" / f"{core}_{MPD_VERSION}.mpd"


def pao_path(core: str) -> Path:
    return pcore_dir(core) / "data" / f"{core}_{MPD_VERSION}.pao"


def pao_text(core: str) -> str:
    """The .pao of `core`: its manifest's files, dependencies first."""
    lines = [
        f"## {core}: source files, in compile order (generated from the FuseSoC",
        "## manifest by `python -m ncu.pcore`; do not edit)",
        "",
    ]
    for path in manifest.files(core, "default"):
        lines.append(f"lib {library(core)} {path.stem} verilog")
    return "\n".join(lines) + "\n"


def sync(core: str) -> None:
    """Write the .pao and the hdl/verilog links of `core` from its manifest."""
    pao_path(core).write_text(pao_text(core))
    vdir = pcore_dir(core) / "hdl" / "verilog"
    vdir.mkdir(parents=True, exist_ok=True)
    for old in vdir.iterdir():
        old.unlink()
    for path in manifest.files(core, "default"):
        (vdir / path.name).symlink_to(os.path.relpath(path, vdir))


@dataclass(frozen=True)
class MpdLine:
    kind: str  # BUS_INTERFACE, PARAMETER, PORT, OPTION
    name: str  # the name before '=' (BUS_INTERFACE: its BUS value)
    value: str  # the value after '=' (BUS_INTERFACE: "")
    attrs: dict[str, str]


def _split_attrs(text: str) -> list[str]:
    parts: list[str] = []
    depth = 0
    cur: list[str] = []
    for ch in text:
        depth += ch in "(["
        depth -= ch in ")]"
        if ch == "," and depth == 0:
            parts.append("".join(cur).strip())
            cur = []
        else:
            cur.append(ch)
    parts.append("".join(cur).strip())
    return parts


def read_mpd(path: Path) -> list[MpdLine]:
    """The BUS_INTERFACE, PARAMETER, PORT and OPTION lines of an .mpd file."""
    out = []
    for raw in Path(path).read_text().splitlines():
        line = raw.split("#", 1)[0].strip()
        m = re.match(r"(BUS_INTERFACE|PARAMETER|PORT|OPTION)\s+(.*)", line)
        if not m:
            continue
        kind, rest = m.groups()
        items = _split_attrs(rest)
        attrs = {}
        for it in items:
            k, _, v = it.partition("=")
            attrs[k.strip()] = v.strip()
        if kind == "BUS_INTERFACE":
            out.append(MpdLine(kind, attrs.get("BUS", ""), "", attrs))
        else:
            first_k, _, first_v = items[0].partition("=")
            rest_attrs = {k: v for k, v in list(attrs.items())[1:]}
            out.append(MpdLine(kind, first_k.strip(), first_v.strip(), rest_attrs))
    return out


def main() -> None:
    for core in CORES:
        sync(core)
        print(
            f"{pao_path(core).relative_to(repo_root())}: "
            f"{len(manifest.files(core, 'default'))} files"
        )


if __name__ == "__main__":
    main()
