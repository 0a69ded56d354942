"""OPB v2.0 (Xilinx flavour) bus models for cocotb 2.x: a master that performs single
read / write transfers of a 32-bit word with byte enables, and a protocol monitor that
checks a slave on every transfer (docs/design.md §3.2).

cocotb-bus 0.3.0's `OPBMaster` is not used: on cocotb 2.1 it writes `select` during the
ReadOnly phase and its `read()` returns the master's own write bus. This master is
written from the OPB timing instead:

- Signals change on the falling clock edge (as the FSL models in bfm/fsl.py do), so the
  slave sees at rising edge k exactly what the master drove in cycle k-1, like a master
  whose outputs change just after the edge.
- A transfer starts with `OPB_select`=1, `OPB_ABus`, `OPB_RNW`, `OPB_BE` and (writes)
  `OPB_DBus`. The master looks at `Sl_xferAck` in the middle of every cycle; in the cycle
  where it is 1 it takes `Sl_DBus` (reads), keeps the bus through the rising edge that
  ends that cycle, then starts the next queued transfer in the following cycle (so
  `OPB_select` may stay 1 from one transfer into the next, as on a real OPB) or returns
  the bus to idle (all master outputs 0).
- Without `Sl_xferAck` or `Sl_toutSup` the OPB arbiter times the transfer out after 16
  cycles (OPB_timeout): the master then drops the transfer and reports `timeout`.
- `OPB_DBus` is 0 during reads (the bus is an OR of all drivers; the slave's read data
  comes back on `Sl_DBus`).

Cycle numbers: the first cycle of `OPB_select` is cycle 0 of a transfer; a slave that
registers the request and acknowledges in the next cycle has latency 1.

Typical bench:

    opb = OpbMaster(dut, dut.OPB_Clk)
    mon = OpbMonitor(dut, dut.OPB_Clk, claims=lambda a: base <= a <= high,
                     reset=dut.OPB_Rst)
    value = await opb.read(base + 8)
    await opb.write(base + 4, 0x41)
    ...
    mon.assert_clean()
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field

import cocotb
from cocotb.triggers import Event, FallingEdge, First, ReadOnly, RisingEdge
from cocotb.utils import get_sim_time

#: cycles without Sl_xferAck / Sl_toutSup after which the OPB arbiter times out
OPB_TIMEOUT_CYCLES = 16
#: latest acknowledge allowed by the OPB rules (cycle 15 after the first select cycle)
OPB_MAX_ACK_LATENCY = 15


class OpbTimeout(Exception):
    """A transfer was not acknowledged (the OPB arbiter timed it out)."""


@dataclass
class OpbTransfer:
    """One transfer. `latency` is the cycle of Sl_xferAck counted from the first cycle of
    OPB_select (0); `rdata` is what the master took from Sl_DBus (reads only)."""

    addr: int
    rnw: bool
    be: int = 0xF
    wdata: int = 0
    rdata: int | None = None
    latency: int | None = None
    timeout: bool = False
    err: bool = False
    start_ns: float | None = None
    ack_ns: float | None = None
    done: Event = field(default_factory=Event, repr=False, compare=False)

    def __repr__(self) -> str:
        kind = "read" if self.rnw else "write"
        data = (
            f"-> 0x{self.rdata:08x}"
            if self.rnw and self.rdata is not None
            else f"0x{self.wdata:08x}"
        )
        end = "timeout" if self.timeout else f"ack@{self.latency}"
        return f"OpbTransfer({kind} 0x{self.addr:08x} be={self.be:x} {data} {end})"


def lane_mask(be: int) -> int:
    """32-bit mask of the byte lanes enabled by OPB_BE (bit 3 enables DBus[31:24])."""
    return sum(0xFF << (8 * i) for i in range(4) if (be >> i) & 1)


def _sig(dut, name: str, optional: bool = False):
    if hasattr(dut, name):
        return getattr(dut, name)
    if optional:
        return None
    raise AttributeError(f"{dut._name} has no signal {name}")


def _int(signal, unknown: int = 0) -> int:
    """Value as an int; X / Z (before reset) reads as `unknown`."""
    try:
        return int(signal.value)
    except ValueError:
        return unknown


# ------------------------------------------------------------------------ master
class OpbMaster:
    """Single-transfer OPB master (one transfer at a time; queued transfers follow each
    other back to back). `read` / `write` raise `OpbTimeout` when nothing acknowledges;
    `transfer` returns the `OpbTransfer` with `timeout` set instead."""

    def __init__(
        self,
        dut,
        clk,
        *,
        prefix: str = "OPB_",
        slave_prefix: str = "Sl_",
        timeout_cycles: int = OPB_TIMEOUT_CYCLES,
        name: str = "opb_master",
    ) -> None:
        self.clk = clk
        self.name = name
        self.log = dut._log
        self.timeout_cycles = timeout_cycles
        self.abus = _sig(dut, prefix + "ABus")
        self.be = _sig(dut, prefix + "BE")
        self.dbus = _sig(dut, prefix + "DBus")
        self.rnw = _sig(dut, prefix + "RNW")
        self.select = _sig(dut, prefix + "select")
        self.seqaddr = _sig(dut, prefix + "seqAddr", optional=True)
        self.sl_dbus = _sig(dut, slave_prefix + "DBus")
        self.sl_ack = _sig(dut, slave_prefix + "xferAck")
        self.sl_err = _sig(dut, slave_prefix + "errAck")
        self.sl_tout = _sig(dut, slave_prefix + "toutSup")
        self._queue: deque[OpbTransfer] = deque()
        self._active: OpbTransfer | None = None
        self._wake = Event()
        self.completed: list[OpbTransfer] = []
        self._drive_idle()
        self._task = cocotb.start_soon(self._run())

    # -------------------------------------------------------------- API
    def submit(self, addr: int, *, rnw: bool, data: int = 0, be: int = 0xF) -> OpbTransfer:
        """Queue a transfer and return at once; `await t.done.wait()` for its end."""
        t = OpbTransfer(
            addr=addr & 0xFFFFFFFF, rnw=rnw, be=be & 0xF, wdata=0 if rnw else data & 0xFFFFFFFF
        )
        self._queue.append(t)
        self._wake.set()
        return t

    async def transfer(self, addr: int, *, rnw: bool, data: int = 0, be: int = 0xF) -> OpbTransfer:
        t = self.submit(addr, rnw=rnw, data=data, be=be)
        await t.done.wait()
        return t

    async def read(self, addr: int, be: int = 0xF) -> int:
        t = await self.transfer(addr, rnw=True, be=be)
        if t.timeout:
            raise OpbTimeout(f"read of 0x{addr:08x} was not acknowledged")
        assert t.rdata is not None
        return t.rdata

    async def write(self, addr: int, data: int, be: int = 0xF) -> None:
        t = await self.transfer(addr, rnw=False, data=data, be=be)
        if t.timeout:
            raise OpbTimeout(f"write of 0x{addr:08x} was not acknowledged")

    def idle(self) -> bool:
        return self._active is None and not self._queue

    def clear(self) -> None:
        """Forget queued transfers that have not started (e.g. at a reset)."""
        self._queue.clear()

    # -------------------------------------------------------------- bus
    def _drive_idle(self) -> None:
        self.select.value = 0
        self.abus.value = 0
        self.be.value = 0
        self.dbus.value = 0
        self.rnw.value = 0
        if self.seqaddr is not None:
            self.seqaddr.value = 0

    def _drive(self, t: OpbTransfer) -> None:
        self.abus.value = t.addr
        self.be.value = t.be
        self.rnw.value = int(t.rnw)
        self.dbus.value = t.wdata
        self.select.value = 1
        if self.seqaddr is not None:
            self.seqaddr.value = 0

    def _finish(self, t: OpbTransfer) -> None:
        self._active = None
        self.completed.append(t)
        t.done.set()

    async def _run(self) -> None:
        released = True  # the bus is idle (no transfer, nothing held)
        while True:
            if released and self._active is None and not self._queue:
                self._wake.clear()
                await self._wake.wait()
            await FallingEdge(self.clk)
            t = self._active
            if t is not None:
                cycle = (t.latency or 0) + 1
                t.latency = cycle
                if _int(self.sl_ack):
                    if t.rnw:
                        t.rdata = _int(self.sl_dbus)
                    t.err = bool(_int(self.sl_err))
                    t.ack_ns = get_sim_time(unit="ns")
                    self._finish(t)  # the bus is held through the coming edge
                    continue
                if _int(self.sl_tout):
                    t.latency = 0  # a slave suppresses the timeout: count again
                    continue
                if cycle >= self.timeout_cycles:
                    t.timeout = True
                    t.latency = None
                    self._finish(t)
                    self._drive_idle()
                    released = True
                continue
            if self._queue:
                t = self._queue.popleft()
                t.latency = 0
                t.start_ns = get_sim_time(unit="ns")
                self._active = t
                self._drive(t)
                released = False
            else:
                self._drive_idle()
                released = True


# ------------------------------------------------------------------------ monitor
class OpbMonitor:
    """Checks one OPB slave on every cycle of every transfer, and the quiet bus between
    transfers (it sleeps while the bus is idle and wakes on any change):

    - `Sl_xferAck` is a one-cycle pulse, only during a transfer (select = 1), no later
      than cycle 15 of the transfer (unless `Sl_toutSup` was raised);
    - a transfer to an address the slave `claims` is acknowledged; one it does not claim
      never is (the arbiter times it out);
    - every slave output is 0 outside its acknowledge cycle (`Sl_toutSup` may be 1
      during a transfer; `Sl_retry` is never expected unless `allow_retry`);
    - in a read acknowledge `Sl_DBus` carries data on the enabled byte lanes only, in a
      write acknowledge it is 0.

    `transfers` lists every transfer seen, `checked` counts them, `errors` the
    violations (the first `max_report` are logged). Cycles with `reset` = 1 are not
    checked (slave outputs are undefined until the reset has acted)."""

    def __init__(
        self,
        dut,
        clk,
        *,
        claims: Callable[[int], bool],
        reset=None,
        prefix: str = "OPB_",
        slave_prefix: str = "Sl_",
        max_latency: int = OPB_MAX_ACK_LATENCY,
        allow_retry: bool = False,
        max_report: int = 20,
        name: str = "opb_monitor",
    ) -> None:
        self.clk = clk
        self.claims = claims
        self.reset = reset
        self.name = name
        self.log = dut._log
        self.max_latency = max_latency
        self.allow_retry = allow_retry
        self.max_report = max_report
        self.select = _sig(dut, prefix + "select")
        self.abus = _sig(dut, prefix + "ABus")
        self.be = _sig(dut, prefix + "BE")
        self.rnw = _sig(dut, prefix + "RNW")
        self.dbus = _sig(dut, prefix + "DBus")
        self.sl_dbus = _sig(dut, slave_prefix + "DBus")
        self.sl_ack = _sig(dut, slave_prefix + "xferAck")
        self.sl_err = _sig(dut, slave_prefix + "errAck")
        self.sl_retry = _sig(dut, slave_prefix + "retry")
        self.sl_tout = _sig(dut, slave_prefix + "toutSup")
        self.transfers: list[OpbTransfer] = []
        self.errors: list[str] = []
        self.cycles_checked = 0
        self._task = cocotb.start_soon(self._run())

    @property
    def checked(self) -> int:
        return len(self.transfers)

    def acknowledged(self) -> list[OpbTransfer]:
        return [t for t in self.transfers if not t.timeout]

    def clear(self) -> None:
        """Forget the transfers seen so far (errors are kept)."""
        self.transfers.clear()

    def _error(self, msg: str) -> None:
        self.errors.append(msg)
        if len(self.errors) <= self.max_report:
            self.log.error("%s: %s", self.name, msg)

    def _outputs(self) -> list[int]:
        return [
            _int(s, -1)
            for s in (self.sl_dbus, self.sl_ack, self.sl_err, self.sl_retry, self.sl_tout)
        ]

    async def _run(self) -> None:
        cur: OpbTransfer | None = None
        prev_ack = 0
        tout_seen = False
        late_reported = False
        changes = [
            s.value_change
            for s in (
                self.select,
                self.sl_ack,
                self.sl_dbus,
                self.sl_err,
                self.sl_retry,
                self.sl_tout,
            )
        ]
        await RisingEdge(self.clk)
        while True:
            quiet = (
                cur is None and not _int(self.select) and not any(self._outputs()) and not prev_ack
            )
            if quiet:
                await First(*changes)
                await ReadOnly()
                if _int(self.clk):  # changed at a rising edge: sample mid-cycle
                    await FallingEdge(self.clk)
                    await ReadOnly()
            else:
                await FallingEdge(self.clk)
                await ReadOnly()
            now = get_sim_time(unit="ns")
            if self.reset is not None and _int(self.reset, 1):
                cur, prev_ack = None, 0
                continue
            self.cycles_checked += 1
            dbus, ack, err, retry, tout = self._outputs()
            if -1 in (dbus, ack, err, retry, tout):
                self._error(f"{now:g} ns: X/Z on a slave output")
                dbus, ack, err, retry, tout = (max(v, 0) for v in (dbus, ack, err, retry, tout))
            sel = _int(self.select)
            if cur is not None:
                cur.latency = (cur.latency or 0) + 1
            elif sel:
                cur = OpbTransfer(
                    addr=_int(self.abus),
                    rnw=bool(_int(self.rnw)),
                    be=_int(self.be),
                    wdata=_int(self.dbus),
                    latency=0,
                    start_ns=now,
                )
                tout_seen = False
                late_reported = False
            if ack and prev_ack:
                self._error(f"{now:g} ns: Sl_xferAck high for more than one cycle")
            if retry and not self.allow_retry:
                self._error(f"{now:g} ns: Sl_retry asserted")
            if tout:
                tout_seen = True
                if cur is None:
                    self._error(f"{now:g} ns: Sl_toutSup outside a transfer")
            if not ack:
                if dbus:
                    self._error(f"{now:g} ns: Sl_DBus = 0x{dbus:08x} outside an acknowledge")
                if err:
                    self._error(f"{now:g} ns: Sl_errAck outside an acknowledge")
            if ack and cur is None:
                self._error(f"{now:g} ns: Sl_xferAck without OPB_select")
            elif ack and cur is not None:
                lat = cur.latency or 0
                if not self.claims(cur.addr):
                    self._error(
                        f"{now:g} ns: acknowledge of 0x{cur.addr:08x}, outside the slave's range"
                    )
                if lat > self.max_latency and not tout_seen:
                    self._error(
                        f"{now:g} ns: {cur!r}: acknowledge in cycle {lat} "
                        f"(> {self.max_latency}) without Sl_toutSup"
                    )
                if cur.rnw:
                    stray = dbus & ~lane_mask(cur.be) & 0xFFFFFFFF
                    if stray:
                        self._error(
                            f"{now:g} ns: read of 0x{cur.addr:08x} be={cur.be:x}: "
                            f"data 0x{dbus:08x} on disabled byte lanes"
                        )
                    cur.rdata = dbus
                elif dbus:
                    self._error(f"{now:g} ns: write acknowledge with Sl_DBus = 0x{dbus:08x}")
                cur.err = bool(err)
                cur.ack_ns = now
                self.transfers.append(cur)
                cur = None
            elif cur is not None:
                lat = cur.latency or 0
                if not sel:  # dropped without an acknowledge (timeout)
                    cur.timeout = True
                    cur.latency = None
                    if self.claims(cur.addr):
                        self._error(f"{now:g} ns: {cur!r}: address of this slave not acknowledged")
                    self.transfers.append(cur)
                    cur = None
                elif (
                    lat > self.max_latency
                    and not tout_seen
                    and not late_reported
                    and self.claims(cur.addr)
                ):
                    late_reported = True
                    self._error(
                        f"{now:g} ns: {cur!r}: no acknowledge within {self.max_latency} cycles"
                    )
            prev_ack = ack

    def assert_clean(self, min_transfers: int = 1) -> None:
        self.log.info(
            "%s: %d transfers checked (%d acknowledged), %d cycles, %d violations",
            self.name,
            self.checked,
            len(self.acknowledged()),
            self.cycles_checked,
            len(self.errors),
        )
        assert not self.errors, (
            f"{self.name}: {len(self.errors)} OPB protocol violations, first: {self.errors[0]}"
        )
        assert self.checked >= min_transfers, (
            f"{self.name}: only {self.checked} transfers checked (expected >= {min_transfers})"
        )
