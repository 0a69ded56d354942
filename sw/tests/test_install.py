"""The `ncu` package installed as a user installs it (not editable, no checkout beside
it): the navigation runs, and the development studies that need the repository's HDL
say so instead of failing obscurely."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from ncu.paths import repo_root


@pytest.fixture(scope="module")
def installed(tmp_path_factory: pytest.TempPathFactory) -> Path:
    target = tmp_path_factory.mktemp("site")
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "install",
            "-q",
            "--no-deps",
            "--no-build-isolation",
            "--disable-pip-version-check",
            "--target",
            str(target),
            str(repo_root()),
        ],
        check=True,
        capture_output=True,
    )
    assert (target / "ncu" / "__init__.py").is_file()
    assert not (target / "ncu" / "hdl").exists()
    return target


def _ncu(site: Path, cwd: Path, *args: str) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if k not in ("NCU_ROOT", "PYTHONPATH")}
    env["PYTHONPATH"] = str(site)
    # -P: the working directory is not put on sys.path; -I would drop PYTHONPATH too
    return subprocess.run(
        [sys.executable, "-P", "-m", "ncu", *args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )


def test_installed_package_navigates(installed: Path, tmp_path: Path) -> None:
    proc = _ncu(installed, tmp_path, "nav", "--scenario", "kingston", "--out", "run")
    assert proc.returncode == 0, proc.stderr[-3000:]
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["outages"] and summary["mean_max_horizontal_error_m"] < 20.0
    probe = subprocess.run(
        [sys.executable, "-P", "-c", "import ncu; print(ncu.__file__)"],
        cwd=tmp_path,
        env={**os.environ, "PYTHONPATH": str(installed)},
        capture_output=True,
        text=True,
        check=True,
    )
    assert Path(probe.stdout.strip()).is_relative_to(installed)


def test_installed_package_names_missing_hdl(installed: Path, tmp_path: Path) -> None:
    proc = _ncu(installed, tmp_path, "area", "--only", "fsl_if depth 16")
    assert proc.returncode != 0
    assert "repository checkout" in proc.stderr and "Traceback" not in proc.stderr, proc.stderr
