"""The study helpers: area counting rules, logic-depth analysis, tables, figures, CLI."""

import json

import pytest

from ncu import cli
from ncu.studies import area, figures
from ncu.studies.tables import table


def test_count_cells_weights_lut_ram():
    stat = {
        "LUT4": 10,
        "LUT2": 3,
        "INV": 1,
        "RAM16X1D": 4,
        "FDRE": 7,
        "FDCE": 2,
        "MULT18X18S": 1,
        "RAMB16_S36_S36": 2,
        "MUXF5": 9,
    }
    c = area.count_cells(stat)
    assert c == {"luts": 10 + 3 + 1 + 8, "ffs": 9, "mult18": 1, "bram": 2, "lutram_luts": 8}


def _cell(t, ins, outs):
    dirs = {**{p: "input" for p in ins}, **{p: "output" for p in outs}}
    return {"type": t, "port_directions": dirs, "connections": {**ins, **outs}}


def test_logic_levels_counts_luts_between_registers():
    # FD -> LUT -> MUXCY -> LUT -> LUT -> FD, and a MULT18X18 in a side path
    cells = {
        "ff1": _cell("FDRE", {"D": [9]}, {"Q": [1]}),
        "l1": _cell("LUT4", {"I0": [1]}, {"O": [2]}),
        "c1": _cell("MUXCY", {"S": [2]}, {"O": [3]}),
        "l2": _cell("LUT2", {"I0": [3]}, {"O": [4]}),
        "l3": _cell("LUT3", {"I0": [4]}, {"O": [5]}),
        "ff2": _cell("FDRE", {"D": [5]}, {"Q": [6]}),
        "m": _cell("MULT18X18", {"A": [6]}, {"P": [7]}),
        "l4": _cell("LUT1", {"I0": [7]}, {"O": [9]}),
    }
    assert area.logic_levels({"cells": cells}) == (3, 0)
    cells["l5"] = _cell("LUT1", {"I0": [9]}, {"O": [10]})
    cells["l6"] = _cell("LUT1", {"I0": [10]}, {"O": [11]})
    cells["l7"] = _cell("LUT1", {"I0": [11]}, {"O": [12]})
    assert area.logic_levels({"cells": cells}) == (5, 1)  # MULT + l4..l7


def test_table_aligns_and_formats():
    out = table(["a", "bb"], [[1234, 0.5], [None, "x"]])
    lines = out.splitlines()
    assert lines[2].split() == ["1,234", "0.5"] and lines[3].split() == ["-", "x"]
    md = table(["a"], [[1]], markdown=True)
    assert md.splitlines()[0] == "| a |"


def test_figures_roundtrip(tmp_path, monkeypatch):
    monkeypatch.setenv("NCU_ROOT", str(tmp_path))
    figures.record("x", {"core": "c", "cycles": 12})
    assert json.loads((tmp_path / "build/figures/x.json").read_text())["cycles"] == 12
    assert figures.load_all() == [{"name": "x", "core": "c", "cycles": 12}]


def test_cli_help_and_unknown_command(capsys):
    with pytest.raises(SystemExit) as e:
        cli.main(["--help"])
    assert e.value.code == 0
    assert "latency" in capsys.readouterr().out
    with pytest.raises(SystemExit) as e:
        cli.main(["no-such-command"])
    assert e.value.code == 2


def test_every_area_config_names_existing_sources():
    configs = area.all_configs()
    assert configs
    for cfg in configs:
        assert cfg.sources, cfg.name
        for src in cfg.sources:
            assert src.is_file(), f"{cfg.name}: {src} missing"
        assert any(f"module {cfg.top}" in src.read_text() for src in cfg.sources), cfg.name
