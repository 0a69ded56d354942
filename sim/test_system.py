"""hdl/ncu_top.v: the NCU as a system, with the navigator as its processor, live.

The bench plays the processor's bus side: MicroBlaze-style blocking put / get on the
FSL0 (matinv6x6) and FSL1 (dwt_db5_pipeline) link ports, an OPB master on the UART's
registers. The navigation program (ncu.hil.navigate, blocking Python) runs in a
cocotb.task.bridge thread and reaches the hardware through cocotb.task.resume calls, so the
simulation runs while it waits, as a processor stalls on a get. cocotbext-uart's
UartSink decodes the TX pin independently; every record decoded must equal the one
written, and the solution must equal the all-software run with the bit-true models bit
for bit (the pytest side checks that, and the cycle accounting).

Tests:
  - `system_smoke`: one matrix, one window and one record through ncu_top against the
    models (fast);
  - `hil_navigation`: the run described by the pickled ncu.hil.HilJob in NCU_HIL_JOB;
    the run and its cycle accounting are written to NCU_HIL_OUT (used by the pytest
    tests below and by `ncu nav --hw`).

pytest: `test_system_smoke`, `test_hil_drive_segment` (make sim: a 5 s segment of
data/drive_0708 with a 2 s outage, de-noising on, a record every 125 epochs), and,
marked slow, `test_hil_kingston` (the thesis scenario, 10 s aided + 20 s outage, a
record per second). Each writes its cycle accounting to build/system/<test>.json for
`make report` (ncu.studies.budget). A record every epoch is the same code
(HilJob.record_every = 1) but 38,400 simulated clocks per epoch on the line.
"""

from __future__ import annotations

import json
import os
import pickle
import time
from dataclasses import replace
from pathlib import Path

import cocotb
import numpy as np
import pytest
from cocotb.task import bridge, resume
from cocotb.triggers import ClockCycles, FallingEdge, Timer
from cocotb.utils import get_sim_time
from cocotbext.uart import UartSink

import harness
from bfm.bench import Bench
from bfm.fsl import POR_CYCLES, FslPort
from bfm.opb import OpbMaster, OpbMonitor
from ncu import hil, linalg, navrecord, wavelet

CORE = "ncu_top"
TX_FIFO, STAT, CTRL, TX_OCC = 0x04, 0x08, 0x0C, 0x14
#: longest wait for a kernel's answer (dwt at 5 levels with one MAC: about 7,000)
FRAME_TIMEOUT_CYCLES = 20_000


