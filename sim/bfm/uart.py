"""Serial-line models of an asynchronous UART line, written from the frame definition
(start bit 0, data LSB first, optional parity, one stop bit) and knowing nothing of the
RTL: a decoder of a TX pin, a driver of an RX pin (baud error, bad parity, stop bit 0,
glitches, breaks) and a monitor of one-clock interrupt pulses. Used by every bench with
a UART (the OPB and AXI faces of the buffered UART, the system bench).
"""

from __future__ import annotations

from dataclasses import dataclass

import cocotb
from cocotb.triggers import Event, FallingEdge, RisingEdge, Timer
from cocotb.utils import get_sim_time


def parity_bit(value: int, data_bits: int, odd: bool) -> int:
    """The parity bit that makes the count of ones in data + parity even (odd)."""
    ones = bin(value & ((1 << data_bits) - 1)).count("1")
    return (ones + int(odd)) & 1


@dataclass(frozen=True)
class LineFormat:
    """Frame format: 1 start bit, `data_bits` LSB first, optional parity, 1 stop bit."""

    data_bits: int = 8
    parity: str | None = None  # None, "even" or "odd"

    @property
    def frame_bits(self) -> int:
        return self.data_bits + (self.parity is not None) + 2

    def levels(self, value: int, *, bad_parity: bool = False, stop: int = 1) -> list[int]:
        bits = [0] + [(value >> i) & 1 for i in range(self.data_bits)]
        if self.parity is not None:
            bits.append(parity_bit(value, self.data_bits, self.parity == "odd") ^ bad_parity)
        return bits + [stop]


def now_ps() -> int:
    return int(get_sim_time(unit="ps"))


async def until_ps(t_ps: int) -> None:
    delay = t_ps - now_ps()
    if delay > 0:
        await Timer(delay, "ps")


@dataclass(frozen=True)
class Frame:
    """A frame decoded from the line: data, parity / stop bit checks, start-bit edge."""

    data: int
    parity_ok: bool
    stop_ok: bool
    start_ps: int


class LineDecoder:
    """Decodes the DUT's TX line: waits for a falling edge, samples every bit in its
    middle at its own bit time (`bit_ps`), checks parity and the stop bit. Frames go to
    `frames` and to the callbacks. Knows nothing of the RTL."""

    def __init__(self, signal, fmt: LineFormat, bit_ps: int) -> None:
        self.signal, self.fmt, self.bit_ps = signal, fmt, bit_ps
        self.frames: list[Frame] = []
        self.callbacks: list = []
        self.busy = False
        self.starts: list[int] = []  # every falling edge that began a frame (ps)
        self._started = Event()
        self._task = cocotb.start_soon(self._run())

    def clear(self) -> None:
        self.frames.clear()

    async def wait_start(self, since_ps: int) -> int:
        """The time of the first start-bit edge at or after `since_ps` (waits for it)."""
        while True:
            later = [t for t in self.starts if t >= since_ps]
            if later:
                return later[0]
            self._started.clear()
            await self._started.wait()

    async def _run(self) -> None:
        f = self.fmt
        while True:
            await FallingEdge(self.signal)
            t0 = now_ps()
            self.busy = True
            self.starts.append(t0)
            self._started.set()
            samples = []
            for k in range(f.frame_bits):
                await until_ps(t0 + k * self.bit_ps + self.bit_ps // 2)
                samples.append(int(self.signal.value))
            self.busy = False
            if samples[0] != 0:
                continue  # a glitch, not a start bit
            data = sum(b << i for i, b in enumerate(samples[1 : 1 + f.data_bits]))
            parity_ok = True
            if f.parity is not None:
                parity_ok = samples[1 + f.data_bits] == parity_bit(
                    data, f.data_bits, f.parity == "odd"
                )
            frame = Frame(data, parity_ok, samples[-1] == 1, t0)
            self.frames.append(frame)
            for fn in self.callbacks:
                fn(frame)
            if samples[-1] == 0 and not int(self.signal.value):
                await RisingEdge(self.signal)


class LineDriver:
    """Drives the DUT's RX line from the frame definition, asynchronously to the clock:
    frames at any bit time (baud error), wrong parity, stop bit 0, low pulses (glitches,
    breaks). Times are absolute (no drift over a stream); `sent` keeps what was sent
    with the time its stop bit began."""

    def __init__(self, signal, fmt: LineFormat, bit_ps: int) -> None:
        self.signal, self.fmt, self.bit_ps = signal, fmt, bit_ps
        self.sent: list[tuple[int, int]] = []  # (value, stop-bit start in ps)
        signal.value = 1

    async def send(
        self,
        values,
        *,
        bit_ps: int | None = None,
        bad_parity: bool = False,
        stop: int = 1,
        gap_bits: float = 0.0,
    ) -> None:
        """Frames back to back (plus `gap_bits` of idle after each)."""
        bit = bit_ps or self.bit_ps
        t = now_ps()
        for v in values:
            levels = self.fmt.levels(v, bad_parity=bad_parity, stop=stop)
            for i, level in enumerate(levels):
                self.signal.value = level
                if i == len(levels) - 1:
                    self.sent.append((v, now_ps()))
                t += bit
                await until_ps(t)
            self.signal.value = 1
            t += int(gap_bits * bit)
            await until_ps(t)

    async def send_spiked(self, value: int, bit: int, offset: float, width: float) -> None:
        """One frame whose bit `bit` (0 = start) is inverted from `offset` to `offset +
        width` of a bit time: a noise spike."""
        levels = self.fmt.levels(value)
        t = now_ps()
        for i, level in enumerate(levels):
            self.signal.value = level
            if i == bit:
                await until_ps(t + int(offset * self.bit_ps))
                self.signal.value = 1 - level
                await until_ps(t + int((offset + width) * self.bit_ps))
                self.signal.value = level
            if i == len(levels) - 1:
                self.sent.append((value, now_ps()))
            t += self.bit_ps
            await until_ps(t)
        self.signal.value = 1

    async def low(self, duration_ps: int) -> None:
        """Hold the line at 0 for `duration_ps` (a glitch or a break), then 1."""
        self.signal.value = 0
        await Timer(duration_ps, "ps")
        self.signal.value = 1

    async def idle(self, bits: float) -> None:
        self.signal.value = 1
        await Timer(int(bits * self.bit_ps), "ps")


class IrqMonitor:
    """Records the rising edges of Interrupt and checks each pulse lasts one clock."""

    def __init__(self, signal, period_ps: int, log) -> None:
        self.signal, self.period_ps, self.log = signal, period_ps, log
        self.pulses: list[int] = []
        self.bad: list[str] = []
        self.pulse = Event()
        self._task = cocotb.start_soon(self._run())

    def clear(self) -> None:
        self.pulses.clear()

    async def _run(self) -> None:
        while True:
            await RisingEdge(self.signal)
            t0 = now_ps()
            self.pulses.append(t0)
            self.pulse.set()
            self.pulse.clear()
            await FallingEdge(self.signal)
            width = (now_ps() - t0) / self.period_ps
            if width != 1:
                self.bad.append(f"Interrupt pulse at {t0} ps lasted {width:g} clocks")
                self.log.error(self.bad[-1])

    def assert_clean(self) -> None:
        assert not self.bad, self.bad[0]
        assert int(self.signal.value) == 0, "Interrupt stuck at 1"
