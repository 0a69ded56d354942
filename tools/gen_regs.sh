#!/usr/bin/env bash
# Generates the UART register header and its documentation from the one SystemRDL
# description (hdl/uart/uart_regs.rdl) with PeakRDL:
#   sw/drivers/uart_buffered_regs.h   (peakrdl c-header, C99 with GNU attributes)
#   docs/uart_regs.md                 (peakrdl markdown)
# Usage: tools/gen_regs.sh [output-root]   (default: the repository; the test
# sw/tests/test_uart_rdl.py generates into a temporary root and compares)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-.}
peakrdl=${PEAKRDL:-peakrdl}
mkdir -p "$out/sw/drivers" "$out/docs"
"$peakrdl" c-header hdl/uart/uart_regs.rdl --std gnu99 -o "$out/sw/drivers/uart_buffered_regs.h"
"$peakrdl" markdown hdl/uart/uart_regs.rdl -o "$out/docs/uart_regs.md"
