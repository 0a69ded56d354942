"""pytest configuration for the cocotb benches: sim/ on the import path (harness, bfm)."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))


def pytest_collection_modifyitems(config, items):
    """Benches marked `slow` run only when asked for (`-m slow`, or any -m naming it):
    make sim deselects them, as pyproject.toml's marker says."""
    if "slow" in (config.getoption("markexpr") or ""):
        return
    slow = [i for i in items if i.get_closest_marker("slow") and "/sim/" in str(i.fspath)]
    if slow:
        config.hook.pytest_deselected(items=slow)
        items[:] = [i for i in items if i not in slow]
