"""`ncu latency`: the cycle counts the benches measured (build/figures/), per core."""

from __future__ import annotations

import argparse

from ncu.studies import cores, figures
from ncu.studies.tables import table


def sections(markdown: bool = False) -> list[str]:
    found = figures.load_all()
    out = []
    for mod in cores.modules():
        spec = getattr(mod, "LATENCY", None)
        if not spec:
            continue
        rows = [f for f in found if all(f.get(k) == v for k, v in spec["match"].items())]
        rows.sort(key=lambda f: [str(f.get(key)).zfill(12) for _, key in spec["columns"]])
        head = f"## {spec['title']}" if markdown else spec["title"]
        if not rows:
            out.append(f"{head}\n(no figures yet: run `make latency`)")
            continue
        body = table(
            [h for h, _ in spec["columns"]],
            [[f.get(key) for _, key in spec["columns"]] for f in rows],
            markdown,
        )
        ref = spec.get("reference")
        out.append(f"{head}\n\n{body}" + (f"\n\nReference: {ref}" if ref else ""))
    return out


def main(args: argparse.Namespace) -> int:
    print("\n\n".join(sections()))
    return 0
