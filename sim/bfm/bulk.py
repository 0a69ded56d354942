"""Bulk runs of a valid/ready arithmetic unit through sim/tb/tb_bulk.v: the vectors go
to a memory that the wrapper loads with $readmemh and the results come back through
$writememh, so hundreds of thousands of operations run without Python in every clock.

`BulkBench` is the common part of such a bench (the fp32 cores and matinv's reciprocal
unit): a wrapper with ports `clk, rst, ext_valid` (direct drive) and `go, count, done,
extra` (tb_bulk's). Under Icarus the wrapper clocks a bulk run itself (tb_bulk's
free_clk) while cocotb's clock is stopped; under Verilator cocotb's clock runs on.

    tb = BulkBench(dut, latency=4, rate=1)
    res, flg = await tb.bulk([(sub, 2), (a, 8), (b, 8)], gaps)   # fields, hex digits
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import cocotb
import numpy as np
from cocotb.triggers import ClockCycles, FallingEdge, RisingEdge, Timer

from bfm.bench import Bench

#: C_DEPTH of tb_bulk: vectors per load
DEPTH = 65536
VECTORS = "bulk_vectors.hex"
RESULTS = "bulk_results.hex"


def read_memh(path: str | Path) -> list[int]:
    """The words of a $writememh file (comments and address lines skipped)."""
    return [
        int(line.split()[0], 16)
        for line in Path(path).read_text().splitlines()
        if line.strip() and not line.lstrip().startswith(("//", "@"))
    ]


class BulkBench(Bench):
    """Clock, reset and bulk runs of a tb_bulk wrapper. `latency`: clocks from an
    operation's acceptance to its result (every result is checked against it);
    `rate`: clocks per operation at full rate (bounds a run's duration)."""

    def __init__(self, dut, latency: int, rate: int = 1, period_ns: float = 10) -> None:
        super().__init__(dut, dut.clk, round(period_ns * 1000), start_clock=False)
        self.latency = latency
        self.rate = rate
        dut.rst.value = 0
        dut.ext_valid.value = 0
        dut.go.value = 0
        dut.count.value = 0
        self.clock.start(start_high=False)
        self.free_clock = cocotb.SIM_NAME.lower().startswith("icarus")

    async def reset(self, cycles: int = 2) -> None:
        await FallingEdge(self.dut.clk)
        self.dut.ext_valid.value = 0
        self.dut.rst.value = 1
        await ClockCycles(self.dut.clk, cycles)
        await FallingEdge(self.dut.clk)
        self.dut.rst.value = 0

    async def bulk(
        self, fields: Sequence[tuple[np.ndarray, int]], gaps: np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """Run vectors through the wrapper's memory: vector i is the concatenation of
        fields[k][0][i], each written with fields[k][1] hex digits (most significant
        first), offered after gaps[i] idle clocks (none if gaps is None). Returns
        (result, flags); asserts that every result came exactly `latency` clocks after
        its operation and none came extra."""
        n = len(fields[0][0])
        if gaps is None:
            gaps = np.zeros(n, dtype=np.uint8)
        fmt = "{:02x}" + "".join(f"{{:0{digits}x}}" for _, digits in fields) + "\n"
        res = np.empty(n, dtype=np.uint32)
        flg = np.empty(n, dtype=np.uint8)
        d = self.dut
        for lo in range(0, n, DEPTH):
            hi = min(lo + DEPTH, n)
            columns = [gaps[lo:hi].tolist()] + [f[lo:hi].tolist() for f, _ in fields]
            Path(VECTORS).write_text("".join(fmt.format(*v) for v in zip(*columns, strict=True)))
            await FallingEdge(d.clk)
            d.count.value = hi - lo
            if self.free_clock:
                self.clock.stop()  # clk stays low: free_clk takes over
            d.go.value = 1
            bound = int(gaps[lo:hi].sum()) + (hi - lo) * (self.rate + 1) + 100 * self.latency
            await self.within(RisingEdge(d.done), bound + 100)
            d.go.value = 0
            if self.free_clock:
                await Timer(self.period_ns, unit="ns")  # free_clk ends low within a period
                self.clock.start(start_high=False)
            await ClockCycles(d.clk, 2)  # done clears
            w = np.array(read_memh(RESULTS), dtype=np.uint64)
            assert len(w) == hi - lo, f"{len(w)} results for {hi - lo} vectors"
            res[lo:hi] = (w & np.uint64(0xFFFFFFFF)).astype(np.uint32)
            flg[lo:hi] = ((w >> np.uint64(32)) & np.uint64(0x1F)).astype(np.uint8)
            lat = (w >> np.uint64(48)).astype(np.int64)
            wrong = np.flatnonzero(lat != self.latency)
            assert len(wrong) == 0, (
                f"{len(wrong)} results not at latency {self.latency}: "
                f"first at vector {lo + wrong[0]}: {lat[wrong[0]]}"
            )
            assert int(d.extra.value) == 0, f"{int(d.extra.value)} results without an operation"
        return res, flg
