"""`ncu report`: build/report.md from the measured cycle counts and the Yosys area."""

from __future__ import annotations

import datetime

from ncu.paths import build_dir
from ncu.studies import area, budget, latency
from ncu.studies.tables import table

AREA_COLUMNS = [("configuration", "name"), ("family", "family"), ("LUTs", "luts"),
                ("of which LUT RAM", "lutram_luts"), ("FFs", "ffs"), ("MULT18X18", "mult18"),
                ("RAMB16", "bram"), ("LUT levels", "lut_levels")]


def area_rows(results: list[dict]) -> list[list]:
    return [[r.get(k) for _, k in AREA_COLUMNS] for r in results]


def main(args) -> int:
    results = [area.synthesize(cfg, fam) for cfg in area.all_configs() for fam in args.family]
    parts = ["# NCU study report",
             f"Generated {datetime.date.today().isoformat()} by `make report`: cycle counts "
             "are exact simulation counts; area is Yosys 0.23 `synth_xilinx -flatten` (no "
             "place and route), counted as in ncu/studies/area.py.",
             "# Latency", *latency.sections(markdown=True),
             "# Area", table([h for h, _ in AREA_COLUMNS], area_rows(results), markdown=True),
             "# Per-epoch budget (ncu_top, hardware in the loop)", *budget.sections()]
    out = build_dir() / "report.md"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("\n\n".join(parts) + "\n")
    print(f"report: {out}")
    return 0
