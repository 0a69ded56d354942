"""hdl/axi/axi_uart_buffered.v: the AXI4-Lite face of the buffered UART.

Driven by cocotbext-axi's AxiLiteMaster with random idle on the AW / W / AR channels
and back-pressure on B / R; the serial line is cocotbext-uart's source and sink. The
register semantics are those of the shared block (uart_regs), tested in depth through
the OPB face by sim/test_uart.py; here the AXI side: the reset values over AXI, the
responses of AXI UART Lite (SLVERR for a read of the empty RX FIFO and for a write to
the full TX FIFO, OKAY otherwise), the decode of offsets beyond the map, the VALID/READY
rules of the B and R channels, and full-duplex traffic with the XUartLite polling
sequences checked by in-order scoreboards (which fail when they checked nothing).
"""

from __future__ import annotations

import itertools
import random

import cocotb
import pytest
from cocotb.clock import Clock
from cocotb.triggers import ClockCycles, FallingEdge, RisingEdge, Timer, with_timeout
from cocotbext.axi import AxiLiteBus, AxiLiteMaster, AxiResp  # type: ignore[import-untyped]
from cocotbext.uart import UartSink, UartSource  # type: ignore[import-untyped]

import harness
from bfm.bench import pauses
from bfm.handshake import HandshakeChecker
from bfm.scoreboard import Scoreboard

CORE = "axi_uart_buffered"
PERIOD_NS = 20

# register offsets and bits (the shared map: sim/test_uart.py, docs/uart_regs.md)
RX_FIFO, TX_FIFO, STAT, CTRL = 0x00, 0x04, 0x08, 0x0C
RX_OCC, TX_OCC, RX_THR, IRQ_CFG, INFO, LINE = 0x10, 0x14, 0x18, 0x1C, 0x20, 0x24
ST_RX_VALID, ST_TX_EMPTY, ST_TX_FULL, ST_IE = 0x01, 0x04, 0x08, 0x10
CR_RST_TX, CR_RST_RX, CR_IE = 0x01, 0x02, 0x10
LN_TX_DROP, LN_RX_LINE = 0x02, 0x10


class TB:
    def __init__(self, dut) -> None:
        self.dut = dut
        self.log = dut._log
        p = harness.param
        self.clk_freq = p("C_S_AXI_ACLK_FREQ_HZ")
        self.baud = p("C_BAUDRATE")
        self.tx_depth = p("C_TX_FIFO_DEPTH")
        self.rx_depth = p("C_RX_FIFO_DEPTH")
        self.addr_width = p("C_S_AXI_ADDR_WIDTH", 6)
        assert len(dut.s_axi_awaddr) == self.addr_width == len(dut.s_axi_araddr)
        assert len(dut.s_axi_wdata) == 32 and len(dut.s_axi_rdata) == 32
        self.frame_ns = 10 * 1e9 / self.baud
        dut.s_axi_aresetn.value = 0
        dut.rx.value = 1
        Clock(dut.s_axi_aclk, PERIOD_NS, unit="ns").start(start_high=False)
        self.axil = AxiLiteMaster(
            AxiLiteBus.from_prefix(dut, "s_axi"),
            dut.s_axi_aclk,
            dut.s_axi_aresetn,
            reset_active_level=False,
        )
        self.uart_in = UartSource(dut.rx, baud=self.baud, bits=8)
        self.uart_out = UartSink(dut.tx, baud=self.baud, bits=8)
        rst = dict(reset=dut.s_axi_aresetn, reset_active_level=False, log=self.log)
        self.b_check = HandshakeChecker(
            "B", dut.s_axi_aclk, dut.s_axi_bvalid, dut.s_axi_bready, [dut.s_axi_bresp], **rst
        )
        self.r_check = HandshakeChecker(
            "R",
            dut.s_axi_aclk,
            dut.s_axi_rvalid,
            dut.s_axi_rready,
            [dut.s_axi_rdata, dut.s_axi_rresp],
            **rst,
        )
        self.irq_pulses = 0
        cocotb.start_soon(self._count_irq())

    async def _count_irq(self) -> None:
        while True:
            await RisingEdge(self.dut.interrupt)
            self.irq_pulses += 1

    def set_idle_generator(self, make) -> None:
        """Random idle on the master's request channels (AW, W, AR)."""
        if make is None:
            return
        self.axil.write_if.aw_channel.set_pause_generator(make(1))
        self.axil.write_if.w_channel.set_pause_generator(make(2))
        self.axil.read_if.ar_channel.set_pause_generator(make(3))

    def set_backpressure_generator(self, make) -> None:
        """Back-pressure on the response channels (B, R)."""
        if make is None:
            return
        self.axil.write_if.b_channel.set_pause_generator(make(4))
        self.axil.read_if.r_channel.set_pause_generator(make(5))

    async def reset(self) -> None:
        await FallingEdge(self.dut.s_axi_aclk)
        self.dut.s_axi_aresetn.value = 0
        await ClockCycles(self.dut.s_axi_aclk, 3)
        await FallingEdge(self.dut.s_axi_aclk)
        self.dut.s_axi_aresetn.value = 1
        # uart_rx arms after one idle frame time
        await Timer(int(self.frame_ns * 1.2), "ns")

    async def rd(self, off: int, resp: AxiResp = AxiResp.OKAY) -> int:
        r = await self.axil.read(off, 4)
        assert r.resp == resp, f"read 0x{off:02x}: {r.resp!r}, expected {resp!r}"
        return int.from_bytes(r.data, "little")

    async def wr(self, off: int, value: int, resp: AxiResp = AxiResp.OKAY) -> None:
        w = await self.axil.write(off, value.to_bytes(4, "little"))
        assert w.resp == resp, f"write 0x{off:02x}: {w.resp!r}, expected {resp!r}"

    async def within(self, awaitable, frames: float):
        return await with_timeout(awaitable, int(frames * self.frame_ns) + 20000, "ns")

    def finish(self) -> None:
        self.b_check.assert_clean()
        self.r_check.assert_clean()


