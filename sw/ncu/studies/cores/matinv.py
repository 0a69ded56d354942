"""6x6 Gauss-Jordan inverse (hdl/matinv6x6.v): latency / area configurations.

STUDY_CONFIGS is the one list of configurations: `ncu area` synthesises each of them and
sim/test_matinv.py's latency bench (`make latency`) measures each of them.
"""

from __future__ import annotations

from ncu.studies.area import AreaConfig

# the arithmetic of the default configuration (matinv6x6's defaults): the binary32 units at
# their 100 MHz latencies (docs/timing.md), the dedicated reciprocal
FP_DEFAULT = {
    "C_MUL_LATENCY": 7,
    "C_ADD_LATENCY": 6,
    "C_RECIP": 1,
    "C_DIV_RADIX_BITS": 2,
    "C_DIV_LATENCY": 17,
}
# the read and operand registers in front of the lanes (hdl/matinv/matinv_lanes.v)
STAGES_DEFAULT = {"C_READ_REG": 1, "C_OPERAND_REG": 1}
# two frame buffers: the next frame is read while one computes and starts when its last
# row op is issued (docs/design.md §4.1); 1: one frame at a time
BUFFERS_DEFAULT = {"C_FRAME_BUFFERS": 2}
# reciprocal latency per radix: fp32_recip iterations + 3, fp32_div iterations + 5 (the
# registers that take each unit past 100 MHz)
_DIV = {1: {1: 30, 2: 17, 4: 10}, 0: {1: 31, 2: 18, 4: 12}}


def _cfg(pivot: int, lanes: int, radix: int = 2, **extra: int) -> dict:
    recip = extra.get("C_RECIP", FP_DEFAULT["C_RECIP"])
    return {
        "C_PIVOT": pivot,
        "C_LANES": lanes,
        **FP_DEFAULT,
        **STAGES_DEFAULT,
        **BUFFERS_DEFAULT,
        "C_DIV_RADIX_BITS": radix,
        "C_DIV_LATENCY": _DIV[recip][radix],
        **extra,
    }


#: (name, parameters, note)
STUDY_CONFIGS: list[tuple[str, dict, str]] = [
    # the smallest arithmetic: reciprocal radix 1, one frame at a time
    (
        "matinv6x6 smallest (no pivot, 1 lane, recip radix 1)",
        _cfg(0, 1, 1, C_FRAME_BUFFERS=1),
        "smallest",
    ),
    ("matinv6x6 default (no pivot, 1 lane)", _cfg(0, 1), "default"),
    (
        "matinv6x6 default, 1 frame buffer",
        _cfg(0, 1, C_FRAME_BUFFERS=1),
        "no overlap",
    ),
    ("matinv6x6 no pivot, 1 lane, fp32_div", _cfg(0, 1, C_RECIP=0), "general divider"),
    ("matinv6x6 no pivot, 1 lane, LUT RAM", _cfg(0, 1, C_MEM_STYLE=2), "no block RAM"),
    ("matinv6x6 no pivot, 2 lanes", _cfg(0, 2), ""),
    ("matinv6x6 no pivot, 2 lanes, div radix 4", _cfg(0, 2, 4), ""),
    ("matinv6x6 no pivot, 3 lanes", _cfg(0, 3), ""),
    ("matinv6x6 no pivot, 6 lanes", _cfg(0, 6), ""),
    ("matinv6x6 fastest (no pivot, 6 lanes, div radix 4)", _cfg(0, 6, 4), "fastest"),
    # the elim's product before the reciprocal (C_PRODUCT_FIRST, other rounding: the
    # model's product_first; a second multiplier per lane)
    (
        "matinv6x6 product first (no pivot, 6 lanes, div radix 4)",
        _cfg(0, 6, 4, C_PRODUCT_FIRST=1),
        "fastest, product first",
    ),
    ("matinv6x6 no pivot, 6 lanes, fp32_div radix 4", _cfg(0, 6, 4, C_RECIP=0), "general divider"),
    ("matinv6x6 pivot, 1 lane", _cfg(1, 1), ""),
    ("matinv6x6 pivot, 2 lanes", _cfg(1, 2), ""),
    ("matinv6x6 pivot, 3 lanes", _cfg(1, 3), ""),
    ("matinv6x6 pivot, 6 lanes", _cfg(1, 6), ""),
    ("matinv6x6 pivot, 6 lanes, div radix 4", _cfg(1, 6, 4), ""),
]


AREA = [AreaConfig(name, "matinv6x6", params, note=note) for name, params, note in STUDY_CONFIGS]

LATENCY = {
    "title": "6x6 inverse (matinv6x6): one frame unstalled, first input word read -> status "
    "word written (cycles)",
    "match": {"core": "matinv6x6"},
    "columns": [
        ("pivot", "C_PIVOT"),
        ("lanes", "C_LANES"),
        ("recip", "C_RECIP"),
        ("div radix", "C_DIV_RADIX_BITS"),
        ("div lat", "C_DIV_LATENCY"),
        ("mul lat", "C_MUL_LATENCY"),
        ("add lat", "C_ADD_LATENCY"),
        ("buffers", "C_FRAME_BUFFERS"),
        ("product first", "C_PRODUCT_FIRST"),
        ("cycles", "cycles"),
        ("last in -> first out", "first_out_after_last_in"),
        ("start -> last issue", "compute_cycles"),
        ("frame period", "frame_period"),
        ("x MicroBlaze BRAM", "speedup_vs_bram_microblaze"),
    ],
    "reference": "thesis, MicroBlaze software (Numerical Recipes gaussj): 50,940 (SRAM) / "
    "12,232 (SRAM + caches) / 11,021 (BRAM, 100 MHz) cycles; moving 36 words in "
    "and 37 out over a 32-bit FSL takes 72 cycles at least",
}

#: `ncu timing`: the cycles beside Fmax are one frame, first word in to status out; the
#: throughput is one frame per "frame_period" cycles (frames sent back to back; with two
#: frame buffers the next frame starts when one has issued its last row op)
TIMING = {
    "title": "6x6 inverse (matinv6x6)",
    "cycles": "cycles",
    "period": "frame_period",
    "what": "one frame unstalled, first input word read -> status word written",
    # every figure records C_PRODUCT_FIRST; a configuration without it has 0
    "fields": lambda params: {"C_PRODUCT_FIRST": 0, **params},
}
