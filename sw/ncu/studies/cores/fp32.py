"""IEEE-754 binary32 cores (hdl/fp/): fp32_addsub, fp32_mul, fp32_div, fp32_recip."""

from ncu.studies.area import AreaConfig

#: (radix bits, C_LATENCY) of the divider configurations
DIV_CONFIGS = (
    (1, 28),
    (1, 29),
    (1, 30),
    (1, 31),
    (2, 15),
    (2, 16),
    (2, 17),
    (2, 18),
    (4, 9),
    (4, 10),
    (4, 11),
    (4, 12),
)
#: (radix bits, C_LATENCY) of the reciprocal configurations (matinv6x6's divider)
RECIP_CONFIGS = ((1, 29), (1, 30), (2, 16), (2, 17), (4, 9), (4, 10))

AREA = (
    [
        AreaConfig(
            f"fp32_addsub latency {lat}",
            "fp",
            unit="fp32_addsub",
            parameters={"C_LATENCY": lat},
            note="default" if lat == 6 else "",
        )
        for lat in (1, 2, 3, 4, 5, 6)
    ]
    + [
        AreaConfig(
            f"fp32_mul latency {lat}",
            "fp",
            unit="fp32_mul",
            parameters={"C_LATENCY": lat},
            note="default" if lat == 7 else "",
        )
        for lat in (1, 2, 3, 4, 5, 6, 7)
    ]
    + [
        AreaConfig(
            f"fp32_div radix {k} latency {lat}",
            "fp",
            unit="fp32_div",
            parameters={"C_RADIX_BITS": k, "C_LATENCY": lat},
            note="default" if (k, lat) == (2, 18) else "",
        )
        for k, lat in DIV_CONFIGS
    ]
    + [
        AreaConfig(
            f"fp32_recip radix {k} latency {lat}",
            "fp",
            unit="fp32_recip",
            parameters={"C_RADIX_BITS": k, "C_LATENCY": lat},
            note="default" if (k, lat) == (2, 17) else "",
        )
        for k, lat in RECIP_CONFIGS
    ]
)

LATENCY = {
    "title": "binary32 cores (hdl/fp), 1000 operations issued back to back",
    "match": {"core": "fp32"},
    "columns": [
        ("core", "unit"),
        ("C_LATENCY", "C_LATENCY"),
        ("radix bits", "C_RADIX_BITS"),
        ("default", "default"),
        ("latency (clocks)", "latency_cycles"),
        ("clocks/op", "cycles_per_op"),
        ("ops/clock", "ops_per_cycle"),
    ],
    "reference": "MicroBlaze FPU (thesis): fadd/fmul 4 clocks, fdiv 28, one operation at a "
    "time, no subnormals; Xilinx Floating-Point Operator on Spartan-3: maximum "
    "latency about 13 (add), 6 (multiply with MULT18X18), 28 (divide), "
    "subnormals flushed to zero",
}

#: `ncu timing`: the cycles beside Fmax are the latency each bench measured
TIMING = {
    "title": "binary32 cores (hdl/fp)",
    "cycles": "latency_cycles",
    "unit_is_top": True,
    "what": "latency in clocks, issue to result (sim/test_fp32.py throughput)",
}