def info_word(tb: TB) -> int:
    return (
        0x01 << 24 | 8 << 8 | (tb.rx_depth.bit_length() - 1) << 4 | (tb.tx_depth.bit_length() - 1)
    )


@cocotb.test()
async def registers(dut) -> None:
    """Reset values over AXI (OKAY), SLVERR for the empty RX FIFO read (data 0),
    read-back of RX_THR / IRQ_CFG with WSTRB, offsets past the register map and past
    the 64-byte map, SLVERR for a write to the full TX FIFO (byte dropped, LINE
    TX_DROP), and the interrupt pulse of a received byte."""
    tb = TB(dut)
    await tb.reset()
    assert await tb.rd(STAT) == ST_TX_EMPTY
    assert await tb.rd(RX_FIFO, AxiResp.SLVERR) == 0
    for off, exp in (
        (RX_OCC, 0),
        (TX_OCC, 0),
        (RX_THR, 0),
        (IRQ_CFG, 0),
        (INFO, info_word(tb)),
        (LINE, LN_RX_LINE),
        (TX_FIFO, 0),
        (CTRL, 0),
        (0x28, 0),
        (0x3C, 0),
    ):
        got = await tb.rd(off)
        assert got == exp, f"0x{off:02x} = 0x{got:08x} after reset, expected 0x{exp:08x}"
    await tb.wr(RX_THR, 0xFFFF_1234)
    assert await tb.rd(RX_THR) == 0x1234
    w = await tb.axil.write(RX_THR + 1, b"\x56")  # WSTRB = 0b0010
    assert w.resp == AxiResp.OKAY
    assert await tb.rd(RX_THR) == 0x5634
    await tb.wr(IRQ_CFG, 0xFFFF_FFFF)
    assert await tb.rd(IRQ_CFG) == 0x3
    await tb.wr(0x28, 0xFFFF_FFFF)  # past the registers: ignored
    if tb.addr_width > 6:  # past the map: no aliasing
        await tb.wr(0x40 + RX_THR, 0x0000_0077)
        await tb.wr(0x40 + CTRL, CR_IE)
        assert await tb.rd(0x40 + INFO) == 0
        assert await tb.rd(0x40 + RX_FIFO) == 0  # not an RX read: OKAY
    assert await tb.rd(RX_THR) == 0x5634
    await tb.wr(RX_THR, 0)
    await tb.wr(IRQ_CFG, 0)
    assert await tb.rd(STAT) == ST_TX_EMPTY  # CTRL untouched

    # the full TX FIFO: one byte goes to the shifter, depth bytes fit, the next is dropped
    n = tb.tx_depth + 3
    values = [random.Random(cocotb.RANDOM_SEED).getrandbits(8) for _ in range(n)]
    resps = [(await tb.axil.write(TX_FIFO, bytes([v, 0, 0, 0]))).resp for v in values]
    okay = [v for v, r in zip(values, resps, strict=True) if r == AxiResp.OKAY]
    tb.log.info("TX burst of %d: %s", n, "".join("." if r == AxiResp.OKAY else "E" for r in resps))
    assert resps[: tb.tx_depth + 1] == [AxiResp.OKAY] * (tb.tx_depth + 1)
    assert resps[tb.tx_depth + 1 :] == [AxiResp.SLVERR] * 2
    assert await tb.rd(STAT) & ST_TX_FULL
    assert await tb.rd(LINE) & LN_TX_DROP
    assert not await tb.rd(LINE) & LN_TX_DROP  # cleared by the read
    sb = Scoreboard("tx line", tb.log)
    sb.expect_many(okay)

    async def line_out() -> None:
        for _ in okay:
            sb.check((await tb.uart_out.read(1))[0])

    await tb.within(line_out(), len(okay) + 2)
    await Timer(int(2 * tb.frame_ns), "ns")
    assert tb.uart_out.count() == 0, "bytes beyond the accepted ones on the line"
    sb.assert_done()

    # CTRL: interrupt enable, a received byte gives one pulse; FIFO resets
    await tb.wr(CTRL, CR_IE)
    assert await tb.rd(STAT) & ST_IE
    pulses = tb.irq_pulses
    await tb.uart_in.write(b"\xa5")
    await tb.uart_in.wait()
    await Timer(int(tb.frame_ns / 2), "ns")
    assert tb.irq_pulses == pulses + 1
    assert await tb.rd(RX_OCC) == 1
    await tb.wr(CTRL, CR_RST_RX | CR_RST_TX)
    assert await tb.rd(STAT) == ST_TX_EMPTY and await tb.rd(RX_OCC) == 0
    await ClockCycles(dut.s_axi_aclk, 4)
    tb.finish()


