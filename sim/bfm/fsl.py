"""FSL bus models (cocotb 2.x): a source that drives the master side of a link, a sink
that drives the read side, pause generators for idle / back-pressure, and an in-order
scoreboard that counts what it checked.

Both models change their outputs on the falling clock edge, from the flags sampled
there (flags only change on rising edges), so a source never writes while
`FSL_M_Full`=1 and a sink only reads while `FSL_S_Exists`=1 — as MicroBlaze's put/get
do, combinationally in the same cycle. The transfer itself happens at the next rising
edge; its time is recorded (`FslWord.time_ns`) so tests can count cycles exactly.

Typical kernel bench (the kernel between two `fsl_if` links in a sim/tb wrapper):

    src = FslSource.from_prefix(dut, "in_", dut.clk)    # in_data, in_control, in_write, in_full
    snk = FslSink.from_prefix(dut, "out_", dut.clk)     # out_data, ..., out_read, out_exists
    src.set_pause_generator(pauses["random30"](seed))   # random idle on the input
    snk.set_pause_generator(pauses["every4"]())         # back-pressure on the output
    sb = Scoreboard("out", dut._log); snk.add_callback(sb.check)
    sb.expect_many(model(...)); await src.send(words); await sb.wait_done(); sb.assert_done()
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Iterable
from dataclasses import dataclass

import cocotb
from cocotb.queue import Queue
from cocotb.triggers import ClockCycles, Event, FallingEdge, RisingEdge
from cocotb.utils import get_sim_time

from bfm.bench import Bench, PauseGen, pauses  # noqa: F401  (pauses: re-exported)

#: fsl_if holds FSL_Rst this many clocks after configuration (fsl_v20's SRL16)
POR_CYCLES = 16


@dataclass(frozen=True)
class FslWord:
    """One FSL transfer: 32-bit data and the control bit; `time_ns` is the rising edge
    at which it moved (None until then)."""

    data: int
    control: int = 0
    time_ns: float | None = None

    def key(self) -> tuple[int, int]:
        return (self.data, self.control)

    def __repr__(self) -> str:
        t = "" if self.time_ns is None else f" @{self.time_ns:g}ns"
        return f"FslWord(0x{self.data:08x}, ctl={self.control}{t})"


def as_word(item: FslWord | tuple[int, int] | int) -> FslWord:
    if isinstance(item, FslWord):
        return item
    if isinstance(item, tuple):
        return FslWord(int(item[0]), int(item[1]))
    return FslWord(int(item), 0)


def _flag(signal, unknown: int) -> int:
    """A 1-bit flag as 0/1; X or Z (before the DUT's first reset) reads as `unknown`."""
    try:
        return int(signal.value)
    except ValueError:
        return unknown


def _bus(dut, prefix: str, names: Iterable[str]) -> list:
    """Signals prefix+Name, or prefix+name where the DUT spells them in lower case."""
    found = []
    for n in names:
        for candidate in (prefix + n, prefix + n.lower()):
            if hasattr(dut, candidate):
                found.append(getattr(dut, candidate))
                break
        else:
            raise AttributeError(f"{dut._name} has no signal {prefix + n} / {prefix + n.lower()}")
    return found


# ------------------------------------------------------------------------ source
class FslSource:
    """Drives a link's master side: data, control and write, honouring full.

    `honour_full=False` makes a faulty master for negative tests: it writes whenever it
    has a word, and a word written while full is counted in `dropped` (it is lost, as
    on real hardware) instead of being retried.
    """

    def __init__(
        self, clk, data, control, write, full, *, name: str = "fsl_source", honour_full: bool = True
    ) -> None:
        self.clk, self.data, self.control, self.write, self.full = clk, data, control, write, full
        self.name = name
        self.honour_full = honour_full
        self._queue: deque[FslWord] = deque()
        self._pause: PauseGen = None
        self._idle = Event()
        self._idle.set()
        self.sent: list[FslWord] = []  # accepted words, with their edge times
        self.dropped: list[FslWord] = []  # written while full (honour_full=False only)
        self._callbacks: list[Callable[[FslWord], None]] = []
        self.write.value = 0
        self.data.value = 0
        self.control.value = 0
        self._task = cocotb.start_soon(self._run())

    @classmethod
    def from_prefix(cls, dut, prefix: str, clk, **kwargs) -> FslSource:
        """Signals `<prefix>Data, Control, Write, Full` (FSL_M_Data ... for "FSL_M_";
        lower-case names such as in_data ... for "in_")."""
        return cls(clk, *_bus(dut, prefix, ["Data", "Control", "Write", "Full"]), **kwargs)

    @property
    def count(self) -> int:
        return len(self.sent)

    def set_pause_generator(self, gen: PauseGen) -> None:
        self._pause = gen

    def add_callback(self, fn: Callable[[FslWord], None]) -> None:
        """fn(word) is called for every accepted word, at its rising edge."""
        self._callbacks.append(fn)

    def send_nowait(self, words: Iterable[FslWord | tuple[int, int] | int]) -> None:
        for w in words:
            self._queue.append(as_word(w))
        if self._queue:
            self._idle.clear()

    async def send(self, words: Iterable[FslWord | tuple[int, int] | int]) -> None:
        """Queue words and wait until all queued words are accepted."""
        self.send_nowait(words)
        await self.wait_idle()

    async def wait_idle(self) -> None:
        if self._queue or not self._idle.is_set():
            await self._idle.wait()

    def clear(self) -> None:
        """Forget queued words (e.g. when the bench resets the DUT)."""
        self._queue.clear()

    def idle(self) -> bool:
        return not self._queue and self._idle.is_set()

    async def _run(self) -> None:
        while True:
            await FallingEdge(self.clk)
            pause = next(self._pause) if self._pause is not None else 0
            word = self._queue[0] if self._queue else None
            full = _flag(self.full, 1)
            drive = word is not None and not pause and (not full or not self.honour_full)
            if drive:
                self.data.value = word.data
                self.control.value = word.control
            self.write.value = int(drive)
            await RisingEdge(self.clk)
            if drive:
                if self._queue and self._queue[0] is word:  # clear() may have run
                    self._queue.popleft()
                moved = FslWord(word.data, word.control, get_sim_time(unit="ns"))
                if full:
                    self.dropped.append(moved)
                else:
                    self.sent.append(moved)
                    for fn in self._callbacks:
                        fn(moved)
            if not self._queue:
                self._idle.set()


# ------------------------------------------------------------------------ sink
class FslSink:
    """Drives a link's read side: reads while exists (unless paused), takes data and
    control. Received words go to `queue` (for `recv`) and to the callbacks."""

    def __init__(self, clk, data, control, read, exists, *, name: str = "fsl_sink") -> None:
        self.clk, self.data, self.control, self.read, self.exists = clk, data, control, read, exists
        self.name = name
        self._pause: PauseGen = None
        self.queue: Queue[FslWord] = Queue()
        self.received: list[FslWord] = []
        self._callbacks: list[Callable[[FslWord], None]] = []
        self._enabled = True
        self.read.value = 0
        self._task = cocotb.start_soon(self._run())

    @property
    def enabled(self) -> bool:
        """A disabled sink does not read and leaves FSL_S_Read to the bench (it drives
        it to 0 once, when disabled)."""
        return self._enabled

    @enabled.setter
    def enabled(self, value: bool) -> None:
        if self._enabled and not value:
            self.read.value = 0
        self._enabled = bool(value)

    @classmethod
    def from_prefix(cls, dut, prefix: str, clk, **kwargs) -> FslSink:
        """Signals `<prefix>Data, Control, Read, Exists` (FSL_S_Data ... for "FSL_S_";
        lower-case names such as out_data ... for "out_")."""
        return cls(clk, *_bus(dut, prefix, ["Data", "Control", "Read", "Exists"]), **kwargs)

    @property
    def count(self) -> int:
        return len(self.received)

    def set_pause_generator(self, gen: PauseGen) -> None:
        self._pause = gen

    def add_callback(self, fn: Callable[[FslWord], None]) -> None:
        """fn(word) is called for every word read, at its rising edge."""
        self._callbacks.append(fn)

    async def recv(self) -> FslWord:
        return await self.queue.get()

    async def recv_until_control(self) -> list[FslWord]:
        """Words up to and including the next one with control=1 (e.g. a status word)."""
        words = []
        while True:
            w = await self.queue.get()
            words.append(w)
            if w.control:
                return words

    def clear(self) -> None:
        """Forget everything received so far (e.g. after a reset)."""
        self.received.clear()
        self.drain()

    def drain(self) -> list[FslWord]:
        words = []
        while not self.queue.empty():
            words.append(self.queue.get_nowait())
        return words

    async def _run(self) -> None:
        while True:
            await FallingEdge(self.clk)
            if not self._enabled:
                continue
            pause = next(self._pause) if self._pause is not None else 0
            take = not pause and bool(_flag(self.exists, 0))
            if take:
                data, control = int(self.data.value), int(self.control.value)
            self.read.value = int(take)
            await RisingEdge(self.clk)
            if take:
                word = FslWord(data, control, get_sim_time(unit="ns"))
                self.received.append(word)
                self.queue.put_nowait(word)
                for fn in self._callbacks:
                    fn(word)


# ------------------------------------------------------------------------ kernel bench
class KernelBench(Bench):
    """The common part of a bench for an FSL kernel in a sim/tb wrapper, i.e. the kernel
    between an input and an output `fsl_if`, with testbench ports `clk, rst, in_data,
    in_control, in_write, in_full, out_data, out_control, out_read, out_exists` and the
    probe `k_rst` (the kernel's FSL_Rst). Starts the clock (low first, edges every
    `period_ns`), an FslSource on in_ and an FslSink on out_; bench classes add the
    kernel's model and checks."""

    def __init__(self, dut, period_ns: float = 10) -> None:
        super().__init__(dut, dut.clk, round(period_ns * 1000), start_clock=False)
        dut.rst.value = 0
        self.source = FslSource.from_prefix(dut, "in_", dut.clk)
        self.sink = FslSink.from_prefix(dut, "out_", dut.clk)
        self.clock.start(start_high=False)

    def set_idle_generator(self, gen: PauseGen) -> None:
        self.source.set_pause_generator(gen)

    def set_backpressure_generator(self, gen: PauseGen) -> None:
        self.sink.set_pause_generator(gen)

    async def reset(self, cycles: int = 2) -> None:
        """SYS_Rst of both links for `cycles` edges (the kernel's FSL_Rst follows one
        clock later), then wait until it is released; the bus models forget everything
        queued or received before."""
        self.source.clear()
        await FallingEdge(self.dut.clk)
        self.dut.rst.value = 1
        await ClockCycles(self.dut.clk, cycles)
        await FallingEdge(self.dut.clk)
        self.dut.rst.value = 0
        for _ in range(POR_CYCLES + 4):  # a power-on reset may still run
            if not int(self.dut.k_rst.value):
                break
            await FallingEdge(self.dut.clk)
        assert not int(self.dut.k_rst.value), "FSL_Rst stuck after SYS_Rst"
        self.sink.clear()


# ------------------------------------------------------------------------ processor port
class FslPort:
    """The processor's side of two links, as MicroBlaze's blocking `put` / `get`: the
    master side `<prefix>M_Data, _Control, _Write, _Full` (to a kernel) and the slave
    side `<prefix>S_Data, _Control, _Read, _Exists` (from it). Unlike FslSource /
    FslSink it is only awake during a put or a get, so a long simulation with idle
    links costs no Python per clock. Outputs change on the falling edge from the flags
    sampled there; a word moves at the next rising edge. Both calls return at a falling
    edge (the times a caller takes with get_sim_time are falling edges)."""

    def __init__(self, dut, prefix: str, clk) -> None:
        self.clk = clk
        self.m_data, self.m_control, self.m_write, self.m_full = _bus(
            dut, prefix + "M_", ["Data", "Control", "Write", "Full"]
        )
        self.s_data, self.s_control, self.s_read, self.s_exists = _bus(
            dut, prefix + "S_", ["Data", "Control", "Read", "Exists"]
        )
        self.m_write.value = 0
        self.m_data.value = 0
        self.m_control.value = 0
        self.s_read.value = 0
        self.words_put = 0
        self.words_got = 0

    async def put(self, words: Iterable[FslWord | tuple[int, int] | int]) -> None:
        """Write `words` in order, waiting while the link is full; returns at the
        falling edge after the rising edge that took the last word."""
        queue = deque(as_word(w) for w in words)
        driven = False
        while queue or driven:
            await FallingEdge(self.clk)
            if driven:  # the word driven last cycle moved at the edge
                queue.popleft()
                self.words_put += 1
                driven = False
            if queue and not _flag(self.m_full, 1):
                self.m_data.value = queue[0].data
                self.m_control.value = queue[0].control
                self.m_write.value = 1
                driven = True
            else:
                self.m_write.value = 0

    async def get(self, n: int | None = None) -> tuple[list[FslWord], float]:
        """Read `n` words, or (n None) up to and including the next word with control
        = 1, waiting while the link is empty. Returns the words and the time (ns, a
        falling edge) at which the first of them was there to be read."""
        words: list[FslWord] = []
        t_first: float | None = None
        pending: tuple[int, int] | None = None
        while True:
            await FallingEdge(self.clk)
            now = get_sim_time(unit="ns")
            if pending is not None:  # popped at the rising edge just past
                words.append(FslWord(pending[0], pending[1], now))
                self.words_got += 1
                pending = None
                if (n is not None and len(words) == n) or (n is None and words[-1].control):
                    self.s_read.value = 0
                    assert t_first is not None
                    return words, t_first
            if _flag(self.s_exists, 0):
                if t_first is None:
                    t_first = now
                pending = (int(self.s_data.value), int(self.s_control.value))
                self.s_read.value = 1
            else:
                self.s_read.value = 0
