"""A VALID/READY channel rule checker (AXI4, AXI4-Lite, AXI4-Stream), cocotb 2.x.

At every rising edge (outside reset) it samples VALID, READY and the payload; when VALID
was high and READY low at one edge, the next edge must still see VALID high and the same
payload ("once VALID is asserted it must remain asserted until the handshake occurs",
AMBA AXI and AXI4-Stream specifications). It counts the transfers it saw, so a bench
can also assert that something moved. Payload values with X/Z are compared as strings.
"""

from __future__ import annotations

import cocotb
from cocotb.triggers import ReadOnly, RisingEdge


def _value(signal) -> str:
    return str(signal.value)


class HandshakeChecker:
    """Watches one channel: `valid`, `ready` and the `payload` signals of its sender."""

    def __init__(
        self,
        name: str,
        clk,
        valid,
        ready,
        payload: list,
        *,
        reset=None,
        reset_active_level: bool = True,
        log=None,
    ) -> None:
        self.name, self.clk, self.valid, self.ready = name, clk, valid, ready
        self.payload = payload
        self.reset, self.reset_level = reset, reset_active_level
        self.log = log
        self.transfers = 0
        self.stalls = 0  # edges with VALID high and READY low
        self.violations: list[str] = []
        self._task = cocotb.start_soon(self._run())

    def _in_reset(self) -> bool:
        if self.reset is None:
            return False
        try:
            return bool(int(self.reset.value)) == self.reset_level
        except ValueError:
            return True

    async def _run(self) -> None:
        held: tuple[str, ...] | None = None
        while True:
            await RisingEdge(self.clk)
            await ReadOnly()
            if self._in_reset():
                held = None
                continue
            v = _value(self.valid) == "1"
            r = _value(self.ready) == "1"
            now = tuple(_value(s) for s in self.payload)
            if held is not None:
                if not v:
                    self._fail("VALID dropped before READY")
                elif now != held:
                    self._fail(f"payload changed while waiting for READY: {held} -> {now}")
            if v and r:
                self.transfers += 1
                held = None
            elif v:
                self.stalls += 1
                held = now
            else:
                held = None

    def _fail(self, what: str) -> None:
        msg = f"{self.name}: {what} at {cocotb.utils.get_sim_time(unit='ns'):g} ns"
        self.violations.append(msg)
        if self.log is not None and len(self.violations) <= 20:
            self.log.error(msg)

    def assert_clean(self, min_transfers: int = 1) -> None:
        assert not self.violations, self.violations[0]
        assert self.transfers >= min_transfers, (
            f"{self.name}: {self.transfers} transfers, expected at least {min_transfers}"
        )