# ============================================================================ bench
class TB(Bench):
    """ncu_top with the processor's ports driven: FSL0 / FSL1 put-get, the OPB master
    (and a protocol monitor), the UART's TX decoded by cocotbext-uart. Keeps the cycle
    accounting of every call."""

    def __init__(self, dut) -> None:
        self.clk_hz = harness.param("C_UART_CLK_FREQ", 50_000_000)
        self.baud = harness.param("C_UART_BAUDRATE", 115200)
        self.base = harness.param("C_UART_BASEADDR", 0x4060_0000)
        self.tx_depth = harness.param("C_UART_TX_FIFO_DEPTH", 256)
        self.window = harness.param("C_DWT_WINDOW", 75)
        super().__init__(
            dut, dut.Clk, round(1e12 / self.clk_hz), start_clock=False, clock_impl="gpi"
        )
        assert len(dut.FSL0_M_Data) == 32 and len(dut.OPB_ABus) == 32
        dut.Rst.value = 1
        dut.RX.value = 1
        self.mi = FslPort(dut, "FSL0_", dut.Clk)
        self.dw = FslPort(dut, "FSL1_", dut.Clk)
        self.opb = OpbMaster(dut, dut.Clk)
        self.mon = OpbMonitor(
            dut, dut.Clk, claims=lambda a: self.base <= a <= self.base + 0xFFFF, reset=dut.Rst
        )
        self.sink = UartSink(dut.TX, baud=self.baud, bits=8)
        self.sink.log.setLevel("WARNING")  # one line per byte otherwise
        self.byte_cycles = 10 * self.clk_hz // self.baud
        self.acc = {
            k: {"frames": 0, "cycles": 0, "put": 0, "compute": 0, "get": 0, "max": 0}
            for k in ("matinv", "dwt")
        }
        self.opb_acc = {"transfers": 0, "cycles": 0, "writes": 0, "reads": 0}
        self.uart_acc = {"bytes": 0, "records": 0, "wait_cycles": 0}
        self.t_first_byte: float | None = None
        self.clock.start(start_high=False)

    def cyc(self, t0_ns: float, t1_ns: float) -> int:
        c = (t1_ns - t0_ns) * 1000 / self.period_ps
        assert abs(c - round(c)) < 1e-6
        return int(round(c))

    def now(self) -> float:
        return get_sim_time(unit="ns")

    async def reset(self) -> None:
        await FallingEdge(self.dut.Clk)
        self.dut.Rst.value = 1
        await ClockCycles(self.dut.Clk, 3)
        await FallingEdge(self.dut.Clk)
        self.dut.Rst.value = 0
        await ClockCycles(self.dut.Clk, POR_CYCLES + 4)
        await FallingEdge(self.dut.Clk)

    # -------------------------------------------------------------- the processor's calls
    async def _frame(
        self, key: str, port: FslPort, words: list[tuple[int, int]]
    ) -> list[tuple[int, int]]:
        t0 = self.now()
        # bounded, so a core that stops answering fails the run instead of hanging it
        bound = 4 * len(words) + FRAME_TIMEOUT_CYCLES
        await self.within(port.put(words), bound)
        t1 = self.now()
        out, t2 = await self.within(port.get(), bound)
        t3 = self.now()
        a = self.acc[key]
        a["frames"] += 1
        a["put"] += self.cyc(t0, t1)
        a["compute"] += self.cyc(t1, t2)
        a["get"] += self.cyc(t2, t3)
        a["cycles"] += self.cyc(t0, t3)
        a["max"] = max(a["max"], self.cyc(t0, t3))
        return [(w.data, w.control) for w in out]

    async def matinv(self, words: list[int]) -> tuple[list[int], int]:
        assert len(words) == 36
        out = await self._frame("matinv", self.mi, [(w, int(i == 0)) for i, w in enumerate(words)])
        assert len(out) == 37 and [c for _, c in out] == [0] * 36 + [1], out
        return [d for d, _ in out[:36]], out[36][0]

    async def dwt(self, header: int, samples: list[int]) -> tuple[list[int], int]:
        assert len(samples) == self.window
        out = await self._frame("dwt", self.dw, [(header, 1)] + [(s, 0) for s in samples])
        assert [c for _, c in out] == [0] * (len(out) - 1) + [1], out
        return [d for d, _ in out[:-1]], out[-1][0]

    async def _opb(self, addr: int, *, rnw: bool, data: int = 0) -> int:
        t0 = self.now()
        t = await self.opb.transfer(self.base + addr, rnw=rnw, data=data)
        assert not t.timeout, t
        self.opb_acc["transfers"] += 1
        self.opb_acc["cycles"] += self.cyc(t0, self.now())
        self.opb_acc["reads" if rnw else "writes"] += 1
        return t.rdata or 0

    async def write_record(self, data: bytes) -> None:
        """As the processor's UART driver: read TX_OCC, wait while the record does not
        fit the FIFO, then write its bytes back to back."""
        while True:
            room = self.tx_depth - await self._opb(TX_OCC, rnw=True)
            if room >= len(data):
                break
            t0 = self.now()
            await Timer((len(data) - room) * self.byte_cycles * self.period_ps, "ps")
            await FallingEdge(self.dut.Clk)
            self.uart_acc["wait_cycles"] += self.cyc(t0, self.now())
        if self.t_first_byte is None:
            self.t_first_byte = self.now()
        t0 = self.now()
        ts = [self.opb.submit(self.base + TX_FIFO, rnw=False, data=b) for b in data]
        for t in ts:
            await t.done.wait()
            assert not t.timeout, t
        await FallingEdge(self.dut.Clk)
        self.opb_acc["transfers"] += len(ts)
        self.opb_acc["writes"] += len(ts)
        self.opb_acc["cycles"] += self.cyc(t0, self.now())
        self.uart_acc["bytes"] += len(data)
        self.uart_acc["records"] += 1

    async def drain(self, n_bytes: int) -> tuple[bytes, int]:
        """Wait until the UART sink has `n_bytes`; returns them and the line cycles
        from the first byte written to the last one decoded."""
        got = bytearray()
        while len(got) < n_bytes:
            await Timer(
                self.byte_cycles * self.period_ps * max(1, min(64, n_bytes - len(got))), "ps"
            )
            got.extend(self.sink.read_nowait())
        line = 0 if self.t_first_byte is None else self.cyc(self.t_first_byte, self.now())
        return bytes(got), line

    def accounting(self, epochs: int, t_start: float, line_cycles: int) -> dict:
        return {
            "clock_hz": self.clk_hz,
            "epochs": epochs,
            "cycles": self.cyc(t_start, self.now()),
            "matinv": dict(self.acc["matinv"]),
            "dwt": dict(self.acc["dwt"]),
            "opb": dict(self.opb_acc),
            "uart": dict(
                self.uart_acc, baud=self.baud, line_cycles=line_cycles, byte_cycles=self.byte_cycles
            ),
            "fsl_words": {
                "FSL0_put": self.mi.words_put,
                "FSL0_get": self.mi.words_got,
                "FSL1_put": self.dw.words_put,
                "FSL1_get": self.dw.words_got,
            },
        }

    def check_links(self) -> None:
        assert int(self.dut.FSL_Overflow.value) == 0, "an FSL link overflowed"
        self.mon.assert_clean()


