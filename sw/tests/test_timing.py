"""`ncu timing` without place and route: nextpnr report parsing, the harness, the cell
counts, the seed summary, the matching of latency figures and the report table."""

import json
from dataclasses import dataclass

import pytest

from ncu.studies import timing
from ncu.studies.area import AreaConfig


def _step(kind, cell, port, delay, to_cell=None, to_port=None):
    return {
        "type": kind,
        "delay": delay,
        "from": {"cell": cell, "port": port, "loc": [1, 1]},
        "to": {"cell": to_cell or cell, "port": to_port or port, "loc": [1, 2]},
    }


def _report(fmax: dict, path_clock: str = "clk") -> dict:
    steps = [
        _step("clk-to-q", "u_core.u_sb.out_q_TRELLIS_FF_Q_96", "Q", 0.5),
        _step("routing", "u_core.u_sb.out_q_TRELLIS_FF_Q_96", "Q", 0.8, "u_core.x_LUT4_Z", "A"),
        _step("logic", "u_core.x_LUT4_Z", "A", 0.25, "u_core.x_LUT4_Z", "Z"),
        _step(
            "routing", "u_core.x_LUT4_Z", "Z", 1.0, "u_core.u_round.r_round_up_TRELLIS_FF_Q", "M"
        ),
        _step("setup", "u_core.u_round.r_round_up_TRELLIS_FF_Q", "M", 0.0),
    ]
    return {
        "fmax": {k: {"achieved": v, "constraint": 125} for k, v in fmax.items()},
        "critical_paths": [
            {"from": f"posedge {path_clock}", "to": f"posedge {path_clock}", "path": steps}
        ],
        "utilization": {
            "TRELLIS_COMB": {"available": 83640, "used": 830},
            "TRELLIS_FF": {"available": 83640, "used": 258},
            "MULT18X18D": {"available": 156, "used": 4},
        },
    }


def test_parse_report_fmax_path_and_utilisation():
    r = timing.parse_report(_report({"clk": 64.18}))
    assert r["clock"] == "clk" and r["fmax_mhz"] == pytest.approx(64.18)
    assert r["start"] == "u_core.u_sb.out_q"
    assert r["end"] == "u_core.u_round.r_round_up.M"
    assert r["path_ns"] == pytest.approx(2.55)
    assert r["logic_ns"] == pytest.approx(0.75) and r["routing_ns"] == pytest.approx(1.8)
    assert r["cells_on_path"] == 1
    assert r["used_TRELLIS_COMB"] == 830 and r["used_MULT18X18D"] == 4


def test_parse_report_takes_the_slowest_clock_and_rejects_no_clock():
    r = timing.parse_report(_report({"fast": 300.0, "slow": 90.0}, path_clock="slow"))
    assert r["clock"] == "slow" and r["fmax_mhz"] == 90.0 and "start" in r
    with pytest.raises(ValueError):
        timing.parse_report({"fmax": {}, "critical_paths": []})


def test_short_cell_names():
    assert timing.short_cell("u_core.result_q_TRELLIS_FF_Q_6") == "u_core.result_q"
    assert timing.short_cell("a.b_CCU2C_S0$CCU2_COMB0") == "a.b"
    assert timing.short_cell("plain") == "plain"


def test_summarise_median_best_and_median_path():
    runs = [
        {"seed": 1, "fmax_mhz": 100.0, "start": "a", "used_TRELLIS_COMB": 10},
        {"seed": 2, "fmax_mhz": 120.0, "start": "b", "used_TRELLIS_COMB": 11},
        {"seed": 3, "fmax_mhz": 90.0, "start": "c", "used_TRELLIS_COMB": 12},
    ]
    s = timing.summarise(runs)
    assert s["fmax_median"] == 100.0 and s["fmax_best"] == 120.0
    assert s["fmax_seeds"] == [100.0, 120.0, 90.0]
    assert s["critical"]["seed"] == 1 and s["critical"]["start"] == "a" and s["comb"] == 10
    with pytest.raises(ValueError):
        timing.summarise([])


def test_count_cells_separates_the_harness():
    cells = {
        "u_core.a_TRELLIS_FF_Q": {"type": "TRELLIS_FF"},
        "u_core.b_TRELLIS_FF_Q_1": {"type": "TRELLIS_FF"},
        "in_a_TRELLIS_FF_Q": {"type": "TRELLIS_FF"},
        "u_core.l": {"type": "LUT4"},
        "u_core.c": {"type": "CCU2C"},
        "u_core.m": {"type": "MULT18X18D"},
        "u_core.r": {"type": "DP16KD"},
    }
    c = timing.count_cells({"modules": {"top": {"cells": cells}}}, "top")
    assert c == {
        "lut4": 1,
        "ccu2c": 1,
        "ff": 2,
        "harness_ff": 1,
        "mult18": 1,
        "bram": 1,
        "lutram": 0,
    }


def test_wrapper_registers_every_port_but_the_clock():
    ports = {"clk": ("input", 1), "in_a": ("input", 32), "out_valid": ("output", 1)}
    v = timing.wrapper("fp32_mul", {"C_LATENCY": 4}, ports)
    assert "module ncu_timing_top (input wire clk," in v
    assert (
        "fp32_mul #(.C_LATENCY(4)) u_core (.clk(clk), .in_a(ncu_wrap_in_a), "
        ".out_valid(ncu_wrap_out_valid_w));" in v
    )
    assert "always @(posedge clk) ncu_wrap_in_a <= in_a;" in v
    assert "always @(posedge clk) ncu_wrap_out_valid <= ncu_wrap_out_valid_w;" in v
    assert timing.clock_port({"FSL_Clk": ("input", 1), "x": ("input", 1)}) == "FSL_Clk"
    with pytest.raises(RuntimeError):
        timing.clock_port({"x": ("input", 1)})


