"""db5 wavelet de-noiser (hdl/dwt_db5_pipeline.v): area per MAC count / median style and
the cycles measured by sim/test_dwt.py::test_dwt_latency (make latency)."""

from ncu.studies.area import AreaConfig


def _cfg(macs: int, style: int, width: int = 16, note: str = "") -> AreaConfig:
    median = "parallel" if style else "serial"
    return AreaConfig(
        f"dwt_db5 {macs} MAC {median} median D{width}",
        "dwt_db5_pipeline",
        {
            "C_WINDOW": 75,
            "C_MAX_LEVELS": 5,
            "C_DATA_WIDTH": width,
            "C_MACS": macs,
            "C_MEDIAN_STYLE": style,
        },
        note=note,
    )


AREA = [
    _cfg(1, 0, note="smallest"),
    _cfg(1, 1),
    _cfg(2, 0),
    _cfg(5, 1),
    _cfg(10, 1, note="fastest, default"),
    _cfg(1, 0, 24),
    _cfg(10, 1, 24),
]

LATENCY = {
    "title": "db5 de-noiser (dwt_db5_pipeline), one frame, no stalls, header read to status "
    "written; frame period: back to back, status word to status word",
    "match": {"core": "dwt_db5_pipeline"},
    "columns": [
        ("N", "C_WINDOW"),
        ("D", "C_DATA_WIDTH"),
        ("MACs", "C_MACS"),
        ("median", "median"),
        ("levels", "levels"),
        ("mode", "mode"),
        ("cycles", "cycles"),
        ("last sample -> first output", "cycles_after_input"),
        ("frame period", "frame_period"),
        ("speed-up vs thesis BRAM", "speedup_vs_thesis_bram"),
    ],
    "reference": "MicroBlaze C (thesis), 75 samples: 3 levels 922,296 / 199,075 / 147,829 "
    "cycles, 5 levels 1,228,636 / 273,555 / 196,361 (SRAM / cached SRAM / BRAM); "
    "goal <= 1,000 cycles (5 levels, soft, fastest configuration); floor about "
    "150 (75 words in, 75 out)",
}

#: `ncu timing`: the cycles beside Fmax are one 5-level soft-threshold frame; the
#: throughput is one frame per "frame_period" cycles (frames sent back to back: the next
#: frame is received while the previous one's later passes run)
TIMING = {
    "title": "db5 de-noiser (dwt_db5_pipeline)",
    "cycles": "cycles",
    "period": "frame_period",
    "where": {"levels": 5, "mode": "soft"},
    "fields": lambda p: {
        "C_WINDOW": p["C_WINDOW"],
        "C_DATA_WIDTH": p["C_DATA_WIDTH"],
        "C_MACS": p["C_MACS"],
        "median": "parallel" if p["C_MEDIAN_STYLE"] else "serial",
    },
    "what": "one 75-sample frame, 5 levels, soft threshold, header read to status written",
}
