"""hdl/opb_uart_buffered.v: OPB UART with the UART Lite register map and deep FIFOs.

The DUT is driven through a protocol-following OPB master and watched by an OPB
protocol monitor (bfm/opb.py) on every transfer. The serial line is checked against
models that know nothing of the RTL: cocotbext-uart's source / sink (8-bit frames, no
parity) and, where parity, framing errors, breaks, glitches or exact timing are needed,
the line driver / decoder below, written from the frame definition (start bit 0, data
LSB first, optional parity, stop bit 1). Register semantics are those of UART Lite
(opb_uartlite / axi_uartlite) as documented in the header of the RTL.

Configurations: `lite16` (UART Lite depth, 8N1), `deep256` (7O1, the smallest 64-byte
address range, a fractional baud divisor of 4.34 clocks per sample), `deep4096` (5E1,
block RAM FIFOs) at 16x4 clocks per bit sample for speed, and `real115200` (50 MHz /
115200 8N1, the thesis setting) for throughput and latency. `UART_SLOW=1` adds the RX
full boundary at depth 4096 (4097 frames on the line):
`UART_SLOW=1 make test ARGS='sim/test_uart.py -k deep4096'`.
"""

from __future__ import annotations

import os
import random

import cocotb
import pytest
from cocotb.triggers import (
    ClockCycles,
    Event,
    FallingEdge,
    ReadOnly,
    RisingEdge,
    Timer,
)
from cocotbext.uart import UartSink, UartSource

import harness
from bfm.bench import Bench
from bfm.opb import OpbMaster, OpbMonitor
from bfm.scoreboard import Scoreboard
from bfm.uart import (
    IrqMonitor,
    LineDecoder,
    LineDriver,
    LineFormat,
    now_ps,
    until_ps,
)

# register offsets and bits (UART Lite map + extensions, see the RTL header)
RX_FIFO, TX_FIFO, STAT, CTRL = 0x00, 0x04, 0x08, 0x0C
RX_OCC, TX_OCC, RX_THR, IRQ_CFG, INFO, LINE = 0x10, 0x14, 0x18, 0x1C, 0x20, 0x24
ST_RX_VALID, ST_RX_FULL, ST_TX_EMPTY, ST_TX_FULL = 0x01, 0x02, 0x04, 0x08
ST_IE, ST_OVERRUN, ST_FRAME, ST_PARITY = 0x10, 0x20, 0x40, 0x80
CR_RST_TX, CR_RST_RX, CR_IE = 0x01, 0x02, 0x10
LN_BREAK, LN_TX_DROP, LN_TX_BUSY, LN_RX_BUSY, LN_RX_LINE = 0x01, 0x02, 0x04, 0x08, 0x10

CORE = "opb_uart_buffered"


