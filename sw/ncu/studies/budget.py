"""The per-epoch budget of the NCU (`make report`): how many clock cycles of a
navigation epoch the hardware cores, the FSL transfers and the UART take, next to the
thesis' MicroBlaze cycle counts for the same work, and what the software part would
still need on the MicroBlaze.

Sources, all read when the report is made:
  - the cores' cycles: the hardware-in-the-loop runs of sim/test_system.py
    (build/system/hil_*.json: every 6x6 inverse and every de-noised window of a real
    navigation, cycles per frame from the processor's first put to its last get,
    split into put, compute and get; OPB cycles per record written);
  - the thesis' MicroBlaze cycles per call: the table of docs/design.md §6 (config 3,
    program and data in block RAM, the fastest);
  - Fmax: the post-route result of `make timing` for ncu_top with its default
    parameters (build/timing/) when present and up to date; else only 50 MHz.

The epoch is one IMU sample (75 Hz as the thesis, 100 Hz as data/drive_0708). The
budget is the worst epoch: the one in which a GNSS update (one 6x6 inverse) and the end
of a de-noising window (six frames, levels as ncu.nav.THESIS_LEVELS) fall together,
and a navigation record (ncu.navrecord) is written. The software part is the Kalman
filter iteration without its 6x6 inverse (the 15x15 products) plus the 3D
mechanization, by the thesis' table.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from ncu.nav.config import THESIS_LEVELS
from ncu.navrecord import NAV_RECORD_BYTES
from ncu.paths import build_dir, repo_root

RATES_HZ = (75.0, 100.0)
BASE_CLOCK_MHZ = 50.0
THESIS_CONFIG = 2  # column of the §6 table: 0 SRAM, 1 SRAM + cache, 2 BRAM
THESIS_ROWS = {
    "6x6 inversion": "inverse",
    "one 15-state KF iteration": "kf",
    "3D mechanization": "mech",
    "DWT de-noise, 75 samples, 3 levels": "dwt3",
    "DWT de-noise, 75 samples, 5 levels": "dwt5",
}
#: preferred hardware run: the thesis scenario, else the drive segment of make sim
RUNS = ("hil_kingston", "hil_drive_segment")


def thesis_cycles(design: Path | None = None) -> dict[str, int]:
    """The MicroBlaze cycles per call of docs/design.md §6 (THESIS_CONFIG column)."""
    path = design or repo_root() / "docs" / "design.md"
    text = path.read_text()
    sec = text[text.index("## 6.") :]
    sec = sec[: sec.index("\n## ", 5)]
    out = {}
    for line in sec.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if cells and cells[0] in THESIS_ROWS:
            out[THESIS_ROWS[cells[0]]] = int(cells[1 + THESIS_CONFIG].replace(",", ""))
    missing = set(THESIS_ROWS.values()) - set(out)
    if missing:
        raise ValueError(f"{path}: §6 table lacks {sorted(missing)}")
    return out


def hil_run() -> tuple[str, dict[str, Any]] | None:
    """(name, accounting) of the first hardware run present in build/system/."""
    for name in RUNS:
        path = build_dir() / "system" / f"{name}.json"
        if path.exists():
            return name, json.loads(path.read_text())
    return None


def fmax_mhz() -> tuple[float, str] | None:
    """The system's post-route Fmax: the median over the seeds of `ncu timing`'s result
    for ncu_top with its default parameters (build/timing/, up to date with the sources),
    and its critical path; None when `make timing` has not measured it."""
    from ncu.studies import timing
    from ncu.studies.cores.system import TIMING_CONFIGS

    r = timing.cached(TIMING_CONFIGS[0])
    if r is None:
        return None
    crit = r.get("critical") or {}
    return float(r["fmax_median"]), f"{crit.get('start')} -> {crit.get('end')}"


def epoch_work(acc: dict[str, Any], thesis: dict[str, int]) -> dict[str, float]:
    """Cycles of the worst epoch, by part, from a hardware run's accounting."""
    mi, dw, opb, uart = acc["matinv"], acc["dwt"], acc["opb"], acc["uart"]
    frames = len([v for v in THESIS_LEVELS.values() if v])
    per = {
        k: {p: d[p] / d["frames"] for p in ("compute", "put", "get")}
        for k, d in (("matinv", mi), ("dwt", dw))
    }
    record_opb = opb["cycles"] / max(uart["records"], 1)
    n3 = sum(1 for v in THESIS_LEVELS.values() if v == 3)
    n5 = sum(1 for v in THESIS_LEVELS.values() if v == 5)
    return {
        "hw_matinv": per["matinv"]["compute"],
        "hw_dwt": frames * per["dwt"]["compute"],
        "fsl": per["matinv"]["put"]
        + per["matinv"]["get"]
        + frames * (per["dwt"]["put"] + per["dwt"]["get"]),
        "uart_opb": record_opb,
        "sw": thesis["kf"] - thesis["inverse"] + thesis["mech"],
        "mb_inverse": thesis["inverse"],
        "mb_dwt": n3 * thesis["dwt3"] + n5 * thesis["dwt5"],
    }


