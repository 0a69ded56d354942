"""pytest configuration for the software tests: tests marked `slow` run only when asked
for (`-m slow`, or any -m naming it), as pyproject.toml's marker says (sim/conftest.py
does the same for the benches)."""


def pytest_collection_modifyitems(config, items):
    if "slow" in (config.getoption("markexpr") or ""):
        return
    slow = [i for i in items if i.get_closest_marker("slow") and "/sw/tests/" in str(i.fspath)]
    if slow:
        config.hook.pytest_deselected(items=slow)
        items[:] = [i for i in items if i not in slow]
