"""hdl/fsl_if.v against a cycle-accurate model of Xilinx fsl_v20 (synchronous mode).

Every cycle a monitor compares all outputs (flags, head word, FSL_Rst, overflow) with the
model, and an in-order scoreboard checks that every accepted word and its control bit
arrive exactly once. Depths {1, 2, 16, 17, 1024} (plus block RAM forced at 16 and the
first automatic block-RAM depth, 33) under crossed idle / back-pressure patterns;
directed tests for reset and power-on reset timing, writes while full, reads while
empty, reset in mid-stream, and exact unstalled throughput.
"""

from __future__ import annotations

import random
from collections import deque

import cocotb
import pytest
from cocotb.triggers import ClockCycles, FallingEdge, ReadOnly, RisingEdge
from cocotb.utils import get_sim_time

import harness
from bfm.bench import Bench, pauses
from bfm.fsl import POR_CYCLES, FslSink, FslSource
from bfm.scoreboard import Scoreboard

PERIOD_NS = 10


# ============================================================================ model
class FslV20Model:
    """fsl_v20 sync-mode link, one step per rising edge, from the inputs and the
    outputs seen in the cycle before the edge."""

    def __init__(self, depth: int, power_on: bool) -> None:
        self.depth = depth
        self.words: deque[tuple[int, int]] = deque()
        self.full = False
        self.exists = False
        self.overflow = False
        self.rst = True
        # power-on counter before the next edge; a model started at configuration
        # begins after the first edge (counter 15 -> 14), else the power-on reset is over
        self.por = POR_CYCLES - 2 if power_on else 0

    def step(self, sys_rst: bool, write: bool, data: int, control: int, read: bool) -> None:
        rst_before = self.rst
        self.rst = sys_rst or self.por != 0
        self.por = max(0, self.por - 1)
        if rst_before:
            self.words.clear()
            self.full = self.exists = self.overflow = False
            return
        if write and self.full:
            self.overflow = True
        do_read = read and self.exists
        do_write = write and not self.full
        if do_read:
            self.words.popleft()
        if do_write:
            self.words.append((data, control))
        self.full = len(self.words) == self.depth
        self.exists = len(self.words) > 0


class TB(Bench):
    def __init__(self, dut) -> None:
        super().__init__(dut, dut.FSL_Clk, PERIOD_NS * 1000, start_clock=False)
        self.depth = harness.param("C_FSL_DEPTH")
        assert len(dut.FSL_M_Data) == harness.param("C_FSL_DWIDTH", 32)
        dut.SYS_Rst.value = 0
        dut.FSL_M_Clk.value = 0
        dut.FSL_S_Clk.value = 0
        self.source = FslSource.from_prefix(dut, "FSL_M_", dut.FSL_Clk)
        self.sink = FslSink.from_prefix(dut, "FSL_S_", dut.FSL_Clk)
        # cocotb runs all tests in one simulation: only the first one starts at
        # configuration; later ones synchronise the model at their first reset
        self.model = FslV20Model(self.depth, power_on=get_sim_time(unit="step") == 0)
        self.synced = self.model.por > 0
        self.cycles_checked = 0
        self.full_cycles = 0
        self.mismatches = 0
        # monitor first, so it sees cycle 0; the clock starts low (first edge at T/2)
        cocotb.start_soon(self._monitor())
        self.clock.start(start_high=False)

    def set_idle_generator(self, gen) -> None:
        self.source.set_pause_generator(gen)

    def set_backpressure_generator(self, gen) -> None:
        self.sink.set_pause_generator(gen)

    async def reset(self, cycles: int = 2) -> None:
        """SYS_Rst for `cycles` edges, then wait until FSL_Rst is released."""
        await FallingEdge(self.dut.FSL_Clk)
        self.dut.SYS_Rst.value = 1
        await ClockCycles(self.dut.FSL_Clk, cycles)
        await FallingEdge(self.dut.FSL_Clk)
        self.dut.SYS_Rst.value = 0
        for _ in range(POR_CYCLES + 4):  # a power-on reset may still run
            if not int(self.dut.FSL_Rst.value):
                break
            await FallingEdge(self.dut.FSL_Clk)
        assert not int(self.dut.FSL_Rst.value), "FSL_Rst stuck after SYS_Rst"
        self.sink.clear()  # whatever a previous test left in the link is gone

    def _compare(self, name: str, got: int, exp: int) -> None:
        if got != exp:
            self.mismatches += 1
            if self.mismatches <= 20:
                self.log.error(
                    "cycle %d: %s = %d, fsl_v20 model says %d", self.cycles_checked, name, got, exp
                )

    async def _monitor(self) -> None:
        """Each cycle (settled values, mid-cycle): compare outputs with the model, then
        step the model with this cycle's inputs."""
        d, m = self.dut, self.model
        await RisingEdge(d.FSL_Clk)  # registers are X before the first edge
        while True:
            await FallingEdge(d.FSL_Clk)
            await ReadOnly()
            if not self.synced:
                if not int(d.FSL_Rst.value):
                    continue
                # FSL_Rst just rose: the link clears at the next edge, from where the
                # model's initial (reset) state holds
                self.synced = True
                m.step(
                    sys_rst=bool(int(d.SYS_Rst.value)), write=False, data=0, control=0, read=False
                )
                continue
            self._compare("FSL_Rst", int(d.FSL_Rst.value), int(m.rst))
            self._compare("FSL_M_Full", int(d.FSL_M_Full.value), int(m.full or m.rst))
            self._compare("FSL_Full", int(d.FSL_Full.value), int(m.full))
            self._compare("FSL_S_Exists", int(d.FSL_S_Exists.value), int(m.exists))
            self._compare("FSL_Has_Data", int(d.FSL_Has_Data.value), int(m.exists))
            self._compare("FSL_Overflow", int(d.FSL_Overflow.value), int(m.overflow))
            if m.exists:
                data, control = m.words[0]
                self._compare("FSL_S_Data", int(d.FSL_S_Data.value), data)
                self._compare("FSL_S_Control", int(d.FSL_S_Control.value), control)
                self._compare("FSL_Control_IRQ", int(d.FSL_Control_IRQ.value), control)
            else:
                self._compare("FSL_Control_IRQ", int(d.FSL_Control_IRQ.value), 0)
            self.cycles_checked += 1
            self.full_cycles += int(m.full)
            write = bool(int(d.FSL_M_Write.value))
            m.step(
                sys_rst=bool(int(d.SYS_Rst.value)),
                write=write,
                data=int(d.FSL_M_Data.value) if write else 0,
                control=int(d.FSL_M_Control.value) if write else 0,
                read=bool(int(d.FSL_S_Read.value)),
            )

    def assert_model_clean(self) -> None:
        self.log.info(
            "fsl_v20 model: %d cycles checked, %d mismatches", self.cycles_checked, self.mismatches
        )
        assert self.mismatches == 0, f"{self.mismatches} cycle mismatches against fsl_v20"
        assert self.cycles_checked > 0