FP_LATENCY = {"match": {"core": "fp32"}}
FP_TIMING = {"cycles": "latency_cycles", "unit_is_top": True}


def _result(name, fmax):
    return {
        "name": name,
        "fmax_median": fmax,
        "fmax_best": fmax + 1,
        "lut4": 5,
        "ccu2c": 1,
        "comb": 7,
        "ff": 3,
        "mult18": 4,
        "bram": 0,
        "critical": {
            "start": "a",
            "end": "b.D",
            "cells_on_path": 3,
            "logic_ns": 1.0,
            "routing_ns": 2.0,
        },
    }


def test_rows_match_figures_by_unit_and_parameters():
    mul4 = AreaConfig("fp32_mul latency 4", "fp", unit="fp32_mul", parameters={"C_LATENCY": 4})
    add4 = AreaConfig(
        "fp32_addsub latency 4", "fp", unit="fp32_addsub", parameters={"C_LATENCY": 4}
    )
    div = AreaConfig(
        "fp32_div radix 2 latency 16",
        "fp",
        unit="fp32_div",
        parameters={"C_RADIX_BITS": 2, "C_LATENCY": 16},
    )
    figs = [
        {"core": "fp32", "unit": "fp32_addsub", "C_LATENCY": 4, "latency_cycles": 44},
        {"core": "fp32", "unit": "fp32_mul", "C_LATENCY": 5, "latency_cycles": 55},
        {"core": "fp32", "unit": "fp32_mul", "C_LATENCY": 4, "latency_cycles": 4},
        {"core": "other", "unit": "fp32_div", "C_LATENCY": 16, "latency_cycles": 1},
    ]
    rows = timing.rows(
        [_result(mul4.name, 125.0), _result(add4.name, 100.0), _result(div.name, 50.0)],
        [mul4, add4, div],
        FP_LATENCY,
        FP_TIMING,
        figs,
    )
    col = {k: i for i, (_, k) in enumerate(timing.COLUMNS)}
    assert [r[col["cycles"]] for r in rows] == [4, 44, None]
    assert rows[0][col["latency_ns"]] == 32.0  # 4 clocks at 125 MHz
    assert rows[1][col["latency_ns"]] == 440.0
    assert rows[2][col["latency_ns"]] is None
    assert rows[0][col["path"]] == "a -> b.D (3 cells, 1.0 ns logic + 2.0 ns routing)"
    # a configuration without a result has no row
    assert len(timing.rows([], [mul4], FP_LATENCY, FP_TIMING, figs)) == 0


def test_figure_fields_map_parameters():
    cfg = AreaConfig("d", "dwt", unit="dwt", parameters={"C_MACS": 1, "C_MEDIAN_STYLE": 1})
    spec = {
        "cycles": "cycles",
        "where": {"levels": 5},
        "fields": lambda p: {
            "C_MACS": p["C_MACS"],
            "median": "parallel" if p["C_MEDIAN_STYLE"] else "serial",
        },
    }
    figs = [
        {"core": "d", "C_MACS": 1, "median": "serial", "levels": 5, "cycles": 9},
        {"core": "d", "C_MACS": 1, "median": "parallel", "levels": 3, "cycles": 8},
        {"core": "d", "C_MACS": 1, "median": "parallel", "levels": 5, "cycles": 7},
    ]
    assert timing.figure_for(cfg, {"match": {"core": "d"}}, spec, figs)["cycles"] == 7
    assert timing.figure_for(cfg, {"match": {"core": "x"}}, spec, figs) is None


def test_sections_tables_and_microblaze_times(tmp_path, monkeypatch):
    monkeypatch.setenv("NCU_ROOT", str(tmp_path))
    out = timing.sections([_result("fp32_mul latency 4", 125.0)], markdown=True)
    text = "\n\n".join(out)
    assert "## binary32 cores (hdl/fp)" in text
    assert "| fp32_mul latency 4 |" in text.replace("  ", " ").replace("| ", "| ")
    # MicroBlaze: 11,021 cycles at 50 MHz are 220.42 us
    assert any("11,021" in line and "220" in line for line in text.splitlines())
    assert timing.microblaze_rows()[0] == ["6x6 inversion", "SRAM", 50_940, 1018.8]


@dataclass
class _Config:
    """Duck-typed AreaConfig with explicit sources (no manifest)."""

    name: str
    top: str
    sources: list
    parameters: dict


def test_cache_roundtrip(tmp_path, monkeypatch):
    monkeypatch.setenv("NCU_ROOT", str(tmp_path))
    (tmp_path / "a.v").write_text("module a; endmodule\n")
    cfg = _Config("a one", "a", [tmp_path / "a.v"], {"P": 1})
    assert timing.cached(cfg) is None
    path = timing.cache_path(cfg)
    path.parent.mkdir(parents=True)
    path.write_text(json.dumps({"fingerprint": timing.fingerprint(cfg), "x": 1}))
    assert timing.cached(cfg)["x"] == 1
    (tmp_path / "a.v").write_text("module a; wire w; endmodule\n")  # source changed
    assert timing.cached(cfg) is None
