"""Study configurations, one module per core. Each module may define

AREA: list[AreaConfig]      configurations synthesised by `ncu area`
LATENCY: dict               how `ncu latency` tabulates that core's figures:
    {"title": str, "match": {"core": name}, "columns": [(header, key), ...],
     "reference": "text line with the thesis / vendor figures to compare"}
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
