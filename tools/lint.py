"""make lint: the HDL and Python gates. Any message from a linter is a failure.

HDL, from the per-core manifests (ncu.manifest; no file list here):
  - every file a core lists itself, as its own top, with the files of the core's `lint`
    target (its dependencies included) through
        verilator --lint-only -Wall --language 1364-2005   (waivers: hdl/lint.vlt only)
        iverilog -g2005 -Wall
  - every bench wrapper (the toplevel of each `sim*` target) the same way.
Python: `ruff check`, `ruff format --check` over the repository, mypy over sw/ncu.

Usage: python tools/lint.py [--hdl-only | --python-only]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

from ncu import manifest

ROOT = Path(__file__).resolve().parents[1]
VERILATOR = ["verilator", "--lint-only", "--quiet", "-Wall", "--language", "1364-2005"]
IVERILOG = ["iverilog", "-g2005", "-Wall", "-o", "/dev/null"]


def _run(cmd: list[str]) -> str:
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
    out = (proc.stdout + proc.stderr).strip()
    if proc.returncode != 0 and not out:
        out = f"exit status {proc.returncode}"
    return out


def _module_of(path: Path) -> str:
    """One module per file, named after it."""
    return path.stem


def hdl_jobs() -> list[tuple[str, str, list[Path], list[Path]]]:
    """(label, top, verilog files, waiver files) of every lint run."""
    jobs = []
    for name, core in sorted(manifest.cores().items()):
        if "lint" in core.targets:
            verilog = manifest.files(name, "lint")
            vlt = manifest.files(name, "lint", ("vlt",))
            for path in manifest.own_files(name):
                jobs.append((path.relative_to(ROOT).as_posix(), _module_of(path), verilog, vlt))
        for target in sorted(t for t in core.targets if t.startswith("sim")):
            top = manifest.toplevel(name, target)
            if top.startswith("tb_"):
                verilog = manifest.files(name, target)
                vlt = manifest.files("lint_waivers", "default", ("vlt",))
                jobs.append((f"{name}:{target} ({top})", top, verilog, vlt))
    return jobs


def lint_hdl() -> int:
    failures = 0
    jobs = hdl_jobs()
    seen: set[str] = set()
    for label, top, verilog, vlt in jobs:
        if (label, top) in seen:
            continue
        seen.add((label, top))  # type: ignore[arg-type]
        files = [str(p) for p in verilog]
        for tool, cmd in (
            ("verilator", [*VERILATOR, "--top-module", top, *map(str, vlt), *files]),
            ("iverilog", [*IVERILOG, "-s", top, *files]),
        ):
            out = _run(cmd)
            if out:
                print(f"{tool}: {label}\n{out}")
                failures += 1
    if not jobs:
        print("lint: no HDL found in the manifests", file=sys.stderr)
        return 1
    if failures == 0:
        print(f"lint: {len(seen)} HDL modules and bench wrappers, 0 warnings")
    return failures


def lint_python() -> int:
    failures = 0
    py = sys.executable
    for label, cmd in (
        ("ruff check", [py, "-m", "ruff", "check", "--quiet", "."]),
        ("ruff format", [py, "-m", "ruff", "format", "--check", "--quiet", "."]),
        ("mypy", [py, "-m", "mypy", "--no-error-summary", "sw/ncu"]),
    ):
        out = _run(cmd)
        if out:
            print(f"{label}:\n{out}")
            failures += 1
    if failures == 0:
        print("lint: ruff check, ruff format --check and mypy sw/ncu clean")
    return failures


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    group = ap.add_mutually_exclusive_group()
    group.add_argument("--hdl-only", action="store_true")
    group.add_argument("--python-only", action="store_true")
    args = ap.parse_args()
    failures = 0
    if not args.python_only:
        failures += lint_hdl()
    if not args.hdl_only:
        failures += lint_python()
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