def random_words(rng: random.Random, n: int) -> list[tuple[int, int]]:
    return [(rng.getrandbits(32), int(rng.random() < 0.25)) for _ in range(n)]


# ============================================================================ tests
@cocotb.test()
async def power_on_reset(dut) -> None:
    """At configuration FSL_Rst (and so FSL_M_Full) is high for 16 cycles without
    SYS_Rst, as fsl_v20's SRL16: it falls at the 16th rising edge. Must be the first
    test of the run (time 0)."""
    assert get_sim_time(unit="step") == 0, "power_on_reset must run first"
    tb = TB(dut)
    edges = 0
    while edges < 100:
        await RisingEdge(dut.FSL_Clk)
        edges += 1
        await ReadOnly()
        if not int(dut.FSL_Rst.value):
            break
        assert int(dut.FSL_M_Full.value) == 1 and int(dut.FSL_S_Exists.value) == 0
    assert edges == POR_CYCLES, f"FSL_Rst fell at rising edge {edges}"
    await ClockCycles(dut.FSL_Clk, 4)
    assert int(dut.FSL_M_Full.value) == 0
    tb.assert_model_clean()


@cocotb.test()
@cocotb.parametrize(
    idle=["none", "random30", "bursty"], backpressure=["none", "every4", "random70", "bursty"]
)
async def stream(dut, idle: str, backpressure: str) -> None:
    """Random words under idle/back-pressure: exactly once, in order, cycle-exact flags."""
    tb = TB(dut)
    rng = random.Random(cocotb.RANDOM_SEED)
    tb.set_idle_generator(pauses[idle](rng.getrandbits(32)))
    tb.set_backpressure_generator(pauses[backpressure](rng.getrandbits(32)))
    await tb.reset()
    sb = Scoreboard("fsl", dut._log)
    tb.source.add_callback(lambda w: sb.expect(w.key()))
    tb.sink.add_callback(sb.check)
    n = max(300, 2 * tb.depth + 100)
    await tb.within(tb.source.send(random_words(rng, n)), 30 * n)
    await tb.within(sb.wait_done(), 30 * n)
    await ClockCycles(dut.FSL_Clk, 3)
    sb.assert_done()
    assert sb.checked == n
    tb.assert_model_clean()
    if backpressure == "random70" and idle != "bursty":
        assert tb.full_cycles > 0, "the link never became full: back-pressure not exercised"


