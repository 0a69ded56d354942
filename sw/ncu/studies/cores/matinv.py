"""6x6 Gauss-Jordan inverse (hdl/matinv6x6.v): latency / area configurations.

STUDY_CONFIGS is the one list of configurations: `ncu area` synthesises each of them and
sim/test_matinv.py's latency bench (`make latency`) measures each of them.
"""

from __future__ import annotations

from ncu.studies.area import AreaConfig

# the arithmetic of the default configuration: hdl/fp defaults, the dedicated reciprocal
FP_DEFAULT = {
    "C_MUL_LATENCY": 4,
    "C_ADD_LATENCY": 5,
    "C_RECIP": 1,
    "C_DIV_RADIX_BITS": 2,
    "C_DIV_LATENCY": 16,
}
# the read and operand registers in front of the lanes (hdl/matinv/matinv_lanes.v)
STAGES_DEFAULT = {"C_READ_REG": 1, "C_OPERAND_REG": 1}
_DIV = {1: 29, 2: 16, 4: 9}  # reciprocal latency per radix (valid for both units)


def _cfg(pivot: int, lanes: int, radix: int = 2, **extra: int) -> dict:
    return {
        "C_PIVOT": pivot,
        "C_LANES": lanes,
        **FP_DEFAULT,
        **STAGES_DEFAULT,
        "C_DIV_RADIX_BITS": radix,
        "C_DIV_LATENCY": _DIV[radix],
        **extra,
    }


#: (name, parameters, note)
STUDY_CONFIGS: list[tuple[str, dict, str]] = [
    # the smallest arithmetic: fp32_addsub latency 6 (hdl/fp study), reciprocal radix 1
    (
        "matinv6x6 smallest (no pivot, 1 lane, add latency 6, recip radix 1)",
        _cfg(0, 1, 1, C_ADD_LATENCY=6),
        "smallest",
    ),
    ("matinv6x6 no pivot, 1 lane", _cfg(0, 1), "default"),
    ("matinv6x6 no pivot, 1 lane, fp32_div", _cfg(0, 1, C_RECIP=0), "general divider"),
    ("matinv6x6 no pivot, 1 lane, LUT RAM", _cfg(0, 1, C_MEM_STYLE=2), "no block RAM"),
    ("matinv6x6 no pivot, 2 lanes", _cfg(0, 2), ""),
    ("matinv6x6 no pivot, 2 lanes, div radix 4", _cfg(0, 2, 4), ""),
    ("matinv6x6 no pivot, 3 lanes", _cfg(0, 3), ""),
    ("matinv6x6 no pivot, 6 lanes", _cfg(0, 6), ""),
    ("matinv6x6 fastest (no pivot, 6 lanes, div radix 4)", _cfg(0, 6, 4), "fastest"),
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
        ("cycles", "cycles"),
        ("last in -> first out", "first_out_after_last_in"),
        ("frame period", "frame_period"),
        ("x MicroBlaze BRAM", "speedup_vs_bram_microblaze"),
    ],
    "reference": "thesis, MicroBlaze software (Numerical Recipes gaussj): 50,940 (SRAM) / "
    "12,232 (SRAM + caches) / 11,021 (BRAM, 100 MHz) cycles; moving 36 words in "
    "and 37 out over a 32-bit FSL takes 72 cycles at least",
}

#: `ncu timing`: the cycles beside Fmax are one frame, first word in to status out; the
#: throughput is one frame per "frame_period" cycles (frames sent back to back)
TIMING = {
    "title": "6x6 inverse (matinv6x6)",
    "cycles": "cycles",
    "period": "frame_period",
    "what": "one frame unstalled, first input word read -> status word written",
}