class BlockingProcessor:
    """ncu.hil.Processor for the bridge thread: each call blocks it while the bench's
    coroutine runs in the simulator (cocotb.task.resume)."""

    def __init__(self, tb: TB) -> None:
        self._matinv = resume(tb.matinv)
        self._dwt = resume(tb.dwt)
        self._write = resume(tb.write_record)

    def matinv(self, words: list[int]) -> tuple[list[int], int]:
        return self._matinv(words)

    def dwt(self, header: int, samples: list[int]) -> tuple[list[int], int]:
        return self._dwt(header, samples)

    def write_record(self, data: bytes) -> None:
        self._write(data)


# ============================================================================ tests
@cocotb.test()
async def system_smoke(dut) -> None:
    """One 6x6 inverse, one window of each de-noising depth used, one record through
    ncu_top, against ncu.linalg, ncu.wavelet and ncu.navrecord."""
    tb = TB(dut)
    await tb.reset()
    rng = np.random.default_rng(13)
    a = rng.standard_normal((6, 6)).astype(np.float32)
    s = (a @ a.T + 6 * np.eye(6, dtype=np.float32)).astype(np.float32)
    inv, status = await tb.matinv(linalg.to_words(s))
    ref, ref_status = linalg.gauss_jordan_inv_status(s)
    assert inv == linalg.to_words(ref) and status == ref_status
    for levels in (3, 5):
        x = rng.integers(-3000, 3000, tb.window)
        out, status = await tb.dwt(
            wavelet.frame_header(levels, "soft", 7), [int(v) & 0xFFFFFFFF for v in x]
        )
        assert list(zip(out, [0] * len(out), strict=True)) + [(status, 1)] == wavelet.core_frame(
            wavelet.frame_header(levels, "soft", 7), x
        )
    rec = navrecord.encode(
        navrecord.NavRecord(1.5, 0.77, -1.29, 100.0, (1.0, 2.0, 3.0), (0.1, -0.2, 3.0), 5)
    )
    await tb.write_record(rec)
    got, _ = await tb.within(tb.drain(len(rec)), 100 * tb.byte_cycles)
    assert got == rec and navrecord.decode(got).status == 5
    tb.check_links()
    await tb.cycles(2)


@cocotb.test()
async def hil_navigation(dut) -> None:
    """The navigation of NCU_HIL_JOB with the cores in the loop; writes (run, cycle
    accounting) to NCU_HIL_OUT. Checks here: every record decoded from the TX pin
    equals the one written, links and OPB clean."""
    job: hil.HilJob = pickle.loads(Path(os.environ["NCU_HIL_JOB"]).read_bytes())
    tb = TB(dut)
    await tb.reset()
    t_start = tb.now()
    wall = time.perf_counter()
    proc = BlockingProcessor(tb)
    run = await bridge(hil.navigate)(job, proc)
    written = b"".join(run.records)
    got, line = await tb.within(tb.drain(len(written)), (len(written) + 600) * tb.byte_cycles)
    assert len(got) == len(written)
    decoded = navrecord.split_stream(got)
    assert decoded == run.records, "records decoded from TX differ from the ones written"
    for d in decoded:
        navrecord.decode(d)  # sync, length and checksum
    tb.check_links()
    cycles = tb.accounting(len(run.result.t), t_start, line)
    cycles["wall_s"] = time.perf_counter() - wall
    cycles["records_decoded"] = len(decoded)
    cycles["inverse_calls"] = run.inverses
    cycles["dwt_calls"] = run.denoised
    tb.log.info("%s", hil.format_cycles(cycles))
    Path(os.environ["NCU_HIL_OUT"]).write_bytes(pickle.dumps((run, cycles)))
    await tb.cycles(2)