# ============================================================================ bench
class TB(Bench):
    def __init__(self, dut) -> None:
        p = harness.param
        self.base = p("C_BASEADDR")
        self.high = p("C_HIGHADDR")
        self.clk_freq = p("C_CLK_FREQ")
        self.baud = p("C_BAUDRATE")
        self.data_bits = p("C_DATA_BITS", 8)
        self.use_parity = p("C_USE_PARITY", 0)
        self.odd = p("C_ODD_PARITY", 0)
        self.tx_depth = p("C_TX_FIFO_DEPTH")
        self.rx_depth = p("C_RX_FIFO_DEPTH")
        for name in ("OPB_ABus", "OPB_DBus", "Sl_DBus"):
            assert len(getattr(dut, name)) == 32
        assert len(dut.OPB_BE) == 4
        self.fmt = LineFormat(
            self.data_bits, ("odd" if self.odd else "even") if self.use_parity else None
        )
        super().__init__(
            dut, dut.OPB_Clk, round(1e12 / self.clk_freq), start_clock=False, clock_impl="gpi"
        )
        self.bit_ps = round(1e12 / self.baud)
        self.frame_ps = self.fmt.frame_bits * self.bit_ps
        self.frame_cycles = self.frame_ps / self.period_ps
        self.data_mask = (1 << self.data_bits) - 1
        dut.OPB_Rst.value = 1
        dut.RX.value = 1
        self.opb = OpbMaster(dut, dut.OPB_Clk)
        self.mon = OpbMonitor(
            dut, dut.OPB_Clk, claims=lambda a: self.base <= a <= self.high, reset=dut.OPB_Rst
        )
        self.line_out = LineDecoder(dut.TX, self.fmt, self.bit_ps)
        self.line_in = LineDriver(dut.RX, self.fmt, self.bit_ps)
        self.irq = IrqMonitor(dut.Interrupt, self.period_ps, self.log)
        self.clock.start(start_high=False)

    # -------------------------------------------------------------- helpers
    async def within_frames(self, awaitable, frames: float):
        """Await with a bound of `frames` frame times (plus 2000 clocks)."""
        return await self.within(awaitable, frames * self.frame_cycles + 2000)

    async def reset(self, arm: bool = True) -> None:
        """OPB_Rst for 3 clocks; with `arm`, then one idle frame time, after which the
        receiver accepts start bits (uart_rx arming rule)."""
        self.opb.clear()
        await FallingEdge(self.dut.OPB_Clk)
        self.dut.OPB_Rst.value = 1
        await ClockCycles(self.dut.OPB_Clk, 3)
        await FallingEdge(self.dut.OPB_Clk)
        self.dut.OPB_Rst.value = 0
        if arm:
            await Timer(self.frame_ps + 2 * self.bit_ps, "ps")
        self.line_out.clear()
        self.irq.clear()

    async def rd(self, off: int, be: int = 0xF) -> int:
        return await self.opb.read(self.base + off, be)

    async def wr(self, off: int, value: int, be: int = 0xF) -> None:
        await self.opb.write(self.base + off, value, be)

    async def stat(self) -> int:
        return await self.rd(STAT)

    async def write_burst(self, values) -> None:
        """TX writes back to back (one every 2 clocks)."""
        ts = [self.opb.submit(self.base + TX_FIFO, rnw=False, data=v) for v in values]
        for t in ts:
            await t.done.wait()
            assert not t.timeout

    async def read_rx(self, n: int) -> list[int]:
        """n RX reads back to back."""
        ts = [self.opb.submit(self.base + RX_FIFO, rnw=True) for _ in range(n)]
        out = []
        for t in ts:
            await t.done.wait()
            assert not t.timeout and t.rdata is not None
            out.append(t.rdata)
        return out

    async def wait_frames_out(self, n: int, frames: float | None = None) -> None:
        """Until the line decoder has n frames."""

        async def _wait():
            while len(self.line_out.frames) < n:
                await Timer(self.bit_ps, "ps")
            while self.line_out.busy:
                await Timer(self.bit_ps, "ps")

        await self.within_frames(_wait(), frames if frames is not None else n + 4)

    async def wait_rx_count(self, n: int, frames: float) -> None:
        """Until RX_OCC >= n, polling once per frame time."""

        async def _wait():
            while await self.rd(RX_OCC) < n:
                await Timer(self.frame_ps // 2, "ps")

        await self.within_frames(_wait(), frames)

    def cycles(self, ps: int) -> float:
        return ps / self.period_ps

    def finish(self, min_transfers: int = 1) -> None:
        self.mon.assert_clean(min_transfers)
        self.irq.assert_clean()


def rng_for(tb: TB) -> random.Random:
    tb.log.info("random seed %d", cocotb.RANDOM_SEED)
    return random.Random(cocotb.RANDOM_SEED)


def info_word(tb: TB) -> int:
    return (
        0x01 << 24
        | tb.odd << 13
        | tb.use_parity << 12
        | tb.data_bits << 8
        | (tb.rx_depth.bit_length() - 1) << 4
        | (tb.tx_depth.bit_length() - 1)
    )


# ============================================================================ tests
@cocotb.test()
async def reset_values(dut) -> None:
    """After OPB_Rst: STAT = TX empty only, empty RX reads 0, occupancies 0, extension
    registers at their reset values, INFO matches the parameters, TX idle at 1,
    Interrupt 0; write-only registers read 0; RX_THR / IRQ_CFG read back."""
    tb = TB(dut)
    await tb.reset(arm=False)
    assert int(dut.TX.value) == 1 and int(dut.Interrupt.value) == 0
    assert await tb.stat() == ST_TX_EMPTY
    assert await tb.rd(RX_FIFO) == 0
    for off, exp in (
        (RX_OCC, 0),
        (TX_OCC, 0),
        (RX_THR, 0),
        (IRQ_CFG, 0),
        (INFO, info_word(tb)),
        (LINE, LN_RX_LINE),
        (TX_FIFO, 0),
        (CTRL, 0),
    ):
        got = await tb.rd(off)
        assert got == exp, f"register 0x{off:02x} = 0x{got:08x} after reset, expected 0x{exp:08x}"
    await tb.wr(RX_THR, 0xFFFF_1234)
    await tb.wr(IRQ_CFG, 0xFFFF_FFFF)
    assert await tb.rd(RX_THR) == 0x1234
    assert await tb.rd(IRQ_CFG) == 0x3
    await tb.reset(arm=False)
    assert await tb.rd(RX_THR) == 0 and await tb.rd(IRQ_CFG) == 0, "reset clears extensions"
    assert all(t.latency == 1 for t in tb.mon.acknowledged())
    tb.finish(14)


@cocotb.test()
async def address_decode(dut) -> None:
    """Accesses outside C_BASEADDR..C_HIGHADDR are not acknowledged (the master times
    out) and change nothing; offsets inside the range but outside the register map are
    acknowledged, read 0 and ignore writes; byte addresses within a word decode to that
    word; every acknowledge comes one clock after select."""
    tb = TB(dut)
    await tb.reset()
    size = tb.high - tb.base + 1
    outside = [
        tb.base - 4,
        tb.base - 1,
        tb.high + 1,
        tb.high + 4,
        tb.base ^ 0x8000_0000,
        tb.base + 2 * size,
        (tb.base + 4) ^ size,
    ]
    for addr in outside:
        t = await tb.opb.transfer(addr, rnw=False, data=0x41)  # TX FIFO's offset 4
        assert t.timeout, f"write of 0x{addr:08x} (outside the range) was acknowledged"
        t = await tb.opb.transfer(addr, rnw=True)
        assert t.timeout, f"read of 0x{addr:08x} (outside the range) was acknowledged"
    unmapped = [0x28, 0x2C, 0x30, 0x3C]
    if size > 64:
        unmapped += [0x40, 0x44, 0x48, 0x4C, size - 4, size - 0x40 + 0x04]
    for off in unmapped:
        await tb.wr(off, 0xFFFF_FFFF)
        assert await tb.rd(off) == 0, f"unmapped offset 0x{off:x} reads non-zero"
    # none of those writes did anything
    assert await tb.stat() == ST_TX_EMPTY
    for off in (RX_OCC, TX_OCC, RX_THR, IRQ_CFG):
        assert await tb.rd(off) == 0
    await Timer(2 * tb.frame_ps, "ps")
    assert not tb.line_out.frames, "a write outside the map or range sent a byte"
    # byte addresses inside a word
    assert await tb.opb.read(tb.base + STAT + 3, be=0x1) == ST_TX_EMPTY
    assert await tb.opb.read(tb.base + INFO + 1, be=0x2) == info_word(tb) & 0xFF00
    n_out = 2 * len(outside)
    acked = tb.mon.acknowledged()
    assert len(tb.mon.transfers) - len(acked) == n_out
    assert all(t.latency == 1 for t in acked), sorted({t.latency for t in acked})
    tb.finish(n_out + 2 * len(unmapped))


@cocotb.test()
async def byte_lanes(dut) -> None:
    """Writes change only enabled bytes; reads drive only enabled lanes (the monitor
    checks every acknowledge); the registers live in lane OPB_BE[0] = DBus[7:0], and an
    access without that lane has no side effect (no push, pop, clear or CTRL action)."""
    tb = TB(dut)
    await tb.reset()
    await tb.wr(RX_THR, 0x1234_5678, be=0x1)
    assert await tb.rd(RX_THR) == 0x78
    await tb.wr(RX_THR, 0x0000_AB00, be=0x2)
    assert await tb.rd(RX_THR) == 0xAB78
    await tb.wr(RX_THR, 0xFFFF_FFFF, be=0xC)
    assert await tb.rd(RX_THR) == 0xAB78
    assert await tb.rd(RX_THR, be=0x2) == 0xAB00
    assert await tb.rd(RX_THR, be=0xD) == 0x78
    assert await tb.rd(INFO, be=0x8) == info_word(tb) & 0xFF00_0000
    await tb.wr(RX_THR, 0)
    # TX write without lane 0: not pushed
    await tb.wr(TX_FIFO, 0x5A, be=0xE)
    assert await tb.rd(TX_OCC) == 0
    await tb.wr(CTRL, CR_IE, be=0xE)
    assert not await tb.stat() & ST_IE
    await tb.wr(TX_FIFO, 0x5A, be=0x1)
    await tb.wait_frames_out(1)
    assert [f.data for f in tb.line_out.frames] == [0x5A & tb.data_mask]
    # RX read without lane 0: data masked, not popped; STAT without lane 0: not cleared
    await tb.line_in.send([0x3C], stop=0)  # framing error
    await tb.line_in.idle(2)
    await tb.line_in.send([0x3C & tb.data_mask])
    await tb.wait_rx_count(1, 4)
    assert await tb.rd(RX_FIFO, be=0xE) == 0
    assert await tb.rd(RX_OCC) == 1
    assert await tb.rd(STAT, be=0xE) == 0
    assert await tb.stat() & ST_FRAME, "STAT read without lane 0 cleared the error"
    assert not await tb.stat() & ST_FRAME
    assert await tb.rd(RX_FIFO, be=0x1) == 0x3C & tb.data_mask
    assert await tb.rd(RX_OCC) == 0
    tb.finish(20)


@cocotb.test()
async def tx_stream(dut) -> None:
    """Random bytes written in bursts as the FIFO has room come out in order with
    correct parity and stop bits; a FIFO full of bytes leaves as back-to-back frames
    (start bits exactly one frame time apart, within one clock of the baud tick)."""
    tb = TB(dut)
    await tb.reset()
    rng = rng_for(tb)
    n = 150
    values = [rng.getrandbits(tb.data_bits) for _ in range(n)]
    sb = Scoreboard("tx line", tb.log)
    sb.expect_many((v, True, True) for v in values)
    tb.line_out.callbacks.append(lambda f: sb.check((f.data, f.parity_ok, f.stop_ok)))

    async def writer(vals):
        i = 0
        while i < len(vals):
            room = tb.tx_depth - await tb.rd(TX_OCC)
            if room:
                await tb.write_burst(vals[i : i + room])
                i += room
            await Timer(rng.randint(1, 3) * tb.frame_ps, "ps")

    await tb.within_frames(writer(values), 2 * n + 10)
    await tb.within_frames(sb.wait_done(), n + 10)
    sb.assert_done()
    # back to back: fill the idle FIFO at once
    await tb.wait_frames_out(n)
    tb.line_out.clear()
    m = min(tb.tx_depth, 40)
    burst = [rng.getrandbits(tb.data_bits) for _ in range(m)]
    await tb.write_burst(burst)
    await tb.wait_frames_out(m)
    frames = tb.line_out.frames
    assert [f.data for f in frames] == burst and all(f.stop_ok and f.parity_ok for f in frames)
    gaps = [tb.cycles(b.start_ps - a.start_ps) for a, b in zip(frames, frames[1:], strict=False)]
    total = tb.cycles(frames[-1].start_ps - frames[0].start_ps)
    tb.log.info(
        "back-to-back frames: %d, gaps %g..%g clocks, nominal %g",
        m,
        min(gaps),
        max(gaps),
        tb.frame_cycles,
    )
    assert all(abs(g - tb.frame_cycles) <= 1 for g in gaps), (min(gaps), max(gaps))
    assert abs(total - (m - 1) * tb.frame_cycles) <= 1
    tb.finish()


@cocotb.test()
async def rx_stream(dut) -> None:
    """A continuous stream of random frames (no idle between them) from the line
    driver arrives in order, with no error flag."""
    tb = TB(dut)
    await tb.reset()
    rng = rng_for(tb)
    n = 150
    values = [rng.getrandbits(tb.data_bits) for _ in range(n)]
    sending = cocotb.start_soon(tb.line_in.send(values))
    got: list[int] = []

    async def reader():
        while len(got) < n:
            k = await tb.rd(RX_OCC)
            if k:
                got.extend(await tb.read_rx(k))
            await Timer(rng.randint(1, 6) * tb.frame_ps, "ps")

    await tb.within_frames(reader(), n + 20)
    await sending
    assert got == values
    assert await tb.stat() == ST_TX_EMPTY
    tb.finish()


SLOW = bool(os.environ.get("UART_SLOW"))


@cocotb.test()
@cocotb.parametrize(baud_error=[-0.04, -0.03, 0.0, 0.03, 0.04])
async def full_duplex(dut, baud_error: float) -> None:
    """Random bytes both ways at the same time, continuous streams, the line model
    running at a baud rate off by `baud_error` (at least that much in magnitude):
    cocotbext-uart's source and sink for 8-bit frames without parity, the line driver /
    decoder otherwise. +4% needs the receiver to take a start bit at the stop bit's
    vote (uart_rx.v)."""
    tb = TB(dut)
    await tb.reset()
    rng = rng_for(tb)
    # integer line bit time in ns (cocotbext-uart truncates to ns), rounded away from
    # the nominal so that the error is at least |baud_error|
    nominal_ns = 1e9 / tb.baud
    exact = nominal_ns / (1 + baud_error)
    bit_ns = int(exact) if baud_error > 0 else -int(-exact // 1)
    err = nominal_ns / bit_ns - 1
    tb.log.info("line model: %d ns per bit, baud error %+.3f%%", bit_ns, 100 * err)
    assert abs(err) >= abs(baud_error)
    n = 100
    to_dut = [rng.getrandbits(tb.data_bits) for _ in range(n)]
    from_dut = [rng.getrandbits(tb.data_bits) for _ in range(n)]
    use_ext = tb.fmt.parity is None and tb.data_bits == 8
    if use_ext:
        model_baud = 1e9 / (bit_ns + 0.25)  # int(1e9 / baud) == bit_ns
        source = UartSource(dut.RX, baud=model_baud, bits=tb.data_bits)
        sink = UartSink(dut.TX, baud=model_baud, bits=tb.data_bits)
        await source.write(to_dut)
    else:
        decoder = LineDecoder(dut.TX, tb.fmt, bit_ns * 1000)
        sending = cocotb.start_soon(tb.line_in.send(to_dut, bit_ps=bit_ns * 1000))
    got: list[int] = []

    async def writer():
        i = 0
        while i < n:
            room = tb.tx_depth - await tb.rd(TX_OCC)
            if room:
                await tb.write_burst(from_dut[i : i + room])
                i += room
            await Timer(rng.randint(1, 4) * tb.frame_ps, "ps")

    async def reader():
        while len(got) < n:
            k = await tb.rd(RX_OCC)
            if k:
                got.extend(await tb.read_rx(k))
            await Timer(rng.randint(1, 4) * tb.frame_ps, "ps")

    w = cocotb.start_soon(writer())
    await tb.within_frames(reader(), 2 * n + 20)
    await tb.within_frames(w, n)
    if use_ext:

        async def _sink_done():
            while sink.count() < n:
                await Timer(tb.frame_ps, "ps")

        await tb.within_frames(_sink_done(), n + 10)
        out = list(sink.read_nowait())
        assert source.empty()
    else:
        await sending

        async def _decoded():
            while len(decoder.frames) < n:
                await Timer(tb.frame_ps, "ps")

        await tb.within_frames(_decoded(), n + 10)
        assert all(f.stop_ok and f.parity_ok for f in decoder.frames)
        out = [f.data for f in decoder.frames]
    assert got == to_dut, "RX: bytes from the line model differ"
    assert out == from_dut, "TX: bytes on the line differ"
    st = await tb.stat()
    assert not st & (ST_OVERRUN | ST_FRAME | ST_PARITY), f"STAT = 0x{st:02x}"
    tb.finish()


@cocotb.test()
async def fifo_boundaries(dut) -> None:
    """TX: STAT TX full exactly at C_TX_FIFO_DEPTH bytes, a write while full is dropped
    (LINE TX_DROP), the accepted bytes leave in order. RX: RX full exactly at
    C_RX_FIFO_DEPTH bytes; one more frame is an overrun: that byte is lost, every stored
    byte is kept, the sticky overrun bit is cleared by the STAT read; empty after
    reading all (a further read returns 0)."""
    tb = TB(dut)
    await tb.reset()
    rng = rng_for(tb)
    d = tb.tx_depth
    # ---------------- TX
    accepted: list[int] = []

    def new(k: int) -> list[int]:
        vals = [rng.getrandbits(tb.data_bits) for _ in range(k)]
        accepted.extend(vals)
        return vals

    # fill in bursts until TX_OCC says full (the transmitter keeps taking bytes)
    async def fill():
        await tb.write_burst(new(1))
        while (occ := await tb.rd(TX_OCC)) < d:
            await tb.write_burst(new(d - occ))

    await tb.within_frames(fill(), 4 + 4 * d / tb.frame_cycles)
    # right after a start bit nothing is taken for a whole frame: top up, then check
    await tb.within_frames(tb.line_out.wait_start(now_ps()), 2)
    assert await tb.rd(TX_OCC) == d - 1
    st = await tb.stat()
    assert not st & ST_TX_FULL and not st & ST_TX_EMPTY, f"STAT 0x{st:02x} at {d - 1} bytes"
    await tb.write_burst(new(1))
    queued = len(accepted)
    st = await tb.stat()
    assert st & ST_TX_FULL and not st & ST_TX_EMPTY, f"STAT 0x{st:02x} at {d} bytes"
    assert await tb.rd(TX_OCC) == d
    await tb.wr(TX_FIFO, 0xFF)  # dropped
    assert await tb.rd(TX_OCC) == d
    assert await tb.rd(LINE) & LN_TX_DROP
    assert not await tb.rd(LINE) & LN_TX_DROP, "TX_DROP is cleared by reading LINE"
    if d <= 256:
        await tb.wait_frames_out(queued, queued + 4)
        assert [f.data for f in tb.line_out.frames] == accepted
        assert await tb.stat() == ST_TX_EMPTY
    else:
        await tb.wr(CTRL, CR_RST_TX)
        assert await tb.rd(TX_OCC) == 0 and await tb.stat() & ST_TX_EMPTY
        await Timer(2 * tb.frame_ps, "ps")
        k = len(tb.line_out.frames)
        assert 1 <= k < queued and [f.data for f in tb.line_out.frames] == accepted[:k]
    # ---------------- RX
    d = tb.rx_depth
    if d > 256 and not SLOW:
        tb.log.info("RX boundary at depth %d skipped (UART_SLOW=1 runs it)", d)
        tb.finish()
        return
    await tb.reset()
    values = [rng.getrandbits(tb.data_bits) for _ in range(d + 1)]
    await tb.within_frames(tb.line_in.send(values[: d - 1]), d + 2)
    await tb.line_in.idle(1)
    assert await tb.rd(RX_OCC) == d - 1
    st = await tb.stat()
    assert st & ST_RX_VALID and not st & ST_RX_FULL, f"STAT 0x{st:02x} at {d - 1} bytes"
    await tb.line_in.send(values[d - 1 : d])
    await tb.line_in.idle(1)
    assert await tb.rd(RX_OCC) == d
    st = await tb.stat()
    assert st & ST_RX_FULL and st & ST_RX_VALID and not st & ST_OVERRUN, f"STAT 0x{st:02x}"
    await tb.line_in.send(values[d:])  # overrun: this byte is lost
    await tb.line_in.idle(1)
    assert await tb.rd(RX_OCC) == d
    st = await tb.stat()
    assert st & ST_OVERRUN and st & ST_RX_FULL, f"STAT 0x{st:02x} after the overrun"
    assert not await tb.stat() & ST_OVERRUN, "overrun is cleared by reading STAT"
    got = await tb.read_rx(d)
    assert got == values[:d], "stored bytes changed by the overrun"
    assert not await tb.stat() & ST_RX_VALID and await tb.rd(RX_FIFO) == 0
    tb.finish()


@cocotb.test()
async def line_errors(dut) -> None:
    """Framing error (stop bit 0): byte not stored, STAT frame error until read.
    Parity error: byte stored, STAT parity error until read. Break (line low for three
    frames): one framing error + LINE break, nothing stored, not repeated while the line
    stays low; reception works afterwards. Glitches shorter than half a bit are
    ignored; a pulse of 0.7 bit is a start bit."""
    tb = TB(dut)
    await tb.reset()
    m = tb.data_mask
    # framing error
    await tb.line_in.send([0x55 & m], stop=0)
    await tb.line_in.idle(2)
    assert await tb.rd(RX_OCC) == 0
    st = await tb.stat()
    assert st & ST_FRAME and not st & (ST_RX_VALID | ST_PARITY | ST_OVERRUN), f"0x{st:02x}"
    assert not await tb.stat() & ST_FRAME
    assert not await tb.rd(LINE) & LN_BREAK, "a framing error with data is not a break"
    await tb.line_in.send([0xA3 & m])
    await tb.line_in.idle(1)
    assert await tb.rd(RX_FIFO) == 0xA3 & m and await tb.stat() == ST_TX_EMPTY
    # parity error
    if tb.use_parity:
        await tb.line_in.send([0x5A & m], bad_parity=True)
        await tb.line_in.idle(1)
        st = await tb.stat()
        assert st & ST_PARITY and st & ST_RX_VALID and not st & ST_FRAME, f"0x{st:02x}"
        assert not await tb.stat() & ST_PARITY
        assert await tb.rd(RX_FIFO) == 0x5A & m
    # break: low for 3 frames, checked half-way (reported) and at the end (not again)
    brk = cocotb.start_soon(tb.line_in.low(3 * tb.frame_ps))
    await Timer(int(1.6 * tb.frame_ps), "ps")
    assert await tb.stat() & ST_FRAME
    assert await tb.rd(LINE) & LN_BREAK
    await brk
    await tb.line_in.idle(0.5)
    assert not await tb.stat() & ST_FRAME, "break reported more than once"
    line = await tb.rd(LINE)
    assert not line & LN_BREAK and line & LN_RX_LINE
    assert await tb.rd(RX_OCC) == 0
    await tb.line_in.send([0x3C & m])
    await tb.line_in.idle(1)
    assert await tb.rd(RX_FIFO) == 0x3C & m and await tb.stat() == ST_TX_EMPTY
    # glitches
    for width in (0.1, 0.3, 0.45):
        await tb.line_in.low(int(width * tb.bit_ps))
        await tb.line_in.idle(tb.fmt.frame_bits + 1)
        assert await tb.rd(RX_OCC) == 0, f"a {width}-bit glitch was taken for a start bit"
        assert not await tb.rd(LINE) & LN_RX_BUSY
        assert await tb.stat() == ST_TX_EMPTY
    await tb.line_in.low(int(0.7 * tb.bit_ps))
    await tb.line_in.idle(tb.fmt.frame_bits + 1)
    assert await tb.rd(RX_OCC) == 1, "a 0.7-bit low pulse is a start bit"
    assert await tb.rd(RX_FIFO) == m, "data bits after it are all 1"
    await tb.stat()
    # noise: a spike of 3/4 of a sample period (3/64 bit) hits at most one of the three
    # votes, wherever it falls between samples 6 and 10; a receiver that sampled once
    # in mid-bit would take some of them
    for value in (0x00, m):
        for bit in (0, 2, tb.data_bits):
            for k in range(9):
                offset = (6 + 0.4 * k) / 16
                await tb.line_in.send_spiked(value, bit, offset, 0.75 / 16)
            await tb.line_in.idle(1)
            got = await tb.read_rx(await tb.rd(RX_OCC))
            assert got == [value] * 9, (
                f"a spike shorter than a sample in bit {bit} changed 0x{value:02x}: {got}"
            )
            assert await tb.stat() == ST_TX_EMPTY
    tb.finish()


@cocotb.test()
async def error_flags_not_lost(dut) -> None:
    """STAT is read back to back (with random gaps) while framing errors arrive: every
    read clears the sticky bits, and an error arriving at the very clock of a clearing
    read is kept for the next read, so each error is seen exactly once."""
    tb = TB(dut)
    await tb.reset()
    rng = rng_for(tb)
    n = 12
    seen = 0

    async def send_errors():
        for _ in range(n):
            await tb.line_in.send([0x55 & tb.data_mask], stop=0)
            await tb.line_in.idle(1 + rng.random())

    async def poll():
        nonlocal seen
        while not sender.done():
            seen += bool(await tb.stat() & ST_FRAME)
            if rng.random() < 0.5:  # shift the next read by one clock
                await ClockCycles(dut.OPB_Clk, 2)
        seen += bool(await tb.stat() & ST_FRAME)

    sender = cocotb.start_soon(send_errors())
    await tb.within_frames(poll(), 3 * n + 4)
    tb.log.info("%d framing errors, seen by %d STAT reads", n, seen)
    assert seen == n, f"{n} framing errors, {seen} seen"
    assert await tb.rd(RX_OCC) == 0
    tb.finish(n)


@cocotb.test()
async def ctrl_register(dut) -> None:
    """CTRL: 0x10 enables the interrupt (STAT 0x10) until the next CTRL write; 0x01 /
    0x02 empty the TX / RX FIFO once (the reset bits do not stick: later bytes are
    kept); the frame on the line is finished; sticky errors are not cleared by CTRL."""
    tb = TB(dut)
    await tb.reset()
    m = tb.data_mask
    await tb.wr(CTRL, CR_IE)
    assert await tb.stat() == ST_TX_EMPTY | ST_IE
    await tb.wr(CTRL, 0)
    assert await tb.stat() == ST_TX_EMPTY
    # TX FIFO reset with the interrupt enable in the same write
    await tb.write_burst([0x11, 0x22, 0x33, 0x44, 0x55])
    assert await tb.rd(TX_OCC) == 4, "one byte taken by the transmitter at once"
    await tb.wr(CTRL, CR_RST_TX | CR_IE)
    assert await tb.rd(TX_OCC) == 0
    assert await tb.stat() == ST_TX_EMPTY | ST_IE
    await Timer(3 * tb.frame_ps, "ps")
    assert [f.data for f in tb.line_out.frames] == [0x11 & m], "TX FIFO reset"
    assert tb.line_out.frames[0].stop_ok, "the frame on the line is finished"
    await tb.write_burst([0x66, 0x77])
    await tb.wr(CTRL, CR_IE)  # no reset bit: bytes stay
    await tb.wait_frames_out(3)
    assert [f.data for f in tb.line_out.frames] == [x & m for x in (0x11, 0x66, 0x77)]
    # RX FIFO reset; errors survive it
    await tb.line_in.send([0x01, 0x02, 0x03])
    await tb.line_in.send([0x04], stop=0)
    await tb.line_in.idle(2)
    assert await tb.rd(RX_OCC) == 3
    await tb.wr(CTRL, CR_RST_RX)
    st = await tb.stat()
    assert st == ST_TX_EMPTY | ST_FRAME, f"STAT 0x{st:02x} after RX FIFO reset"
    assert await tb.rd(RX_OCC) == 0 and await tb.rd(RX_FIFO) == 0
    await tb.line_in.send([0x05])
    await tb.line_in.idle(1)
    await tb.wr(CTRL, 0)
    assert await tb.read_rx(2) == [0x05, 0], "RX byte after a FIFO reset"
    tb.finish()


@cocotb.test()
async def interrupts(dut) -> None:
    """Interrupt: one-clock pulses while enabled, as axi_uartlite: RX FIFO becomes
    non-empty, or is read and still holds data; TX FIFO becomes empty after a write;
    RX_OCC reaches RX_THR. IRQ_CFG masks the first two. None while disabled. Then an
    edge-triggered handler in the style of XUartLite_InterruptHandler receives a
    stream without losing a byte."""
    tb = TB(dut)
    await tb.reset()
    rng = rng_for(tb)
    irq = tb.irq

    async def pulses_after(coro) -> int:
        n0 = len(irq.pulses)
        await coro
        await ClockCycles(dut.OPB_Clk, 4)
        return len(irq.pulses) - n0

    rx1 = tb.line_in.send([0x31])
    assert await pulses_after(rx1) == 0, "pulse while disabled"
    await tb.line_in.idle(1)
    assert await pulses_after(tb.wr(CTRL, CR_IE)) == 0, "enabling is no edge"
    assert await pulses_after(tb.rd(RX_FIFO)) == 0, "read that empties: no pulse"

    async def rx_and_idle(vals):
        await tb.line_in.send(vals)
        await tb.line_in.idle(1)

    assert await pulses_after(rx_and_idle([0x32])) == 1, "RX became non-empty"
    assert await pulses_after(rx_and_idle([0x33, 0x34])) == 0, "RX already non-empty"
    assert await pulses_after(tb.rd(RX_FIFO)) == 1, "read, data remains"
    assert await pulses_after(tb.rd(RX_FIFO)) == 1, "read, data remains"
    assert await pulses_after(tb.rd(RX_FIFO)) == 0, "read that empties"

    async def tx_and_drain(vals):
        await tb.write_burst(vals)
        n = len(tb.line_out.frames) + len(vals)
        await tb.wait_frames_out(n)

    assert await pulses_after(tx_and_drain([0x41])) == 1, "TX FIFO became empty"
    assert await pulses_after(tx_and_drain([0x42, 0x43, 0x44])) == 1, "TX FIFO became empty"
    # masks
    await tb.wr(IRQ_CFG, 0x1)
    assert await pulses_after(rx_and_idle([0x35])) == 0, "RX-data interrupt masked"
    assert await pulses_after(tx_and_drain([0x45])) == 1
    await tb.wr(IRQ_CFG, 0x2)
    assert await pulses_after(tx_and_drain([0x46])) == 0, "TX-empty interrupt masked"
    assert await pulses_after(tb.rd(RX_FIFO)) == 0
    assert await pulses_after(rx_and_idle([0x36])) == 1
    await tb.rd(RX_FIFO)
    # RX threshold, both UART Lite sources masked
    await tb.wr(IRQ_CFG, 0x3)
    await tb.wr(RX_THR, 4)
    n0 = len(irq.pulses)
    await rx_and_idle([0x50, 0x51, 0x52])
    assert len(irq.pulses) == n0 and await tb.rd(RX_OCC) == 3
    assert await pulses_after(rx_and_idle([0x53])) == 1, "threshold reached"
    assert await tb.rd(RX_OCC) == 4
    t_stop = tb.line_in.sent[-1][1]
    assert 0 < irq.pulses[-1] - t_stop < tb.bit_ps, "threshold pulse at the 4th byte"
    assert await pulses_after(rx_and_idle([0x54, 0x55])) == 0, "threshold already met"
    await tb.read_rx(3)  # 3 left: below
    assert await pulses_after(rx_and_idle([0x56])) == 1, "threshold reached again"
    assert await pulses_after(tb.wr(RX_THR, 8)) == 0, "RX_OCC 4 < 8"
    assert await pulses_after(tb.wr(RX_THR, 2)) == 1, "threshold lowered below RX_OCC"
    assert await pulses_after(tb.wr(RX_THR, 0)) == 0
    assert await pulses_after(rx_and_idle([0x57])) == 0, "threshold off"
    await tb.wr(RX_THR, 3)
    await tb.wr(CTRL, 0)
    assert await pulses_after(tb.wr(RX_THR, 1)) == 0, "threshold pulse while disabled"
    await tb.wr(RX_THR, 0)
    await tb.wr(CTRL, CR_RST_RX)
    # edge-triggered handler: latches each pulse, runs after a random latency
    await tb.wr(IRQ_CFG, 0)
    await tb.wr(CTRL, CR_IE)
    n = 60
    values = [rng.getrandbits(tb.data_bits) for _ in range(n)]
    got: list[int] = []
    pending = Event()
    irq_started = len(irq.pulses)

    async def latch():
        while True:
            await RisingEdge(dut.Interrupt)
            pending.set()

    async def handler():
        while len(got) < n:
            await pending.wait()
            pending.clear()
            await ClockCycles(dut.OPB_Clk, rng.randint(5, 60))
            st = await tb.stat()
            while st & ST_RX_VALID:
                got.append(await tb.rd(RX_FIFO))
                st = await tb.stat()

    latcher = cocotb.start_soon(latch())
    sender = cocotb.start_soon(tb.line_in.send(values, gap_bits=0))
    await tb.within_frames(handler(), n + 10)
    await sender
    latcher.cancel()
    assert got == values
    tb.log.info(
        "interrupt-driven receive: %d bytes, %d interrupts", n, len(irq.pulses) - irq_started
    )
    tb.finish()


@cocotb.test()
async def reset_during_frame(dut) -> None:
    """OPB_Rst in mid-frame. TX: the line returns to 1 at the reset edge, the FIFO is
    emptied, later bytes go out normally. RX: the interrupted frame yields no byte and
    no error (its rest is not taken for a start bit), the next frame after an idle
    frame time is received."""
    tb = TB(dut)
    await tb.reset()
    m = tb.data_mask
    t0 = now_ps()
    await tb.write_burst([0x00, 0x12, 0x34])
    await until_ps(await tb.within_frames(tb.line_out.wait_start(t0), 2))
    await Timer(int(3.5 * tb.bit_ps), "ps")
    assert int(dut.TX.value) == 0, "the first frame's data bits are 0"
    await FallingEdge(dut.OPB_Clk)
    dut.OPB_Rst.value = 1
    await RisingEdge(dut.OPB_Clk)
    await ReadOnly()
    assert int(dut.TX.value) == 1, "TX returns to 1 at the reset edge"
    await ClockCycles(dut.OPB_Clk, 2)
    await FallingEdge(dut.OPB_Clk)
    dut.OPB_Rst.value = 0
    t_reset = now_ps()
    assert await tb.rd(TX_OCC) == 0 and await tb.stat() == ST_TX_EMPTY
    await Timer(3 * tb.frame_ps, "ps")
    assert not [f for f in tb.line_out.frames if f.start_ps > t_reset], "bytes after reset"
    tb.line_out.clear()
    await tb.write_burst([0x56, 0x78])
    await tb.wait_frames_out(2)
    assert [f.data for f in tb.line_out.frames] == [0x56 & m, 0x78 & m]
    assert all(f.stop_ok and f.parity_ok for f in tb.line_out.frames)
    # RX: 0x0F sends 1111 then 0000 after the start bit: a receiver that resynchronised
    # at once would take the 1 -> 0 step for a start bit
    sending = cocotb.start_soon(tb.line_in.send([0x0F & m]))
    await Timer(int(2.5 * tb.bit_ps), "ps")
    await FallingEdge(dut.OPB_Clk)
    dut.OPB_Rst.value = 1
    await ClockCycles(dut.OPB_Clk, 3)
    await FallingEdge(dut.OPB_Clk)
    dut.OPB_Rst.value = 0
    await sending
    await tb.line_in.idle(3)
    assert await tb.rd(RX_OCC) == 0, "a byte from the interrupted frame"
    assert await tb.stat() == ST_TX_EMPTY, "an error from the interrupted frame"
    await tb.line_in.idle(tb.fmt.frame_bits)
    await tb.line_in.send([0x9A & m])
    await tb.line_in.idle(1)
    assert await tb.read_rx(2) == [0x9A & m, 0]
    assert await tb.stat() == ST_TX_EMPTY
    tb.finish()


# ---------------------------------------------------------------- XUartLite driver
async def xuartlite_send_byte(tb: TB, data: int, cpu_cycles: int = 0) -> int:
    """XUartLite_SendByte (xuartlite_l.c): while (XUartLite_IsTransmitFull(base));
    XUartLite_WriteReg(base, XUL_TX_FIFO_OFFSET, data). `cpu_cycles`: processor time
    between two polls (0: the next poll follows back to back). Returns the STAT polls."""
    polls = 0
    while True:
        polls += 1
        if not (await tb.rd(STAT)) & ST_TX_FULL:
            break
        if cpu_cycles:
            await ClockCycles(tb.dut.OPB_Clk, cpu_cycles)
    await tb.wr(TX_FIFO, data & 0xFF)
    return polls


async def xuartlite_recv_byte(tb: TB) -> int:
    """XUartLite_RecvByte: while (XUartLite_IsReceiveEmpty(base));
    return (u8)XUartLite_ReadReg(base, XUL_RX_FIFO_OFFSET)."""
    while not (await tb.rd(STAT)) & ST_RX_VALID:
        pass
    return (await tb.rd(RX_FIFO)) & 0xFF


async def xuartlite_reset_fifos(tb: TB) -> None:
    """XUartLite_ResetFifos (xuartlite.c): keep the interrupt enable from STAT, write
    it to CTRL with both FIFO reset bits."""
    ie = (await tb.rd(STAT)) & ST_IE
    await tb.wr(CTRL, ie | CR_RST_TX | CR_RST_RX)


@cocotb.test()
async def xuartlite_driver(dut) -> None:
    """The register sequences of the Xilinx XUartLite low-level driver work as on UART
    Lite: SendByte of a message longer than the FIFO (blocking on TX full), RecvByte of
    a stream, EnableIntr / DisableIntr / IsIntrEnabled, ResetFifos."""
    tb = TB(dut)
    await tb.reset()
    rng = rng_for(tb)
    mask = tb.data_mask
    await tb.wr(CTRL, CR_IE)  # XUartLite_EnableIntr
    assert await tb.stat() & ST_IE  # XUartLite_IsIntrEnabled
    await tb.wr(CTRL, 0)  # XUartLite_DisableIntr
    assert not await tb.stat() & ST_IE
    await tb.line_in.send([0x21, 0x22])
    await tb.write_burst([0x23] * 3)
    await tb.wr(CTRL, CR_IE)
    await xuartlite_reset_fifos(tb)
    assert await tb.stat() == ST_TX_EMPTY | ST_IE and await tb.rd(RX_OCC) == 0
    await tb.wr(CTRL, 0)
    await Timer(2 * tb.frame_ps, "ps")
    tb.line_out.clear()
    msg = b"NCU: XUartLite_SendByte through the buffered OPB UART\r\n"
    slow_line = tb.frame_cycles > 2000  # the real 115200 setting: a few bytes
    n = min(len(msg), 12 if slow_line else tb.tx_depth + 8)
    msg = msg[:n]

    async def send_all():
        return sum([await xuartlite_send_byte(tb, c) for c in msg])

    polls = await tb.within_frames(send_all(), n + 10)
    await tb.wait_frames_out(n)
    assert bytes(f.data for f in tb.line_out.frames) == bytes(c & mask for c in msg)
    blocked = polls - n
    tb.log.info("SendByte of %d bytes: %d STAT polls while full (FIFO %d)", n, blocked, tb.tx_depth)
    if n > tb.tx_depth + 1:
        assert blocked > 0, "SendByte never saw TX full"
    values = [rng.getrandbits(tb.data_bits) for _ in range(6 if slow_line else 24)]
    sending = cocotb.start_soon(tb.line_in.send(values))

    async def recv_all():
        return [await xuartlite_recv_byte(tb) for _ in values]

    got = await tb.within_frames(recv_all(), len(values) + 10)
    await sending
    assert got == values
    tb.finish()


@cocotb.test()
async def nav_record_stall(dut) -> None:
    """A navigation record per epoch written with XUartLite_SendByte, the epoch scaled
    to the line so that it carries 153.6 frames (as 11,520 bytes/s at 75 Hz): the
    processor stalls (STAT polls while TX full) with a FIFO smaller than the record,
    never with one that holds it. Records the stall per epoch in frame times."""
    from ncu.studies.cores import uart as study

    tb = TB(dut)
    await tb.reset()
    rng = rng_for(tb)
    record = study.NAV_RECORD_BYTES
    epoch_ps = int(study.LINE_FRAMES_PER_EPOCH * tb.frame_ps)
    epochs = 2
    stalls = []
    for _ in range(epochs):
        t0 = now_ps()
        payload = [rng.getrandbits(8) for _ in range(record)]

        async def send_record(payload=payload) -> int:
            return sum([await xuartlite_send_byte(tb, c, cpu_cycles=6) - 1 for c in payload])

        polls = await tb.within_frames(send_record(), record + 4)
        busy_ps = now_ps() - t0
        stalls.append((polls, busy_ps))
        await until_ps(t0 + epoch_ps)
    await tb.wait_frames_out(epochs * record, 4 * epoch_ps / tb.frame_ps)
    assert all(f.stop_ok for f in tb.line_out.frames)
    stall_frames = max(busy for _, busy in stalls) / tb.frame_ps
    tb.log.info(
        "record %d bytes, TX FIFO %d: polls while full per epoch %s, "
        "write time per epoch up to %.2f frame times",
        record,
        tb.tx_depth,
        [p for p, _ in stalls],
        stall_frames,
    )
    if tb.tx_depth >= record:
        assert all(p == 0 for p, _ in stalls), "stalled although the record fits"
    else:
        assert all(p > 0 for p, _ in stalls), "the record does not fit but never stalled"
        assert stall_frames >= record - tb.tx_depth - 2
    tb.finish()


# ---------------------------------------------------------------- figures
@cocotb.test()
async def latency_figures(dut) -> None:
    """Exact cycle counts: OPB acknowledge latency of every register and of the
    XUartLite_SendByte / RecvByte sequences, TX write to start bit, RX stop bit to
    Interrupt, and the sustained TX throughput with the FIFO refilled as it drains
    (goal: within 0.5% of the line limit, baud / frame bits bytes per second)."""
    from ncu.studies import figures

    tb = TB(dut)
    await tb.reset()
    rng = rng_for(tb)
    cfg = f"{tb.clk_freq / 1e6:g} MHz, {tb.baud} baud, {tb.tx_depth}/{tb.rx_depth}"

    def rec(name: str, figure: str, value, unit: str, uart_lite="") -> None:
        figures.record(
            f"uart_{name}",
            {
                "core": CORE,
                "config": cfg,
                "figure": figure,
                "value": value,
                "unit": unit,
                "uart_lite": uart_lite,
            },
        )

    # OPB latency, every register, reads and writes
    tb.mon.clear()
    for off in (RX_FIFO, STAT, RX_OCC, TX_OCC, RX_THR, IRQ_CFG, INFO, LINE, 0x28):
        await tb.rd(off)
    for off, v in ((RX_THR, 0), (IRQ_CFG, 0), (CTRL, 0), (0x28, 0)):
        await tb.wr(off, v)
    lat = {t.latency for t in tb.mon.acknowledged()}
    assert lat == {1}, lat

    def span(ts) -> float:
        """Bus cycles from the first select to the last acknowledge, inclusive."""
        return tb.cycles(int(ts[-1].ack_ns * 1000) - int(ts[0].start_ns * 1000)) + 1

    k = len(tb.opb.completed)
    await tb.within_frames(xuartlite_send_byte(tb, 0x55), 1)
    send_span = span(tb.opb.completed[k:])
    await tb.wait_frames_out(1)
    await tb.line_in.send([0x66])
    await tb.line_in.idle(1)
    k = len(tb.opb.completed)
    assert await tb.within_frames(xuartlite_recv_byte(tb), 1) == 0x66
    recv_span = span(tb.opb.completed[k:])
    tb.log.info("SendByte %g bus cycles, RecvByte %g", send_span, recv_span)
    assert send_span == 4 and recv_span == 4
    rec(
        "opb_read",
        "OPB read: select to Sl_xferAck (cycles after the first)",
        1,
        "cycles",
        "3 (opb_uartlite_core: uart_CS_1, uart_CS_2, xfer_Ack)",
    )
    rec("opb_write", "OPB write: select to Sl_xferAck", 1, "cycles", "3")
    rec("opb_transfer", "OPB transfer length (back to back)", 2, "cycles", "4")
    rec(
        "send_byte",
        "XUartLite_SendByte, FIFO not full (STAT read + TX write)",
        send_span,
        "bus cycles",
        "8",
    )
    rec(
        "recv_byte",
        "XUartLite_RecvByte, data present (STAT read + RX read)",
        recv_span,
        "bus cycles",
        "8",
    )
    # TX write to start bit
    delays = []
    for _ in range(6):
        await Timer(rng.randint(1, 500) * tb.period_ps, "ps")
        t = tb.opb.submit(tb.base + TX_FIFO, rnw=False, data=rng.getrandbits(8))
        await t.done.wait()
        start = await tb.within_frames(tb.line_out.wait_start(int(t.start_ns * 1000)), 2)
        # from the edge that stores the byte (the start of the acknowledge clock)
        delays.append(tb.cycles(start - int(t.ack_ns * 1000) + tb.period_ps // 2))
        await tb.wait_frames_out(len(tb.line_out.frames))
    tick = tb.clk_freq / (16 * tb.baud)
    tb.log.info("TX write (storing edge) to start bit: %s clocks", delays)
    assert all(0 < d <= tick + 3 for d in delays), delays
    rec(
        "tx_start",
        "TX write (edge that stores the byte) to start-bit edge",
        f"{min(delays):g}..{max(delays):g}",
        "cycles",
    )
    # RX stop bit to interrupt
    await tb.wr(CTRL, CR_IE)
    rx_lat = []
    for v in (0x0F, 0xF0, 0xA5):
        tb.irq.clear()
        await tb.line_in.send([v])
        await tb.line_in.idle(1)
        assert len(tb.irq.pulses) == 1
        rx_lat.append(tb.cycles(tb.irq.pulses[0] - tb.line_in.sent[-1][1]))
        assert await tb.rd(RX_FIFO) == v
    # vote at sample 9 of the stop bit; sample 0 is the first tick after the start edge
    # has passed the synchroniser (2 clocks + up to one tick); then the FIFO write,
    # head register and interrupt register: 3 clocks; +-1 clock of tick jitter
    tb.log.info("RX stop-bit start to Interrupt: %s clocks (9 ticks = %g)", rx_lat, 9 * tick)
    assert all(9 * tick + 4 <= d <= 10 * tick + 6 for d in rx_lat), rx_lat
    rec(
        "rx_irq",
        "RX stop-bit start to Interrupt pulse (vote at sample 9)",
        f"{min(rx_lat):g}..{max(rx_lat):g}",
        "cycles",
    )
    await tb.wr(CTRL, 0)
    # sustained TX throughput
    n = int(os.environ.get("UART_THROUGHPUT_BYTES", "300"))
    tb.line_out.clear()
    values = [rng.getrandbits(tb.data_bits) for _ in range(n)]
    chunk = max(1, tb.tx_depth // 4)

    async def writer():
        i = 0
        while i < n:
            occ = await tb.rd(TX_OCC)
            if occ <= chunk:
                k = min(tb.tx_depth - occ, n - i)
                await tb.write_burst(values[i : i + k])
                i += k
            await Timer(chunk // 2 * tb.frame_ps, "ps")

    await tb.within_frames(writer(), n + 10)
    await tb.wait_frames_out(n)
    frames = tb.line_out.frames
    assert [f.data for f in frames] == values and all(f.stop_ok for f in frames)
    span_s = (frames[-1].start_ps - frames[0].start_ps) / 1e12
    rate = (n - 1) / span_s
    limit = tb.baud / tb.fmt.frame_bits
    gaps = [tb.cycles(b.start_ps - a.start_ps) for a, b in zip(frames, frames[1:], strict=False)]
    tb.log.info(
        "TX throughput: %d frames, %.3f bytes/s, line limit %.3f (%+.4f%%), "
        "frame gaps %g..%g clocks",
        n,
        rate,
        limit,
        100 * (rate / limit - 1),
        min(gaps),
        max(gaps),
    )
    assert abs(rate / limit - 1) <= 0.005, "goal: within 0.5% of the line limit"
    # uart_baud_gen's mean rate is exact: only the +-1 clock of the last tick remains
    assert abs(rate / limit - 1) <= 2 / (tb.frame_cycles * (n - 1)), "rate not exact"
    assert max(gaps) <= tb.frame_cycles + 1, "idle time between frames"
    rec(
        "tx_throughput",
        f"sustained TX throughput, {n} bytes, FIFO refilled at 1/4",
        round(rate, 3),
        "bytes/s",
        "11574 (27-clock divider, +0.47%)",
    )
    rec(
        "tx_throughput_error",
        "TX throughput vs line limit",
        round(100 * (rate / limit - 1), 4),
        "%",
        "+0.47",
    )
    tb.finish()


# ============================================================================ pytest
FAST = {"C_CLK_FREQ": 50_000_000, "C_BAUDRATE": 781_250}  # 4 clocks per 16x sample
BASE = {"C_BASEADDR": 0x4060_0000, "C_HIGHADDR": 0x4060_FFFF}
CONFIGS = {
    "lite16": {**BASE, **FAST, "C_TX_FIFO_DEPTH": 16, "C_RX_FIFO_DEPTH": 16},
    # 7O1, the smallest range, a fractional divider: 50e6 / (16 * 720000) = 4.34
    "deep256": {
        "C_BASEADDR": 0x7E40_0040,
        "C_HIGHADDR": 0x7E40_007F,
        "C_CLK_FREQ": 50_000_000,
        "C_BAUDRATE": 720_000,
        "C_DATA_BITS": 7,
        "C_USE_PARITY": 1,
        "C_ODD_PARITY": 1,
        "C_TX_FIFO_DEPTH": 256,
        "C_RX_FIFO_DEPTH": 256,
    },
    "deep4096": {
        **BASE,
        **FAST,
        "C_DATA_BITS": 5,
        "C_USE_PARITY": 1,
        "C_ODD_PARITY": 0,
        "C_TX_FIFO_DEPTH": 4096,
        "C_RX_FIFO_DEPTH": 4096,
    },
    "real115200": {
        **BASE,
        "C_CLK_FREQ": 50_000_000,
        "C_BAUDRATE": 115_200,
        "C_TX_FIFO_DEPTH": 256,
        "C_RX_FIFO_DEPTH": 256,
    },
}
FUNCTIONAL = [
    "reset_values",
    "address_decode",
    "byte_lanes",
    "tx_stream",
    "rx_stream",
    "full_duplex",
    "fifo_boundaries",
    "line_errors",
    "error_flags_not_lost",
    "ctrl_register",
    "interrupts",
    "reset_during_frame",
    "xuartlite_driver",
    "nav_record_stall",
]
TESTS = {
    "lite16": FUNCTIONAL,
    "deep256": FUNCTIONAL,
    "deep4096": [
        "reset_values",
        "address_decode",
        "tx_stream",
        "rx_stream",
        "fifo_boundaries",
        "line_errors",
    ],
    "real115200": ["reset_values", "xuartlite_driver"],
}


def _run(cfg: str, tests: list[str]) -> None:
    harness.run(core=CORE, module="test_uart", parameters=CONFIGS[cfg], testcase=tests)


@pytest.mark.parametrize("cfg", list(TESTS), ids=list(TESTS))
def test_uart(cfg: str) -> None:
    _run(cfg, TESTS[cfg])


@pytest.mark.latency
def test_uart_latency() -> None:
    _run("real115200", ["latency_figures"])
