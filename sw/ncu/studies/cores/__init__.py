"""Study configurations, one module per core. Each module may define

AREA: list[AreaConfig]      configurations synthesised by `ncu area`
LATENCY: dict               how `ncu latency` tabulates that core's figures:
    {"title": str, "match": {"core": name}, "columns": [(header, key), ...],
     "reference": "text line with the thesis / vendor figures to compare"}
TIMING: dict                how `ncu timing` puts its Fmax beside the latency figures:
    {"title": str, "cycles": figure key of the latency in clocks (or None),
     "period": figure key of the clocks per frame back to back (optional: throughput),
     "where": {field: value} the figure must have, "fields": parameters -> figure fields,
     "unit_is_top": the figure's "unit" must be the top, "what": what "cycles" counts}
TIMING_CONFIGS: list[AreaConfig]   placed and routed by `ncu timing` only (ncu_top)
"""

from __future__ import annotations

import importlib
import pkgutil
from types import ModuleType


def modules() -> list[ModuleType]:
    return [
        importlib.import_module(f"{__name__}.{m.name}")
        for m in sorted(pkgutil.iter_modules(__path__), key=lambda m: m.name)
    ]