@cocotb.test()
async def flag_timing(dut) -> None:
    """Directed fsl_v20 timing: write->exists in one cycle, full at depth, full
    released one cycle after a read, M_Full during SYS_Rst."""
    tb = TB(dut)
    d, depth = dut, tb.depth
    await tb.reset()
    tb.sink.enabled = False
    # one word: exists exactly one cycle after the accepting edge
    tb.source.send_nowait([(0xA5A5A5A5, 1)])
    await RisingEdge(d.FSL_Clk)  # edge where write is seen (driven at falling edge)
    await ReadOnly()
    assert int(d.FSL_S_Exists.value) == 1 and int(d.FSL_S_Data.value) == 0xA5A5A5A5
    assert int(d.FSL_Control_IRQ.value) == 1
    # fill to depth: FSL_M_Full rises at the edge that stores word `depth`
    tb.source.send_nowait([(i, 0) for i in range(1, depth)])
    await tb.within(tb.source.wait_idle(), 4 * depth + 10)
    await FallingEdge(d.FSL_Clk)
    assert int(d.FSL_M_Full.value) == 1 and int(d.FSL_Full.value) == 1
    assert tb.source.count == depth
    # one read: full falls at that edge, so one more write fits
    await FallingEdge(d.FSL_Clk)
    d.FSL_S_Read.value = 1
    await RisingEdge(d.FSL_Clk)
    await FallingEdge(d.FSL_Clk)
    d.FSL_S_Read.value = 0
    assert int(d.FSL_M_Full.value) == 0
    # SYS_Rst: M_Full follows FSL_Rst one edge after SYS_Rst, the link empties
    d.SYS_Rst.value = 1
    await RisingEdge(d.FSL_Clk)
    await ReadOnly()
    assert int(d.FSL_Rst.value) == 1 and int(d.FSL_M_Full.value) == 1
    await RisingEdge(d.FSL_Clk)
    await ReadOnly()
    assert int(d.FSL_S_Exists.value) == 0 and int(d.FSL_Full.value) == 0
    assert int(d.FSL_M_Full.value) == 1, "M_Full must stay high during reset"
    await FallingEdge(d.FSL_Clk)
    d.SYS_Rst.value = 0
    await ClockCycles(d.FSL_Clk, 2)
    await ReadOnly()
    assert int(d.FSL_Rst.value) == 0 and int(d.FSL_M_Full.value) == 0
    tb.assert_model_clean()


@cocotb.test()
async def write_while_full(dut) -> None:
    """A master that ignores full: the words written while full are dropped (not
    delivered), FSL_Overflow is set and stays set until reset. A read while empty is
    ignored."""
    tb = TB(dut)
    d = dut
    await tb.reset()
    faulty = tb.source
    faulty.honour_full = False
    tb.sink.enabled = False
    rng = random.Random(cocotb.RANDOM_SEED)
    words = random_words(rng, tb.depth + 5)
    await tb.within(faulty.send(words), 4 * len(words))
    await ClockCycles(d.FSL_Clk, 2)
    assert len(faulty.dropped) >= 5, f"only {len(faulty.dropped)} writes were made while full"
    assert int(d.FSL_Overflow.value) == 1
    sb = Scoreboard("fsl", dut._log)
    sb.expect_many(w.key() for w in faulty.sent)
    tb.sink.add_callback(sb.check)
    tb.sink.enabled = True
    await tb.within(sb.wait_done(), 4 * len(words))
    await ClockCycles(d.FSL_Clk, 3)
    sb.assert_done()
    assert int(d.FSL_Overflow.value) == 1, "overflow must be sticky"
    # reads while empty: nothing moves
    tb.sink.enabled = False
    await FallingEdge(d.FSL_Clk)
    d.FSL_S_Read.value = 1
    await ClockCycles(d.FSL_Clk, 4)
    await ReadOnly()
    assert int(d.FSL_S_Exists.value) == 0
    await FallingEdge(d.FSL_Clk)
    d.FSL_S_Read.value = 0
    assert tb.sink.count == sb.checked
    await tb.reset()
    assert int(d.FSL_Overflow.value) == 0, "reset clears the overflow flag"
    tb.assert_model_clean()