@cocotb.test()
@cocotb.parametrize(traffic=[("none", "none"), ("random", "random")])
async def full_duplex(dut, traffic: tuple[str, str]) -> None:
    """XUartLite_SendByte of a message longer than the TX FIFO while XUartLite_RecvByte
    reads a stream arriving on RX, reads and writes interleaved on the bus, under
    random idle / back-pressure: both directions scoreboarded byte by byte."""
    tb = TB(dut)
    gens = {"none": None, "random": lambda k: pauses["random30"](cocotb.RANDOM_SEED + k)}
    tb.set_idle_generator(gens[traffic[0]])
    tb.set_backpressure_generator(gens[traffic[1]])
    await tb.reset()
    rng = random.Random(cocotb.RANDOM_SEED)
    tx_bytes = bytes(rng.getrandbits(8) for _ in range(tb.tx_depth + 6))
    rx_bytes = bytes(rng.getrandbits(8) for _ in range(tb.rx_depth + 3))
    sb_tx = Scoreboard("tx line", tb.log)
    sb_rx = Scoreboard("rx reads", tb.log)
    sb_tx.expect_many(tx_bytes)
    sb_rx.expect_many(rx_bytes)
    polls = itertools.count()

    async def sender() -> None:  # XUartLite_SendByte
        for b in tx_bytes:
            while await tb.rd(STAT) & ST_TX_FULL:
                next(polls)
            await tb.wr(TX_FIFO, b)

    async def receiver() -> None:  # XUartLite_RecvByte
        for _ in rx_bytes:
            while not await tb.rd(STAT) & ST_RX_VALID:
                pass
            sb_rx.check(await tb.rd(RX_FIFO) & 0xFF)

    async def line_out() -> None:
        for _ in tx_bytes:
            sb_tx.check((await tb.uart_out.read(1))[0])

    await tb.uart_in.write(rx_bytes)
    tasks = [cocotb.start_soon(c()) for c in (sender, receiver, line_out)]
    frames = len(tx_bytes) + len(rx_bytes)
    for t in tasks:
        await tb.within(t, frames)
    await Timer(int(2 * tb.frame_ns), "ns")
    tb.log.info(
        "TX-full polls: %d; B stalls %d, R stalls %d",
        next(polls),
        tb.b_check.stalls,
        tb.r_check.stalls,
    )
    assert tb.uart_out.count() == 0
    sb_tx.assert_done()
    sb_rx.assert_done()
    assert not await tb.rd(STAT) & ST_RX_VALID
    if traffic[1] == "random":
        assert tb.b_check.stalls > 0 and tb.r_check.stalls > 0, "no back-pressure seen"
    tb.finish()


