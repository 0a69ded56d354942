"""The EDK pcores (pcores/<core>_v1_00_a) cannot drift from the RTL and the manifests:

- every PORT line of the .mpd is a port of the Verilog top with the same direction and
  vector range, in the same order, and every port has one; every PARAMETER line is a
  parameter of the top with the same default (evaluated) and type, and every parameter
  has one;
- the bus interfaces are those of the core (FSL: SFSL slave + MFSL master; OPB: SOPB
  slave), and every PORT's BUS names one of them;
- the .pao lists the manifest's files in its order, and hdl/verilog/ links exactly those
  files (`python -m ncu.pcore` rewrites both).
"""

from __future__ import annotations

import re

import pytest

from ncu import hdlheader, manifest, pcore

BUSES = {
    "matinv6x6": {"SFSL": "SLAVE", "MFSL": "MASTER"},
    "dwt_db5_pipeline": {"SFSL": "SLAVE", "MFSL": "MASTER"},
    "opb_uart_buffered": {"SOPB": "SLAVE"},
}


def _top(core: str) -> hdlheader.ModuleHeader:
    name = manifest.toplevel(core, "default")
    src = next(p for p in manifest.files(core, "default") if p.stem == name)
    return hdlheader.read(src, name)


@pytest.mark.parametrize("core", pcore.CORES)
def test_mpd_ports(core: str) -> None:
    top = _top(core)
    lines = pcore.read_mpd(pcore.mpd_path(core))
    begin = re.search(r"^BEGIN\s+(\w+)", pcore.mpd_path(core).read_text(), re.M)
    assert begin and begin.group(1) == top.name
    ports = [ln for ln in lines if ln.kind == "PORT"]
    assert [p.name for p in ports] == [p.name for p in top.ports], "PORT lines vs Verilog ports"
    for line, port in zip(ports, top.ports, strict=True):
        assert (
            line.attrs.get("DIR") == {"input": "I", "output": "O", "inout": "IO"}[port.direction]
        ), f"{port.name}: DIR {line.attrs.get('DIR')} vs {port.direction}"
        vec = f"[{port.msb}:{port.lsb}]" if port.msb is not None else None
        assert line.attrs.get("VEC") == vec, f"{port.name}: VEC {line.attrs.get('VEC')} vs {vec}"


@pytest.mark.parametrize("core", pcore.CORES)
def test_mpd_parameters(core: str) -> None:
    top = _top(core)
    params = [ln for ln in pcore.read_mpd(pcore.mpd_path(core)) if ln.kind == "PARAMETER"]
    assert [p.name for p in params] == [p.name for p in top.parameters]
    for line, par in zip(params, top.parameters, strict=True):
        assert int(line.value, 0) == top.value(par.name), (
            f"{par.name}: mpd {line.value}, Verilog default {par.default}"
        )
        dt = "INTEGER" if par.kind == "integer" else "STD_LOGIC_VECTOR"
        assert line.attrs.get("DT", "").upper() == dt, f"{par.name}: DT {line.attrs.get('DT')}"


@pytest.mark.parametrize("core", pcore.CORES)
def test_mpd_bus_interfaces(core: str) -> None:
    lines = pcore.read_mpd(pcore.mpd_path(core))
    buses = {ln.name: ln.attrs.get("BUS_TYPE") for ln in lines if ln.kind == "BUS_INTERFACE"}
    assert buses == BUSES[core]
    for ln in lines:
        if ln.kind in ("PORT", "PARAMETER") and "BUS" in ln.attrs:
            assert set(ln.attrs["BUS"].split(":")) <= set(buses), f"{ln.name}: BUS {ln.attrs}"
    bused = [ln for ln in lines if ln.kind == "PORT" and "BUS" in ln.attrs]
    assert bused, "no port is on a bus"


@pytest.mark.parametrize("core", pcore.CORES)
def test_pao_and_sources(core: str) -> None:
    assert pcore.pao_path(core).read_text() == pcore.pao_text(core), (
        "the .pao is stale: run `python -m ncu.pcore`"
    )
    files = manifest.files(core, "default")
    vdir = pcore.pcore_dir(core) / "hdl" / "verilog"
    assert sorted(p.name for p in vdir.iterdir()) == sorted(p.name for p in files)
    assert len({p.name for p in files}) == len(files), "two sources with one file name"
    for p in files:
        assert (vdir / p.name).resolve() == p.resolve(), f"{p.name} links elsewhere"
