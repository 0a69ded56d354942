"""What every bench shares: the `Bench` base class (the DUT, its log, its clock, bounded
waits) and the named pause generators for random idle and back-pressure on streams.

A bench's TB class derives from `Bench` (directly, or through `bfm.fsl.KernelBench` for
an FSL kernel between two links, or `bfm.bulk.BulkBench` for bulk vector runs):

    class TB(Bench):
        def __init__(self, dut):
            super().__init__(dut, dut.clk, period_ps=10_000)
            ...
        await tb.within(source.send(words), cycles=30 * n)   # a hang fails the test
"""

from __future__ import annotations

import itertools
import random
from collections.abc import Callable, Coroutine, Iterator
from typing import Any

from cocotb.clock import Clock
from cocotb.triggers import ClockCycles, with_timeout

PauseGen = Iterator[int] | None


class Bench:
    """The DUT `dut`, its `log`, the clock `clk` with a period of `period_ps`, started
    low (first rising edge after half a period) unless `start_clock` is False (a bench
    whose wrapper clocks itself); `within` bounds every wait."""

    def __init__(
        self, dut, clk, period_ps: int, *, start_clock: bool = True, clock_impl: str | None = None
    ) -> None:
        self.dut = dut
        self.log = dut._log
        self.clk = clk
        self.period_ps = int(period_ps)
        self.clock = Clock(
            clk, self.period_ps, unit="ps", **({"impl": clock_impl} if clock_impl else {})
        )
        if start_clock:
            self.clock.start(start_high=False)

    @property
    def period_ns(self) -> float:
        return self.period_ps / 1000

    async def within(self, awaitable: Coroutine[Any, Any, Any] | Any, cycles: float) -> Any:
        """Await with a bound of `cycles` clock periods, so a broken DUT fails the test
        instead of hanging it."""
        return await with_timeout(awaitable, int(cycles * self.period_ps), "ps")

    async def cycles(self, n: int) -> None:
        await ClockCycles(self.clk, n)


def _random_pauses(seed: int, p: float) -> Iterator[int]:
    rng = random.Random(seed)
    while True:
        yield int(rng.random() < p)


def _bursty_pauses(seed: int) -> Iterator[int]:
    """Runs of activity and stalls of random length (1..20 cycles each)."""
    rng = random.Random(seed)
    while True:
        yield from [0] * rng.randint(1, 20)
        yield from [1] * rng.randint(1, 20)


#: Named pause-generator factories: `pauses[name](seed)` -> a fresh generator (or None).
#: 1 means "pause this cycle" (source: no write; sink: no read).
pauses: dict[str, Callable[..., PauseGen]] = {
    "none": lambda seed=0: None,
    "every4": lambda seed=0: itertools.cycle([0, 0, 0, 1]),
    "half": lambda seed=0: itertools.cycle([0, 1]),
    "random30": lambda seed=0: _random_pauses(seed, 0.3),
    "random70": lambda seed=0: _random_pauses(seed, 0.7),
    "bursty": lambda seed=0: _bursty_pauses(seed),
}