# ============================================================================ pytest
#: the build every test here shares: 50 MHz, the fastest line, 75-sample windows
SIM_PARAMETERS = {
    "C_UART_CLK_FREQ": hil.CLK_HZ,
    "C_UART_BAUDRATE": hil.CLK_HZ // 64,
    "C_DWT_WINDOW": 75,
}


def test_system_smoke() -> None:
    harness.run(core=CORE, module="test_system", testcase="system_smoke", parameters=SIM_PARAMETERS)


def _hil(job: hil.HilJob, name: str) -> dict:
    """Run `job` on the hardware, check it against the software run bit for bit, write
    the accounting to build/system/<name>.json (read by `make report`)."""
    t0 = time.perf_counter()
    run, cycles = hil.run_hw(job)
    hw_s = time.perf_counter() - t0
    sw = hil.software_run(job)
    diffs = hil.compare(run.result, sw)
    assert not diffs, "hardware run differs from the software run: " + "; ".join(diffs)
    assert run.inverses.get("frames", 0) > 0 and run.denoised.get("frames", 0) > 0
    assert cycles["records_decoded"] == len(run.result.t) // job.record_every + (
        len(run.result.t) % job.record_every > 0
    )
    assert cycles["matinv"]["frames"] == run.inverses["frames"]
    assert cycles["dwt"]["frames"] == run.denoised["frames"]
    cycles["test_wall_s"] = hw_s
    cycles["job"] = {
        "data": job.ds.name,
        "outages": job.outages,
        "gnss_rate": job.gnss_rate,
        "record_every": job.record_every,
        "denoise": job.cfg.denoise is not None,
    }
    out = harness.ROOT / "build" / "system"
    out.mkdir(parents=True, exist_ok=True)
    (out / f"{name}.json").write_text(json.dumps(cycles, indent=1) + "\n")
    print(hil.format_cycles(cycles))
    return cycles


def _denoise_cfg(cfg):
    from ncu.nav import Denoise

    return replace(cfg, denoise=Denoise(model="fixed"))


#: the make-sim segment of the recorded drive (100 Hz IMU): 5 s from 60 s after the
#: first GNSS epoch (moving at 8 m/s), GNSS at 1 Hz, a forced outage of 2 s from 2 s into
#: the segment; a record every 125 epochs (each record is 38,400 clocks on the line, the
#: simulation's cost: Icarus runs this bench at about 1,000 clocks/s on a loaded machine)
DRIVE_SEGMENT = (60.0, 5.0)
DRIVE_OUTAGE = (2.0, 2.0)
DRIVE_RECORD_EVERY = 125


def drive_job() -> hil.HilJob:
    from ncu import data
    from ncu.nav import NavConfig

    ds = hil.segment(data.load(harness.ROOT / "data" / "drive_0708"), *DRIVE_SEGMENT)
    return hil.HilJob(
        ds, _denoise_cfg(NavConfig()), [DRIVE_OUTAGE], 1.0, DRIVE_RECORD_EVERY, "drive segment"
    )


def test_hil_drive_segment() -> None:
    """make sim: the drive segment with an outage, de-noising on, bit for bit equal to
    the software run."""
    _hil(drive_job(), "hil_drive_segment")


@pytest.mark.slow
def test_hil_kingston() -> None:
    """The thesis scenario (kingston: 10 s aided, 20 s outage, 10 s aided), de-noising
    on, a record per second (every 75 epochs). About 2 million clocks: use SIM=verilator
    (Icarus: half an hour here)."""
    from ncu import simulate
    from ncu.nav import NavConfig

    job = hil.HilJob(
        simulate.SCENARIOS["kingston"](),
        _denoise_cfg(NavConfig()),
        list(simulate.SCENARIO_OUTAGES["kingston"]),
        None,
        75,
        "kingston",
    )
    _hil(job, "hil_kingston")


@pytest.mark.slow
def test_hil_every_epoch() -> None:
    """A record every epoch (the real system's rate) on 1.5 s of kingston with GNSS at
    1 Hz: a record per epoch decoded from TX (about 110), each equal to the one written,
    the solution bit for bit the software run's. About 4.5 million clocks: use SIM=verilator."""
    from ncu import simulate
    from ncu.nav import NavConfig

    ds = hil.segment(simulate.SCENARIOS["kingston"](), 4.0, 1.5)
    _hil(
        hil.HilJob(ds, _denoise_cfg(NavConfig()), [], None, 1, "kingston 1.5 s"), "hil_every_epoch"
    )
