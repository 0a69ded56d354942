"""The UART register map is written once, in SystemRDL (hdl/uart/uart_regs.rdl):

- the committed C header (sw/drivers/uart_buffered_regs.h) and register documentation
  (docs/uart_regs.md) are what PeakRDL generates from it now (tools/gen_regs.sh);
- the RTL's register decode (the REG_* word offsets of hdl/uart/uart_regs.v) has
  exactly the registers of the description at its addresses, inside the 64-byte map;
- the generated header compiles as C99 (-Wall -Wextra -Werror -pedantic) and its
  offsets and field masks are the description's.
The RTL's reset values and read/write fields are checked against the description over
AXI4-Lite by sim/test_axi_uart.py (`rdl_map`).
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

from ncu import regmap
from ncu.paths import repo_root

ROOT = repo_root()
GENERATED = [Path("sw/drivers/uart_buffered_regs.h"), Path("docs/uart_regs.md")]


def test_generated_files_up_to_date(tmp_path: Path) -> None:
    peakrdl = Path(sys.executable).parent / "peakrdl"
    subprocess.run(
        ["bash", str(ROOT / "tools" / "gen_regs.sh"), str(tmp_path)],
        check=True,
        env={"PATH": "/usr/bin:/bin", "PEAKRDL": str(peakrdl)},
        capture_output=True,
    )
    for rel in GENERATED:
        assert (tmp_path / rel).read_text() == (ROOT / rel).read_text(), (
            f"{rel} is stale: run tools/gen_regs.sh"
        )


def test_rtl_decode_matches_rdl() -> None:
    text = (ROOT / "hdl" / "uart" / "uart_regs.v").read_text()
    rtl = {
        m.group(1): 4 * int(m.group(2))
        for m in re.finditer(r"localparam \[3:0\] REG_(\w+)\s*=\s*4'd(\d+);", text)
    }
    rdl = {r.name: r.offset for r in regmap.load()}
    assert rtl == rdl
    assert max(rdl.values()) < 0x40


def test_header_matches_rdl(tmp_path: Path) -> None:
    regs = regmap.load()
    lines = [
        "#include <stddef.h>",
        "#include <stdio.h>",
        '#include "uart_buffered_regs.h"',
        "int main(void) {",
    ]
    for r in regs:
        lines.append(
            f'    printf("{r.name} %lu\\n", (unsigned long)offsetof(uart_buffered_t, {r.name}));'
        )
        for f in r.fields:
            m = f"UART_BUFFERED__{r.name}__{f.name}"
            lines.append(
                f'    printf("{r.name}.{f.name} %lu %lu\\n", (unsigned long){m}_bm, '
                f"(unsigned long){m}_reset);"
            )
    lines += ["    return 0;", "}"]
    src = tmp_path / "check.c"
    src.write_text("\n".join(lines) + "\n")
    exe = tmp_path / "check"
    subprocess.run(
        [
            "gcc",
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
            f"-I{ROOT / 'sw' / 'drivers'}",
            str(src),
            "-o",
            str(exe),
        ],
        check=True,
    )
    out = dict(
        line.split(" ", 1)
        for line in subprocess.run(
            [str(exe)], capture_output=True, text=True, check=True
        ).stdout.splitlines()
    )
    for r in regs:
        assert int(out[r.name]) == r.offset
        for f in r.fields:
            assert out[f"{r.name}.{f.name}"] == f"{f.mask} {f.reset}"