@cocotb.test()
@cocotb.parametrize(backpressure=["none", "random70"])
async def reset_midstream(dut, backpressure: str) -> None:
    """SYS_Rst while words are in flight empties the link; afterwards a new stream
    arrives complete, with nothing stale in front of it."""
    tb = TB(dut)
    d = dut
    rng = random.Random(cocotb.RANDOM_SEED)
    tb.set_backpressure_generator(pauses[backpressure](rng.getrandbits(32)))
    await tb.reset()
    tb.source.send_nowait(random_words(rng, tb.depth + 40))
    await ClockCycles(d.FSL_Clk, rng.randint(5, 5 + tb.depth))
    for _ in range(100):  # reset with words in the link
        if int(d.FSL_S_Exists.value):
            break
        await FallingEdge(d.FSL_Clk)
    assert int(d.FSL_S_Exists.value), "the link never held a word"
    tb.source.clear()
    tb.sink.enabled = False
    await tb.reset()
    await ReadOnly()
    assert int(d.FSL_S_Exists.value) == 0 and int(d.FSL_Full.value) == 0
    tb.sink.drain()
    sb = Scoreboard("after-reset", dut._log)
    tb.sink.enabled = True
    tb.source.add_callback(lambda w: sb.expect(w.key()))
    tb.sink.add_callback(sb.check)
    fresh = random_words(rng, 2 * tb.depth + 20)
    await tb.within(tb.source.send(fresh), 30 * len(fresh))
    await tb.within(sb.wait_done(), 30 * len(fresh))
    await ClockCycles(d.FSL_Clk, 3)
    sb.assert_done()
    assert sb.checked == len(fresh)
    tb.assert_model_clean()


@cocotb.test()
async def throughput(dut) -> None:
    """Unstalled: one word per clock in and out at the same time (depth >= 2), one per
    two clocks at depth 1 (as fsl_v20's single register). Asserted from exact cycle
    counts; the figures go to the latency study."""
    tb = TB(dut)
    await tb.reset()
    n = 1000
    rng = random.Random(cocotb.RANDOM_SEED)
    words = random_words(rng, n)
    sb = Scoreboard("fsl", dut._log)
    sb.expect_many(words)
    tb.sink.add_callback(sb.check)
    await tb.within(tb.source.send(words), 4 * n)
    await tb.within(sb.wait_done(), 4 * n)
    await ClockCycles(dut.FSL_Clk, 2)
    sb.assert_done()
    sent = [w.time_ns for w in tb.source.sent]
    recv = [w.time_ns for w in tb.sink.received]
    first_latency = (recv[0] - sent[0]) / PERIOD_NS
    in_cycles = (sent[-1] - sent[0]) / PERIOD_NS + 1
    out_cycles = (recv[-1] - recv[0]) / PERIOD_NS + 1
    cycles_per_word = 2 if tb.depth == 1 else 1
    dut._log.info(
        "depth %d: %d words in %d cycles (in), %d cycles (out), write-to-read latency %d cycle(s)",
        tb.depth,
        n,
        in_cycles,
        out_cycles,
        first_latency,
    )
    assert first_latency == 1, "a word written at edge k is readable at edge k+1"
    assert in_cycles == cycles_per_word * (n - 1) + 1
    assert out_cycles == cycles_per_word * (n - 1) + 1
    from ncu.studies import figures

    figures.record(
        f"fsl_if_depth{tb.depth}_style{harness.param('C_IMPL_STYLE', 0)}",
        {
            "core": "fsl_if",
            "C_FSL_DEPTH": tb.depth,
            "C_IMPL_STYLE": harness.param("C_IMPL_STYLE", 0),
            "words": n,
            "cycles_in": in_cycles,
            "cycles_out": out_cycles,
            "words_per_cycle": n / out_cycles,
            "write_to_read_latency": first_latency,
        },
    )
    tb.assert_model_clean()


# ============================================================================ pytest
CONFIGS = [
    {"C_FSL_DEPTH": 1},
    {"C_FSL_DEPTH": 2},
    {"C_FSL_DEPTH": 16},
    {"C_FSL_DEPTH": 17},
    {"C_FSL_DEPTH": 1024},  # block RAM (automatic above 32)
    {"C_FSL_DEPTH": 16, "C_IMPL_STYLE": 1},  # block RAM forced, fills often
    {"C_FSL_DEPTH": 33},  # first automatic block-RAM depth
]


def _id(cfg: dict) -> str:
    return "-".join(
        f"{k.removeprefix('C_FSL_').removeprefix('C_').lower()}{v}" for k, v in cfg.items()
    )


@pytest.mark.parametrize("cfg", CONFIGS, ids=_id)
def test_fsl(cfg: dict) -> None:
    harness.run(
        core="fsl_if",
        module="test_fsl",
        parameters=cfg,
        testcase=["power_on_reset", "stream", "flag_timing", "write_while_full", "reset_midstream"],
    )


@pytest.mark.latency
@pytest.mark.parametrize("cfg", CONFIGS, ids=_id)
def test_fsl_throughput(cfg: dict) -> None:
    harness.run(core="fsl_if", module="test_fsl", parameters=cfg, testcase="throughput")
