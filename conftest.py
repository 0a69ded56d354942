"""Session-wide pytest configuration: the order in which items run, and their CPU time.

Order: `make sim` runs the suite on two xdist workers; an item that starts last and runs
for minutes leaves the other core idle. So the items run longest first (LPT scheduling):
by the wall time each took in the last run here (pytest's cache, `ncu/durations`), else
by the estimate in COST_S (a fresh clone), else sim benches before software tests.
Only the order changes, never the selection.

CPU time: every test's CPU seconds (the pytest process and the simulators it waited for:
user + system) go into its report's user_properties as `cpu_s`; `--cpu-durations=N`
lists the N most expensive (0: all), the sums per file and the sum over all items, a
figure that, unlike the wall time, hardly depends on what else the machine runs.
"""

from __future__ import annotations

import resource
from collections.abc import Iterator

import pytest

CACHE_KEY = "ncu/durations"

#: estimated seconds per item (CPU seconds measured by --cpu-durations, which is about
#: an idle machine's wall time), by item name, else by test function: the longest items
#: of the suite; only used for items the cache does not know
COST_S = {
    "test_matinv_recip[4-3]": 78.0,
    "test_fp32[div-lat18-radix2]": 77.0,
    "test_matinv_recip[4-2]": 69.0,
    "test_hil_drive_segment": 44.0,
    "test_dwt": 24.0,
    "test_fp32": 14.0,
    "test_matinv_recip": 24.0,
    "test_matinv_kalman_replay": 28.0,
    "test_matinv": 18.0,
    "test_dwt_db5_driver": 25.0,
    "test_matinv_fp_latencies": 12.0,
    "test_uart": 12.0,
    "test_system_smoke": 14.0,
    "test_uart_latency": 13.0,
    "test_matinv_overlap": 7.0,
    "test_dwt_latency": 6.0,
}
SIM_DEFAULT_S = 2.0  # any other bench
SW_DEFAULT_S = 0.5  # any other test


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--cpu-durations",
        type=int,
        default=None,
        metavar="N",
        help="list the N items that used the most CPU time (0: all), and the sum",
    )


def _cpu_s() -> float:
    me = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime


def _estimate(item: pytest.Item, cached: dict[str, float]) -> float:
    if item.nodeid in cached:
        return cached[item.nodeid]
    if item.name in COST_S:
        return COST_S[item.name]
    name = getattr(item, "originalname", None) or item.name.split("[")[0]
    if name in COST_S:
        return COST_S[name]
    return SIM_DEFAULT_S if item.nodeid.startswith("sim/") else SW_DEFAULT_S


@pytest.hookimpl(trylast=True)
def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Longest first (after every conftest has deselected what it deselects). Every
    xdist worker sorts the same items by the same cache file, so they agree."""
    cache = getattr(config, "cache", None)  # None with -p no:cacheprovider
    cached = cache.get(CACHE_KEY, {}) if cache is not None else {}
    order = {id(item): k for k, item in enumerate(items)}
    items.sort(key=lambda item: (-_estimate(item, cached), order[id(item)]))


@pytest.hookimpl(wrapper=True)
def pytest_runtest_call(item: pytest.Item) -> Iterator[None]:
    start = _cpu_s()
    try:
        return (yield)
    finally:
        item.stash[_CPU] = _cpu_s() - start


_CPU = pytest.StashKey[float]()


@pytest.hookimpl(wrapper=True)
def pytest_runtest_makereport(item: pytest.Item, call: pytest.CallInfo) -> Iterator[None]:
    report = yield
    if call.when == "call" and _CPU in item.stash:
        report.user_properties.append(("cpu_s", round(item.stash[_CPU], 2)))
    return report


def _call_reports(terminalreporter) -> list:
    reports = []
    for key in ("passed", "failed", "xfailed", "xpassed"):
        reports += [r for r in terminalreporter.stats.get(key, []) if r.when == "call"]
    return reports


def pytest_terminal_summary(terminalreporter, config: pytest.Config) -> None:
    reports = _call_reports(terminalreporter)
    cache = getattr(config, "cache", None)
    if cache is not None and not hasattr(config, "workerinput") and reports:
        # merge: a run of a few items keeps what the cache knows of the others
        cached = cache.get(CACHE_KEY, {})
        cached.update({r.nodeid: round(r.duration, 2) for r in reports})
        cache.set(CACHE_KEY, cached)
    n = config.getoption("cpu_durations", None)
    if n is None:
        return
    rows = sorted(
        ((dict(r.user_properties).get("cpu_s", 0.0), r.duration, r.nodeid) for r in reports),
        reverse=True,
    )
    terminalreporter.write_sep("=", "CPU time per item (pytest + simulator, user + system)")
    for cpu, wall, nodeid in rows if n == 0 else rows[:n]:
        terminalreporter.write_line(f"{cpu:8.1f}s cpu {wall:8.1f}s wall  {nodeid}")
    files: dict[str, list[float]] = {}
    for cpu, wall, nodeid in rows:
        total = files.setdefault(nodeid.split("::")[0], [0.0, 0.0, 0])
        total[0] += cpu
        total[1] += wall
        total[2] += 1
    terminalreporter.write_sep("-", "per file")
    for name, (cpu, wall, count) in sorted(files.items(), key=lambda kv: -kv[1][0]):
        terminalreporter.write_line(f"{cpu:8.1f}s cpu {wall:8.1f}s wall  {count:4d}  {name}")
    terminalreporter.write_line(
        f"sum over {len(rows)} items: {sum(r[0] for r in rows):.1f} s cpu, "
        f"{sum(r[1] for r in rows):.1f} s wall"
    )
