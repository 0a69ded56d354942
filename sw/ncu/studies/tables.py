"""Plain-text / Markdown tables for the study commands."""

from __future__ import annotations


def fmt(value: object) -> str:
    if value is None:
        return "-"
    if isinstance(value, float):
        if value == int(value) and abs(value) < 1e12:
            return f"{int(value):,}"
        return f"{value:.3g}" if abs(value) < 1000 else f"{value:,.0f}"
    if isinstance(value, int):
        return f"{value:,}"
    return str(value)


def table(headers: list[str], rows: list[list], markdown: bool = False) -> str:
    cells = [[fmt(c) for c in row] for row in rows]
    widths = [
        max(len(h), *(len(r[i]) for r in cells)) if cells else len(h) for i, h in enumerate(headers)
    ]
    if markdown:
        head = " | ".join(h.ljust(w) for h, w in zip(headers, widths, strict=True))
        lines = ["| " + head + " |", "|" + "|".join("-" * (w + 2) for w in widths) + "|"]
        for r in cells:
            lines.append(
                "| " + " | ".join(c.rjust(w) for c, w in zip(r, widths, strict=True)) + " |"
            )
    else:
        lines = [
            "  ".join(h.rjust(w) for h, w in zip(headers, widths, strict=True)),
            "  ".join("-" * w for w in widths),
        ]
        lines += ["  ".join(c.rjust(w) for c, w in zip(r, widths, strict=True)) for r in cells]
    return "\n".join(lines)
