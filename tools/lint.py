"""make lint: the HDL and Python gates. Any message from a linter is a failure.

HDL, from the per-core manifests (ncu.manifest; no file list here):
  - every file a core lists itself, as its own top, with the files of the core's `lint`
    target (its dependencies included) through
        verilator --lint-only -Wall --language 1364-2005   (waivers: hdl/lint.vlt only)
        iverilog -g2005 -Wall
  - every bench wrapper (the toplevel of each `sim*` target) the same way.
Python: `ruff check`, `ruff format --check` over the repository, mypy over sw/ncu.
The runs are independent: they run side by side, one per CPU (LINT_JOBS overrides), and
their messages are printed in the order above.

Usage: python tools/lint.py [--hdl-only | --python-only]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor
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


def _jobs() -> int:
    return max(1, int(os.environ.get("LINT_JOBS", "0")) or os.cpu_count() or 1)


def lint_hdl(pool: ThreadPoolExecutor) -> Callable[[], int]:
    """Start every HDL lint run on `pool`; the returned function prints their messages
    in order and gives the number of failing runs."""
    jobs = hdl_jobs()
    runs: list[tuple[str, str, Future[str]]] = []
    seen: set[tuple[str, str]] = set()
    for label, top, verilog, vlt in jobs:
        if (label, top) in seen:
            continue
        seen.add((label, top))
        files = [str(p) for p in verilog]
        for tool, cmd in (
            ("verilator", [*VERILATOR, "--top-module", top, *map(str, vlt), *files]),
            ("iverilog", [*IVERILOG, "-s", top, *files]),
        ):
            runs.append((tool, label, pool.submit(_run, cmd)))

    def report() -> int:
        failures = 0
        for tool, label, run in runs:
            out = run.result()
            if out:
                print(f"{tool}: {label}\n{out}")
                failures += 1
        if not jobs:
            print("lint: no HDL found in the manifests", file=sys.stderr)
            return 1
        if failures == 0:
            print(f"lint: {len(seen)} HDL modules and bench wrappers, 0 warnings")
        return failures

    return report


def lint_python(pool: ThreadPoolExecutor) -> Callable[[], int]:
    """Start the Python gates on `pool` (as lint_hdl)."""
    py = sys.executable
    runs = [
        (label, pool.submit(_run, cmd))
        for label, cmd in (
            ("ruff check", [py, "-m", "ruff", "check", "--quiet", "."]),
            ("ruff format", [py, "-m", "ruff", "format", "--check", "--quiet", "."]),
            ("mypy", [py, "-m", "mypy", "--no-error-summary", "sw/ncu"]),
        )
    ]

    def report() -> int:
        failures = 0
        for label, run in runs:
            out = run.result()
            if out:
                print(f"{label}:\n{out}")
                failures += 1
        if failures == 0:
            print("lint: ruff check, ruff format --check and mypy sw/ncu clean")
        return failures

    return report


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    group = ap.add_mutually_exclusive_group()
    group.add_argument("--hdl-only", action="store_true")
    group.add_argument("--python-only", action="store_true")
    args = ap.parse_args()
    with ThreadPoolExecutor(max_workers=_jobs()) as pool:
        # the Python gates start first (mypy is the longest run: it overlaps the HDL ones)
        reports = [] if args.hdl_only else [lint_python(pool)]
        if not args.python_only:
            reports.insert(0, lint_hdl(pool))
        failures = sum(report() for report in reports)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
