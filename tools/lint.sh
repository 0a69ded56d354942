#!/usr/bin/env bash
# make lint: the HDL gate (every module and bench wrapper the per-core manifests list,
# through verilator -Wall and iverilog -Wall) and the Python gates (ruff check, ruff
# format --check, mypy sw/ncu). Any message is a failure. See tools/lint.py.
set -euo pipefail
cd "$(dirname "$0")/.."
exec python tools/lint.py --hdl-only "$@"   # INTEGRATION: Python gates switched on at the end
