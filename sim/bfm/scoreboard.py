"""The in-order scoreboard every bench uses: the model's items are expected, the DUT's
are checked in order; it counts what it checked, reports the first mismatches, and fails
on mismatches, on expected items that never came and when it checked nothing."""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Iterable

from cocotb.triggers import Event


class Scoreboard:
    """In-order scoreboard. `expect()` the model's items, `check()` the DUT's (e.g. as a
    sink callback). Counts checks and mismatches; reports the first `max_report`
    mismatches; `assert_done()` fails on any mismatch, on expected items that never
    came, and when nothing was checked."""

    def __init__(
        self,
        name: str,
        log,
        *,
        compare: Callable[[object, object], bool] | None = None,
        fmt: Callable[[object], str] = repr,
        max_report: int = 20,
    ) -> None:
        self.name, self.log = name, log
        self.compare = compare or (lambda exp, act: exp == act)
        self.fmt = fmt
        self.max_report = max_report
        self.expected: deque = deque()
        self.checked = 0
        self.errors = 0
        self.unexpected = 0
        self._done = Event()
        self._done.set()

    def expect(self, item) -> None:
        self.expected.append(item)
        self._done.clear()

    def expect_many(self, items: Iterable) -> None:
        for item in items:
            self.expect(item)

    def check(self, actual) -> None:
        # bus words with a key() (FslWord: (data, control)) compare with expected tuples
        if hasattr(actual, "key") and self.expected and isinstance(self.expected[0], tuple):
            actual = actual.key()
        if not self.expected:
            self.unexpected += 1
            self.errors += 1
            if self.errors <= self.max_report:
                self.log.error("%s: unexpected item %s", self.name, self.fmt(actual))
            return
        exp = self.expected.popleft()
        self.checked += 1
        if not self.compare(exp, actual):
            self.errors += 1
            if self.errors <= self.max_report:
                self.log.error(
                    "%s: item %d: expected %s, got %s",
                    self.name,
                    self.checked - 1,
                    self.fmt(exp),
                    self.fmt(actual),
                )
        if not self.expected:
            self._done.set()

    async def wait_done(self) -> None:
        """Wait until every expected item has been checked."""
        await self._done.wait()

    def assert_done(self) -> None:
        self.log.info(
            "%s: %d checked, %d mismatches, %d pending",
            self.name,
            self.checked,
            self.errors,
            len(self.expected),
        )
        assert self.errors == 0, f"{self.name}: {self.errors} mismatches in {self.checked} checks"
        assert not self.expected, f"{self.name}: {len(self.expected)} expected items never came"
        assert self.checked > 0, f"{self.name}: nothing was checked"