@cocotb.test()
async def rdl_map(dut) -> None:
    """The RTL against the register description hdl/uart/uart_regs.rdl (run with the
    default parameters, which the description's reset values assume): every register
    at its address reads its description's reset value after reset (write-only ones
    read 0; the empty RX FIFO with SLVERR), the read/write fields take ones and zeros,
    and nothing between the registers and the end of the map answers."""
    from ncu import regmap

    tb = TB(dut)
    await tb.reset()
    regs = regmap.load()
    assert regs, "no registers in the description"
    checked = 0
    for r in regs:
        resp = AxiResp.SLVERR if r.name == "RX_FIFO" else AxiResp.OKAY
        got = await tb.rd(r.offset, resp)
        exp = r.reset_read()
        assert got == exp, f"{r.name} @0x{r.offset:02x}: 0x{got:08x}, description 0x{exp:08x}"
        checked += 1
    for r in regs:
        if r.rw_mask():
            await tb.wr(r.offset, 0xFFFF_FFFF)
            assert await tb.rd(r.offset) == r.rw_mask(), r.name
            await tb.wr(r.offset, 0)
            assert await tb.rd(r.offset) == 0, r.name
            checked += 1
    used = {r.offset for r in regs}
    for off in range(0, 0x40, 4):
        if off not in used:
            await tb.wr(off, 0xFFFF_FFFF)
            assert await tb.rd(off) == 0, f"0x{off:02x} is not in the description"
    for r in regs:  # the holes changed nothing
        if r.readable and r.name != "RX_FIFO":
            assert await tb.rd(r.offset) == r.reset_read(), r.name
    tb.log.info("%d register checks against %s", checked, regmap.UART_RDL)
    assert checked >= len(regs)
    tb.finish()


# ============================================================================ pytest
FAST = {"C_S_AXI_ACLK_FREQ_HZ": 50_000_000, "C_BAUDRATE": 781_250}  # 64 clocks per bit
CONFIGS = {
    "lite16": {**FAST, "C_TX_FIFO_DEPTH": 16, "C_RX_FIFO_DEPTH": 16},
    "deep32_aw8": {**FAST, "C_TX_FIFO_DEPTH": 32, "C_RX_FIFO_DEPTH": 32, "C_S_AXI_ADDR_WIDTH": 8},
}


@pytest.mark.parametrize("cfg", list(CONFIGS), ids=list(CONFIGS))
def test_axi_uart(cfg: str) -> None:
    tests = ["registers", "full_duplex"] if cfg == "lite16" else ["registers"]
    harness.run(core=CORE, module="test_axi_uart", parameters=CONFIGS[cfg], testcase=tests)


def test_axi_uart_rdl() -> None:
    """The RTL at its default parameters against the SystemRDL description."""
    harness.run(
        core=CORE,
        module="test_axi_uart",
        parameters={**FAST, "C_TX_FIFO_DEPTH": 256, "C_RX_FIFO_DEPTH": 256},
        testcase="rdl_map",
    )