def budget_rows(work: dict[str, float], clocks: list[tuple[str, float]]) -> list[list]:
    rows = []
    for rate in RATES_HZ:
        for label, mhz in clocks:
            epoch = mhz * 1e6 / rate
            hw = work["hw_matinv"] + work["hw_dwt"]
            ncu = hw + work["fsl"] + work["uart_opb"] + work["sw"]
            mb = work["mb_inverse"] + work["mb_dwt"] + work["sw"]
            rows.append(
                [
                    f"{rate:g} Hz",
                    label,
                    f"{epoch:,.0f}",
                    f"{work['hw_matinv']:,.0f}",
                    f"{work['hw_dwt']:,.0f}",
                    f"{work['fsl']:,.0f}",
                    f"{work['uart_opb']:,.0f}",
                    f"{work['sw']:,.0f}",
                    f"{100 * ncu / epoch:.1f}%",
                    f"{work['mb_inverse']:,.0f}",
                    f"{work['mb_dwt']:,.0f}",
                    f"{100 * mb / epoch:.1f}%",
                ]
            )
    return rows


BUDGET_COLUMNS = [
    "IMU rate",
    "clock",
    "cycles per epoch",
    "matinv6x6",
    "dwt (6 windows)",
    "FSL put/get",
    "UART (OPB writes)",
    "software on MicroBlaze",
    "NCU total",
    "thesis: 6x6 inverse on MicroBlaze",
    "thesis: 6 windows on MicroBlaze",
    "MicroBlaze only, total",
]


def clocks() -> tuple[list[tuple[str, float]], str]:
    out = [(f"{BASE_CLOCK_MHZ:g} MHz", BASE_CLOCK_MHZ)]
    f = fmax_mhz()
    if f is None:
        return out, (
            "Fmax: build/timing/ has no post-route results (`make timing`): the "
            "budget is at 50 MHz only."
        )
    out.append((f"Fmax {f[0]:.1f} MHz", f[0]))
    return out, (
        f"Fmax: {f[0]:.1f} MHz post-route (ncu_top, median of seeds, build/timing/); "
        f"critical path {f[1]}."
    )


