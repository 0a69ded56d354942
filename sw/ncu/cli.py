"""The `ncu` command line, thin over the library. Each module in COMMAND_MODULES adds its
subcommands with `register(subparsers)`; a subcommand's `func(args)` returns the exit
status. User mistakes raise `UserError`: printed as one line, exit status 2."""

from __future__ import annotations

import argparse
import importlib
import sys

from ncu import __version__

COMMAND_MODULES = [
    "ncu.studies.cli",  # latency, area, report
    "ncu.navcli",  # nav, nav-check
]


class UserError(Exception):
    """A mistake in the user's input (file, option): reported without a traceback."""


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="ncu",
        description="NCU GPS/INS navigation computer: navigation runs and "
        "latency/area studies of the hardware kernels",
    )
    parser.add_argument("--version", action="version", version=f"ncu {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    for name in COMMAND_MODULES:
        importlib.import_module(name).register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except UserError as err:
        print(f"ncu {args.command}: error: {err}", file=sys.stderr)
        return 2
