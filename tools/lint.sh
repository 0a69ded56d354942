#!/usr/bin/env bash
# make lint: every module in hdl/ (one module per file, named after it) through
#   verilator --lint-only -Wall --language 1364-2005   (waivers: hdl/lint.vlt only)
#   iverilog -g2005 -Wall
# as its own top, with hdl/ and hdl/fp/ as libraries. Any message is a failure.
set -uo pipefail
cd "$(dirname "$0")/.."

libs=(-y hdl -y hdl/common -y hdl/fp -y hdl/uart -y hdl/dwt -y hdl/matinv -y hdl/axi)
status=0
count=0
for f in hdl/*.v hdl/*/*.v; do
    [ -e "$f" ] || continue
    top=$(basename "$f" .v)
    out=$(verilator --lint-only --quiet -Wall --language 1364-2005 "${libs[@]}" \
              --top-module "$top" hdl/lint.vlt "$f" 2>&1)
    if [ $? -ne 0 ] || [ -n "$out" ]; then
        echo "verilator: $f"; echo "$out"; status=1
    fi
    out=$(iverilog -g2005 -Wall "${libs[@]}" -s "$top" -o /dev/null "$f" 2>&1)
    if [ $? -ne 0 ] || [ -n "$out" ]; then
        echo "iverilog: $f"; echo "$out"; status=1
    fi
    count=$((count + 1))
done
if [ $count -eq 0 ]; then
    echo "lint: no modules found in hdl/" >&2
    exit 1
fi
if [ $status -eq 0 ]; then
    echo "lint: $count modules, 0 warnings (verilator $(python -c 'import importlib.metadata as m; print(m.version("verilator"))' 2>/dev/null || echo "?"), iverilog $(iverilog -V 2>&1 | head -1 | cut -d' ' -f4))"
fi
exit $status
