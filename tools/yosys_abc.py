#!/usr/bin/env python3
"""ABC for SymbiYosys' abc engines (`sby --abc tools/yosys_abc.py`): Debian's yosys-abc.

YoWASP ships no ABC executable, so the `abc bmc3` / `abc pdr` engines of formal/*.sby run
Debian's `yosys-abc` (package yosys, installed by tools/setup.sh; `berkeley-abc`, the
same program, where a Debian release ships it alone). That ABC is older than
YoWASP's SymbiYosys expects, and this wrapper bridges the two differences:
  - `pdr -l` (added later) is dropped from the command;
  - `write_cex -a FILE` writes an AIGER witness without the `1` / `b0` header and with a
    `# DONE` trailer in place of the closing `.`: FILE is rewritten to the current
    format, which `yosys-witness aiw2yw` (the trace replay) reads.
Arguments are ABC's own (`-c 'commands'`); the exit code is ABC's.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys


def fix_witness(path: str) -> None:
    """Rewrite an old-style AIGER witness (no header, `# DONE` trailer) in place."""
    with open(path) as f:
        text = f.read()
    if text.startswith("1\n") or text.startswith("0\n"):
        return
    body = text.replace("# DONE", "").rstrip("\n")
    with open(path, "w") as f:
        f.write("1\nb0\n" + body + "\n.\n")


def main(argv: list[str]) -> int:
    abc = (
        os.environ.get("NCU_YOSYS_ABC") or shutil.which("yosys-abc") or shutil.which("berkeley-abc")
    )
    if abc is None:
        print("yosys_abc.py: no yosys-abc (Debian package yosys: make setup)", file=sys.stderr)
        return 127
    args = [a.replace("pdr -v -l", "pdr -v") for a in argv]
    witnesses = [w for a in args for w in re.findall(r"write_cex -a ([^\s;']+)", a)]
    rc = subprocess.call([abc, *args])
    for path in witnesses:
        if os.path.exists(path):
            fix_witness(path)
    return rc


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
