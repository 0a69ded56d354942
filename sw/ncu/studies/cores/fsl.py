"""FSL link (hdl/fsl_if.v)."""

from ncu.studies.area import AreaConfig

AREA = [
    AreaConfig("fsl_if depth 16", "fsl_if", {"C_FSL_DEPTH": 16}),
    AreaConfig("fsl_if depth 64", "fsl_if", {"C_FSL_DEPTH": 64}),
    AreaConfig("fsl_if depth 1024", "fsl_if", {"C_FSL_DEPTH": 1024}),
]

LATENCY = {
    "title": "FSL link (fsl_if), unstalled, 1000 words",
    "match": {"core": "fsl_if"},
    "columns": [
        ("depth", "C_FSL_DEPTH"),
        ("impl", "C_IMPL_STYLE"),
        ("write->read cycles", "write_to_read_latency"),
        ("words/cycle", "words_per_cycle"),
        ("cycles in", "cycles_in"),
        ("cycles out", "cycles_out"),
    ],
    "reference": "fsl_v20: a word written at edge k is readable at edge k+1; "
    "one word per clock (depth >= 2)",
}

#: `ncu timing`: the cycles beside Fmax are the write-to-read latency
TIMING = {
    "title": "FSL link (fsl_if)",
    "cycles": "write_to_read_latency",
    "where": {"C_IMPL_STYLE": 0},
    "what": "a word written at one edge is readable this many clocks later",
}