def figure(work: dict[str, float], clock_list: list[tuple[str, float]], path: Path) -> Path:
    """Stacked bars of the worst epoch, % of the epoch, per (rate, clock): the NCU
    (cores, FSL, UART, software) next to the MicroBlaze alone."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    labels, ncu_parts, mb_parts = [], [], []
    for rate in RATES_HZ:
        for label, mhz in clock_list:
            epoch = mhz * 1e6 / rate
            labels.append(f"{rate:g} Hz\n{label}")
            ncu_parts.append(
                [100 * work[k] / epoch for k in ("hw_matinv", "hw_dwt", "fsl", "uart_opb", "sw")]
            )
            mb_parts.append([100 * work[k] / epoch for k in ("mb_inverse", "mb_dwt", "sw")])
    fig, (ax, ax2) = plt.subplots(
        1, 2, figsize=(1.9 * len(labels) + 7, 4.5), gridspec_kw={"width_ratios": [3, 2]}
    )
    x = range(len(labels))
    width = 0.38
    names: list[str | None] = [
        "matinv6x6",
        "dwt_db5_pipeline",
        "FSL put/get",
        "UART (OPB)",
        "software",
    ]
    colors = ["tab:blue", "tab:cyan", "tab:orange", "tab:green", "tab:gray"]
    bottom = [0.0] * len(labels)
    for j, (name, c) in enumerate(zip(names, colors, strict=True)):
        vals = [p[j] for p in ncu_parts]
        ax.bar([i - width / 2 for i in x], vals, width, bottom=bottom, color=c, label=name)
        bottom = [b + v for b, v in zip(bottom, vals, strict=True)]
    bottom = [0.0] * len(labels)
    for j, (name, c) in enumerate(
        zip(
            ["6x6 inverse (MicroBlaze)", "DWT (MicroBlaze)", None],
            ["tab:red", "tab:purple", "tab:gray"],
            strict=True,
        )
    ):
        vals = [p[j] for p in mb_parts]
        ax.bar(
            [i + width / 2 for i in x],
            vals,
            width,
            bottom=bottom,
            color=c,
            label=name,
            hatch="//" if name else None,
        )
        bottom = [b + v for b, v in zip(bottom, vals, strict=True)]
    ax.axhline(100, color="k", lw=0.8, ls="--")
    ax.set_xticks(list(x), labels)
    ax.set_ylabel("% of the epoch (worst epoch)")
    ax.set_title("NCU (left) and MicroBlaze alone (right, thesis cycles)")
    ax.legend(fontsize=7, loc="upper left")
    # the same work in cycles, log scale: the cores' parts are under 1 % of the epoch
    parts = ["6x6 inverse", "6 DWT windows", "FSL put/get", "record (OPB)"]
    hw = [work["hw_matinv"], work["hw_dwt"], work["fsl"], work["uart_opb"]]
    mb = [work["mb_inverse"], work["mb_dwt"], 0.0, 0.0]
    xs = range(len(parts))
    ax2.bar([i - 0.2 for i in xs], hw, 0.4, color="tab:blue", label="NCU cores (simulated)")
    ax2.bar(
        [i + 0.2 for i in xs],
        [v if v else float("nan") for v in mb],
        0.4,
        color="tab:purple",
        hatch="//",
        label="MicroBlaze (thesis)",
    )
    ax2.set_yscale("log")
    ax2.set_xticks(list(xs), parts, fontsize=8)
    ax2.set_ylabel("cycles in the worst epoch")
    ax2.set_title("the hardware's part, in cycles")
    ax2.legend(fontsize=7)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def sections(markdown: bool = True) -> list[str]:
    """The report's budget section (and its figure, written to build/budget_epoch.png)."""
    from ncu.studies.tables import table

    run = hil_run()
    if run is None:
        return [
            "No hardware-in-the-loop run in build/system/: run `make test "
            "ARGS='sim/test_system.py'` (the drive segment) or with `-m slow` "
            "(kingston) first."
        ]
    name, acc = run
    thesis = thesis_cycles()
    work = epoch_work(acc, thesis)
    clock_list, clock_note = clocks()
    png = figure(work, clock_list, build_dir() / "budget_epoch.png")
    job = acc.get("job", {})
    mi, dw = acc["matinv"], acc["dwt"]
    mi_fps, dw_fps = 50e6 / (mi["cycles"] / mi["frames"]), 50e6 / (dw["cycles"] / dw["frames"])
    text = [
        f"Measured in `{name}` (sim/test_system.py: {job.get('data', '?')}, "
        f"{acc['epochs']:,} epochs, {mi['frames']} inverses and {dw['frames']} windows "
        f"through the cores, {acc['uart']['records']:,} records): matinv6x6 "
        f"{mi['cycles'] / mi['frames']:,.1f} cycles per frame (put "
        f"{mi['put'] / mi['frames']:.1f}, compute {mi['compute'] / mi['frames']:.1f}, get "
        f"{mi['get'] / mi['frames']:.1f}); dwt_db5_pipeline {dw['cycles'] / dw['frames']:,.1f} "
        f"(put {dw['put'] / dw['frames']:.1f}, compute {dw['compute'] / dw['frames']:.1f}, get "
        f"{dw['get'] / dw['frames']:.1f}), mean over its 3- and 5-level windows; "
        f"{acc['opb']['cycles'] / max(acc['uart']['records'], 1):.1f} OPB cycles per "
        f"{NAV_RECORD_BYTES}-byte record (its TX writes and the TX_OCC reads). "
        "Thesis: docs/design.md §6, config 3 (BRAM). "
        f"{clock_note}",
        "Worst epoch: a GNSS update (one 6x6 inverse), the end of a de-noising window (six "
        "frames, levels " + ", ".join(f"{k} {v}" for k, v in THESIS_LEVELS.items()) + ") and "
        "a navigation record. Software on MicroBlaze = thesis KF iteration minus its 6x6 "
        "inverse (the 15x15 products) plus the 3D mechanization.",
        table(BUDGET_COLUMNS, budget_rows(work, clock_list), markdown=markdown),
        "Throughput, back to back as the cores are now (frames per second at 50 MHz, from "
        f"the processor's frame time above): matinv6x6 {mi_fps:,.0f}, dwt_db5_pipeline "
        f"{dw_fps:,.0f}. Not done: matinv6x6 accepting the next frame while one computes. "
        "dwt_db5_pipeline overlaps a frame's reception with its level-1 analysis and "
        "receives the next frame while the later passes run; its back-to-back frame "
        "period is in the latency table (`make latency`); the navigator here sends a "
        "window only once it has read the previous one's answer.",
        f"![epoch budget]({png.name})",
    ]
    return text
