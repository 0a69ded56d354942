"""Fixtures of the navigation tests: the recorded drive (data/drive_0708 in the
repository; a missing data folder fails the tests that need it with a clear message).
Imported by the test modules: `from nav_fixtures import drive, drive_dir`."""

from pathlib import Path

import pytest

from ncu.paths import repo_root

DRIVE = repo_root() / "data" / "drive_0708"


@pytest.fixture(scope="session")
def drive_dir() -> Path:
    if not (DRIVE / "gnss_1934_sf.pos").is_file():
        pytest.fail(
            f"recorded drive not found at {DRIVE}: these tests need the reference "
            "data (data/drive_0708, see data/README.md)"
        )
    return DRIVE


@pytest.fixture(scope="session")
def drive(drive_dir):
    from ncu import data

    return data.load(drive_dir)
